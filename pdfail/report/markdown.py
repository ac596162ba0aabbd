"""report.md: the study's status, the leaderboard, per case the comparison table and its figures, failed runs
and warnings."""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import Any

import pandas as pd

from ..analysis.bands import band_frame, verdict_frame
from ..analysis.convergence import CONVERGED_DX, DELTA_M
from ..analysis.load_displacement import EXPERIMENT_COLUMNS, experiment_values
from ..analysis.scatter import INITIATION_LENGTH_MM
from ..analysis.tip_speed import flagged_speed
from ..study.specs import Study, reference_label
from .bands import band_table, verdict_table
from .tables import (
    COMPARE_METRICS,
    SCATTER_METRICS,
    SCATTER_REFERENCE,
    comparison_rows,
    lattice_band_frame,
    leaderboard_frame,
)

#: The comparison table's columns: the tip-speed flag is printed with the speed, not beside it.
REPORT_METRICS = [m for m in COMPARE_METRICS if m != "tip_speed_flag"]


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.3g}"
    return str(v)


def _fixed(v: float, digits: int) -> str:
    """``v`` with ``digits`` decimals, ``-`` for NaN (a ranked column reads best aligned)."""
    return "-" if math.isnan(v) else f"{v:.{digits}f}"


def _md_table(header: list[str], rows: list[list[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(v).replace("|", "/") for v in r) + " |" for r in rows]
    return "\n".join(lines)


def _calibration_lines(study: Study) -> list[str]:
    """The fitted strengths (calibration.csv) used by every run of the study, or nothing: one table per
    ``calibrate:`` entry (mode-I case)."""
    rows = study.calibration_rows
    if not rows or not study.cfg.calibrations:
        return []
    head = ["criterion", "delta mm", "m", "strength", "value", "achieved", "runs", "converged", "note"]
    lines = ["## Calibration", ""]
    names = {j.entry: j.case_name for j in study.calibration}
    for i, cal in enumerate(study.cfg.calibrations):
        name = names.get(i, "")
        own = [r for r in rows if r.get("calibration_case", "") == name]
        if not own:
            continue
        cases = ", ".join(cal.cases) if cal.cases else "every case"
        table = [
            [
                r["criterion"],
                r["horizon_mm"],
                r["m"],
                r["strength"] or "-",
                r["value"],
                f"{_fmt(r['achieved'])} {cal.target.unit}",
                r["runs"],
                "yes" if r["converged"] else "no",
                r["note"],
            ]
            for r in own
        ]
        lines += [
            f"Runs of {cases} use their criterion's strength fitted on the mode-I case {name} so that its "
            f"{cal.observable.replace('_', ' ')} is {cal.target.value:g} {cal.target.unit} (within "
            f"{cal.tolerance:.0%}; source: {cal.target.source}).",
            "",
            _md_table(head, table),
            "",
        ]
    return [*lines, "Table: [calibration.csv](calibration.csv).", ""]


def _metric_cells(rec: dict[str, Any], label: str) -> list[Any]:
    """One criterion's cells of the comparison table: a tip speed above c_R carries its cause, never plain."""
    return [
        flagged_speed(rec[f"{label}:{m}"], rec.get(f"{label}:tip_speed_flag"))
        if m == "max_tip_speed_over_cR"
        else rec[f"{label}:{m}"]
        for m in REPORT_METRICS
    ]


def _metric_table(study: Study, rec: dict[str, Any]) -> str:
    """A case's comparison table: one row per criterion, the best one in bold."""
    rows = [
        [f"**{lab}** (best)" if lab == rec["best_criterion"] else lab, *_metric_cells(rec, lab)] for lab in study.labels
    ]
    return _md_table(["criterion", *REPORT_METRICS], rows)


def _scatter_lines(study: Study, rec: dict[str, Any]) -> list[str]:
    """A case's initiation angles from the notch line and distances to the experiment's scatter, if it has any."""
    known = [rec[f"{lab}:{m}"] for lab in study.labels for m in SCATTER_METRICS]
    lo, hi, width = (rec.get(k, math.nan) for k in SCATTER_REFERENCE)
    if not any(isinstance(v, float) and math.isfinite(v) for v in [*known, lo, hi, width]):
        return []
    ref = study.cases[rec["case"]].reference
    n = len(getattr(ref, "specimens", {}) or {})
    text = f"Initiation angle from the notch line over the first {INITIATION_LENGTH_MM:g} mm (docs/metrics.md)"
    text += f"; the experiment's: {_fmt(lo)} to {_fmt(hi)} deg" if lo != hi else f"; the experiment's: {_fmt(lo)} deg"
    if n > 1:
        text += f"; {n} specimens, scatter width {_fmt(width)} mm"
    head = [
        "criterion",
        "initiation angle deg",
        "error vs experiment deg",
        "scatter deviation mm",
        "specimen deviation mm",
    ]
    rows = [
        [
            lab,
            rec[f"{lab}:initiation_angle_deg"],
            rec[f"{lab}:initiation_angle_error_deg"],
            rec[f"{lab}:scatter_deviation_mm"],
            f"{_fmt(rec[f'{lab}:specimen_deviation_min_mm'])} to {_fmt(rec[f'{lab}:specimen_deviation_max_mm'])}",
        ]
        for lab in study.labels
    ]
    if n < 2:  # one path: no scatter to measure against
        head, rows = head[:3], [r[:3] for r in rows]
    return [text + ".", "", _md_table(head, rows), ""]


def _leaderboard_lines(board: pd.DataFrame) -> list[str]:
    """The criteria ranked overall and per family (leaderboard.csv), with the calibrated strengths if any."""
    if not len(board):
        return []
    strength = bool(board["strength"].astype(str).str.len().any())
    head = ["family", "rank", "criterion", "cases", "mean deviation mm", "Hausdorff mm", "initiation error deg"]
    head += ["wins", *(["calibrated strength"] if strength else [])]
    rows = [
        [
            r["family"],
            r["rank"],
            (f"**{r['criterion']}**" if r["rank"] == 1 else r["criterion"])
            + (f" ({r['g_eff_flag']})" if r.get("g_eff_flag") else ""),
            f"{r['cases']}/{r['of_cases']}",
            _fixed(r["mean_deviation_mm"], 2),
            _fixed(r["hausdorff_mm"], 2),
            _fixed(r["initiation_angle_error_deg"], 1),
            r["wins"],
            *([r["strength"] or "-"] if strength else []),
        ]
        for r in board.to_dict("records")
    ]
    n = int(board.loc[board["family"] == "overall", "of_cases"].iloc[0])
    return [
        "## Leaderboard",
        "",
        f"The criteria ranked on the {n} case{'s' * (n != 1)} with a reference, overall and per benchmark family "
        "(the case name up to its first word with a digit), by the mean over the cases of the mean deviation, each "
        "case at its comparison resolution; a criterion without a result on every case ranks below those with "
        "all. Hausdorff: mean; initiation error: mean |error| of the initiation angle from the notch line against "
        "the experiment's (zero inside the repeats' band); wins: the cases where the criterion's mean deviation is "
        "the lowest. Table: [leaderboard.csv](leaderboard.csv).",
        *(
            [
                "",
                "A criterion marked (G_eff x G0) dissipates x G0 per unit area of a free-running crack with its "
                "calibrated strength (calibration.csv, g_eff_ratio), more than 10 % off G0.",
            ]
            if board.get("g_eff_flag", pd.Series(dtype=str)).astype(str).str.len().any()
            else []
        ),
        "",
        _md_table(head, rows),
        "",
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


def _bands_lines(df: pd.DataFrame) -> list[str]:
    """The band (``band:``): each metric as "value ± band" per case and criterion, and the verdicts."""
    bands = band_frame(df)
    if not len(bands):
        return []
    lines = [
        "## Bands",
        "",
        "Each metric of the nominal run ± its band: the largest change of it over the band's runs (the specimen "
        "turned, the nodes jittered, another solver; [bands.csv](bands.csv)); ± ? where a band run has no value. "
        "A criterion is better than another on a metric only when the gap between their values exceeds both "
        "bands ([verdicts.csv](verdicts.csv)).",
        "",
        _md_table(*band_table(bands)),
        "",
    ]
    verdicts = verdict_frame(bands)
    if len(verdicts):
        lines += [_md_table(*verdict_table(verdicts)), ""]
    return lines


def _levels(r) -> str:
    return f"({r.coarse_horizon_mm:g}, {r.coarse_m:g}) -> ({r.fine_horizon_mm:g}, {r.fine_m:g})"


def _delta_m_lines(conv: pd.DataFrame) -> list[str]:
    """Every pair of every delta_m family (convergence.csv): path change in mm and in dx, angle changes, the
    observed order and whether the family converged."""
    dm = conv[conv["family"] == DELTA_M]
    if not len(dm):
        return []
    head = [
        "case",
        "criterion",
        "levels (delta mm, m)",
        "dx mm",
        "path change mm",
        "path change / dx",
        "initiation change deg",
        "kink change deg",
        "observed order",
        "converged",
    ]
    table = [
        [
            r.case,
            r.label,
            _levels(r),
            f"{r.coarse_dx_mm:.3g} -> {r.fine_dx_mm:.3g}",
            r.path_change_mm,
            r.path_change_dx,
            r.initiation_change_deg,
            r.kink_change_deg,
            r.observed_order,
            ("yes" if r.converged else "no") if r.finest_pair else "",
        ]
        for r in dm.itertuples()
    ]
    return [
        "### delta-m refinement",
        "",
        "delta and m refined together (dx = delta / m falls), each level with its own calibrated strength when "
        "the study calibrates: the family that can converge to the local solution. Observed order of the path "
        "change from three successive levels, on the finer pair's row (e1, e2 the coarser and finer pair's "
        "changes; ln(e1/e2) / ln(dx1/dx2) at a constant ratio, docs/metrics.md); zero or negative: not in the "
        "asymptotic range.",
        "",
        _md_table(head, table),
        "",
    ]


def _convergence_lines(conv: pd.DataFrame | None) -> list[str]:
    """The finest pair of every refinement family (convergence.csv): path change and whether it converged; then
    every pair of the delta_m families."""
    if conv is None or not len(conv):
        return []
    last = conv[conv["finest_pair"].astype(bool)]
    head = [
        "case",
        "criterion",
        "family",
        "finest pair (delta mm, m)",
        "path change mm",
        "path change / dx",
        "Hausdorff mm",
        "kink change deg",
        "converged",
    ]
    table = [
        [
            r.case,
            r.label,
            r.family if r.family == DELTA_M else f"{r.family} ({r.fixed})",
            _levels(r),
            r.path_change_mm,
            r.path_change_dx,
            r.path_change_hausdorff_mm,
            r.kink_change_deg,
            "yes" if r.converged else "no",
        ]
        for r in last.itertuples()
    ]
    n = int(last["converged"].astype(bool).sum())
    return [
        "## Convergence",
        "",
        f"Path change between the two finest runs of each refinement family (symmetric mean distance between "
        f"their crack paths); converged when below {CONVERGED_DX:g} x the finer run's dx: {n} of {len(last)} "
        "families. A delta-sweep at fixed m converges to the peridynamic solution of its m, not to the local "
        "one; the delta_m family below refines both. Every pair: [convergence.csv](convergence.csv); figures: "
        "`<case>/path_convergence.png`.",
        "",
        _md_table(head, table),
        "",
        *_delta_m_lines(conv),
    ]


def _force_lines(study: Study, case: str, df: pd.DataFrame) -> list[str]:
    """The case's runs against its reference's force-displacement curve (docs/metrics.md), or nothing."""
    experiment = getattr(study.cases[case].reference, "force_displacement", None)
    if experiment is None:
        return []
    columns = ["peak_force_error_pct", *EXPERIMENT_COLUMNS]
    exp = experiment_values(experiment)
    rows = [["experiment", *(exp.get(c, math.nan) for c in columns)]]
    rows += [[r["label"], *(r[c] for c in columns)] for _, r in comparison_rows(df[df["case"] == case]).iterrows()]
    return [
        f"Force against the experiment ({experiment.source}) within its displacement range, errors signed (%):",
        "",
        _md_table(["run", *columns], rows),
        "",
    ]


def _case_lines(study: Study, rec: dict[str, Any], df: pd.DataFrame, figs: list[Path], out: Path) -> list[str]:
    """A case's section: what it is, its comparison, scatter and force tables, and its figures."""
    case = rec["case"]
    sc = study.cases[case]
    ref = sc.reference
    lines = [
        f"## {case}",
        "",
        sc.cfg.description,
        "",
        f"Compared at delta = {rec['horizon_mm']:g} mm, m = {rec['m']:g}. Reference: "
        + (f"{reference_label(ref)} ({getattr(ref, 'source', '')})" if ref is not None else "none")
        + ".",
        "",
    ]
    lines += [_metric_table(study, rec), ""]
    lines += _scatter_lines(study, rec)
    lines += _force_lines(study, case, df)
    for p in figs:
        lines += [f"![{p.stem}]({p.relative_to(out).as_posix()})", ""]
    return lines


def render_report(
    study: Study,
    df: pd.DataFrame,
    comp: pd.DataFrame,
    figs: dict[str, list[Path]],
    warnings: list[str],
    out: Path,
    conv: pd.DataFrame | None = None,
    board: pd.DataFrame | None = None,
) -> str:
    """report.md's text; ``board``: the leaderboard (:func:`leaderboard_frame` of ``df`` if None)."""
    board = leaderboard_frame(study, df) if board is None else board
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
    lines += _leaderboard_lines(board)
    for rec in comp.to_dict("records"):
        lines += _case_lines(study, rec, df, figs.get(rec["case"], []), out)
    lines += _band_lines(study, df)
    lines += _bands_lines(df)
    lines += _convergence_lines(conv)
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
