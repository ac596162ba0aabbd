"""report.md: the study's status, per case the comparison table and its figures, failed runs and warnings."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import Any

import pandas as pd

from ..analysis.tip_speed import flagged_speed
from ..study.expand import Study, reference_label
from .tables import COMPARE_METRICS, lattice_band_frame

#: The comparison table's columns: the tip-speed flag is printed with the speed, not beside it.
REPORT_METRICS = [m for m in COMPARE_METRICS if m != "tip_speed_flag"]


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.3g}"
    return str(v)


def _md_table(header: list[str], rows: list[list[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(v).replace("|", "/") for v in r) + " |" for r in rows]
    return "\n".join(lines)


def _calibration_lines(study: Study) -> list[str]:
    """The fitted strengths (calibration.csv) used by every run of the study, or nothing."""
    rows = study.calibration_rows
    cal = study.cfg.calibrate
    if not rows or cal is None:
        return []
    head = [
        "criterion",
        "delta mm",
        "m",
        "strength",
        "value",
        f"achieved {cal.target.unit}",
        "runs",
        "converged",
        "note",
    ]
    table = [
        [
            r["criterion"],
            r["horizon_mm"],
            r["m"],
            r["strength"] or "-",
            r["value"],
            r["achieved"],
            r["runs"],
            "yes" if r["converged"] else "no",
            r["note"],
        ]
        for r in rows
    ]
    return [
        "## Calibration",
        "",
        f"Every run uses its criterion's strength fitted on the mode-I case so that its "
        f"{cal.observable.replace('_', ' ')} is {cal.target.value:g} {cal.target.unit} (within "
        f"{cal.tolerance:.0%}; source: {cal.target.source}). Table: [calibration.csv](calibration.csv).",
        "",
        _md_table(head, table),
        "",
    ]


def _metric_cells(rec: dict[str, Any], label: str) -> list[Any]:
    """One criterion's cells of the comparison table: a tip speed above c_R carries its cause, never plain."""
    return [
        flagged_speed(rec[f"{label}:{m}"], rec.get(f"{label}:tip_speed_flag"))
        if m == "max_tip_speed_over_cR"
        else rec[f"{label}:{m}"]
        for m in REPORT_METRICS
    ]


def _band_lines(study: Study, df: pd.DataFrame) -> list[str]:
    """The lattice band (rotation sweep): kink angle in the specimen's frame per rotation, and spreads."""
    band = lattice_band_frame(study, df)
    if not len(band):
        return []
    head = [
        "specimen",
        "criterion",
        "delta (mm)",
        "m",
        "rotations (deg)",
        "kink, specimen frame (deg)",
        "kink spread (deg)",
        "kink, lattice frame (deg)",
        "max offset from a lattice direction (deg)",
        "mean deviation min-max (mm)",
    ]
    rows = [
        [
            r["specimen"],
            r["criterion"],
            f"{r['horizon_mm']:g}",
            f"{r['m']:g}",
            r["rotations_deg"],
            r["kink_specimen_deg:values"],
            f"{r['kink_specimen_deg:spread']:.1f}",
            r["kink_lattice_deg:values"],
            f"{r['lattice_offset_deg:max']:.1f}",
            f"{r['mean_deviation_mm:min']:.2f}-{r['mean_deviation_mm:max']:.2f}",
        ]
        for r in band.to_dict("records")
    ]
    return [
        "## Lattice band",
        "",
        "The specimen turned inside the lattice ([lattice_band.csv](lattice_band.csv)); "
        "a criterion whose crack follows the lattice has a wide band in the specimen's frame and a "
        "small offset from a lattice direction (multiples of 45 deg) in the lattice's frame.",
        "",
        _md_table(head, rows),
        "",
    ]


def render_report(
    study: Study, df: pd.DataFrame, comp: pd.DataFrame, figs: dict[str, list[Path]], warnings: list[str], out: Path
) -> str:
    counts = Counter(df["status"])
    pending = counts.get("pending", 0) + counts.get("interrupted", 0)
    state = f"**Status: incomplete** - {pending} runs did not finish" if pending else "**Status: complete**"
    lines = [
        f"# Study {study.cfg.name}",
        "",
        study.cfg.description,
        "",
        state + ": " + ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) + f" of {len(df)} runs.",
        "",
        "Tables: [summary.csv](summary.csv) (one row per run), [comparison.csv](comparison.csv) "
        f"(criteria side by side; best by the first of {', '.join(study.cfg.outputs.rank_by)} "
        "that is known, lower is better).",
        "",
    ]
    lines += _calibration_lines(study)
    for rec in comp.to_dict("records"):
        case = rec["case"]
        sc = study.cases[case]
        ref = sc.reference
        lines += [
            f"## {case}",
            "",
            sc.cfg.description,
            "",
            f"Compared at delta = {rec['horizon_mm']:g} mm, m = {rec['m']:g}. Reference: "
            + (f"{reference_label(ref)} ({getattr(ref, 'source', '')})" if ref is not None else "none")
            + ".",
            "",
        ]
        table = [
            [
                f"**{lab}** (best)" if lab == rec["best_criterion"] else lab,
                *_metric_cells(rec, lab),
            ]
            for lab in study.labels
        ]
        lines += [_md_table(["criterion", *REPORT_METRICS], table), ""]
        for p in figs.get(case, []):
            rel = p.relative_to(out).as_posix()
            lines += [f"![{p.stem}]({rel})", ""]
    lines += _band_lines(study, df)
    failed = df[df["status"].isin(["failed", "unstable"])]
    if len(failed):
        lines += ["## Failed and unstable runs", ""]
        lines += [f"- `{r.run_id}` ({r.status}): {r.error}" for r in failed.itertuples()] + [""]
    if warnings:
        lines += ["## Warnings", ""] + [f"- {w}" for w in warnings] + [""]
    lines += [
        "Run folders: `runs/<run_id>/` (result.npz, path.csv, history.csv, damage_evolution.png, manifest.json).",
        "",
    ]
    return "\n".join(lines)
