"""Study outputs: summary.csv, comparison.csv, crack-path overlays, damage maps, convergence plots, report.md.

The only module that imports matplotlib (Agg backend, imported lazily). Every file is written atomically;
report.md says "incomplete" until every run has finished.
"""
from __future__ import annotations

import io
import math
import os
import tempfile
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .io import read_json, write_text
from .study import SUMMARY_COLUMNS, Study

COMPARE_METRICS = ("status", "mean_deviation_mm", "hausdorff_mm", "kink_angle_deg", "kink_angle_error_deg",
                   "max_tip_speed_over_cR", "crack_length_mm")
COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive")


def _write_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def summary_frame(study: Study, rows: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """One row per run, in the study's order, with :data:`SUMMARY_COLUMNS`."""
    data = [rows.get(s.run_id, s.base_row()) for s in study.runs]
    return pd.DataFrame(data, columns=list(SUMMARY_COLUMNS))


def write_summary(study: Study, out: Path, rows: dict[str, dict[str, Any]]) -> pd.DataFrame:
    df = summary_frame(study, rows)
    write_text(out / "summary.csv", df.to_csv(index=False))
    return df


def write_progress(study: Study, out: Path, rows: dict[str, dict[str, Any]]) -> None:
    """summary.csv with pending rows, and a report.md that says the study is incomplete."""
    df = write_summary(study, out, rows)
    done = int((~df["status"].isin(["pending", "interrupted"])).sum())
    write_text(out / "report.md", f"# Study {study.cfg.name}\n\n**Status: incomplete** - {done} of {len(df)} runs "
                                  "finished. See [summary.csv](summary.csv); pending runs have status `pending`.\n")


# ---------------------------------------------------------------- comparison
def _point_rows(df: pd.DataFrame) -> pd.DataFrame:
    """The runs of one case at the comparison resolution: the case's own (delta, m), else the finest."""
    base = df[df["sweep"].str.split(";").apply(lambda t: "base" in t)]
    if len(base):
        return base
    fine = df.sort_values(["dx_mm", "m"], ascending=[True, False]).iloc[0]
    return df[(df["horizon_mm"] == fine["horizon_mm"]) & (df["m"] == fine["m"])]


def best_criterion(rows: pd.DataFrame, rank_by: list[str]) -> tuple[str, str]:
    """(label, metric): the ok run with the lowest value of the first rank metric finite for any of them."""
    ok = rows[rows["status"] == "ok"]
    for metric in rank_by:
        vals = pd.to_numeric(ok[metric], errors="coerce").abs()
        if vals.notna().any():
            return str(ok.loc[vals.idxmin(), "label"]), metric
    return "", "no reference metric"


def comparison_frame(study: Study, df: pd.DataFrame) -> pd.DataFrame:
    """Per case, criteria side by side on the main metrics, with the best criterion named."""
    out = []
    for case in study.cases:
        sub = df[df["case"] == case]
        if not len(sub):
            continue
        pts = _point_rows(sub)
        best, by = best_criterion(pts, list(study.cfg.outputs.rank_by))
        rec: dict[str, Any] = {"case": case, "horizon_mm": pts["horizon_mm"].iloc[0], "m": pts["m"].iloc[0],
                               "reference_kind": pts["reference_kind"].iloc[0],
                               "reference_kink_angle_deg": pd.to_numeric(pts["reference_kink_angle_deg"]).max(),
                               "best_criterion": best, "best_by": by}
        for label in study.labels:
            r = pts[pts["label"] == label]
            for metric in COMPARE_METRICS:
                rec[f"{label}:{metric}"] = r[metric].iloc[0] if len(r) else ("missing" if metric == "status" else math.nan)
        out.append(rec)
    return pd.DataFrame(out)


# ---------------------------------------------------------------- figures
def _figure(study: Study, ncols: int = 1):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    w, h = study.cfg.outputs.figsize_in
    fig, axes = plt.subplots(1, ncols, figsize=(w, h), dpi=study.cfg.outputs.dpi, squeeze=False)
    return fig, list(axes[0])


def _save(fig, path: Path, dpi: int) -> None:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    _write_bytes(path, buf.getvalue())


def _draw_specimen(ax, cfg) -> None:
    import shapely

    from .case import make_shape

    for k, part in enumerate(shapely.get_parts(make_shape(cfg.body).outline())):
        for j, ring in enumerate([part.exterior, *part.interiors]):
            x, y = np.asarray(ring.xy) * 1e3
            ax.plot(x, y, color="0.3", lw=1.0, label="specimen" if k == j == 0 else None)
    for i, c in enumerate(cfg.precracks):
        ax.plot([c.start[0] * 1e3, c.end[0] * 1e3], [c.start[1] * 1e3, c.end[1] * 1e3], color="k", lw=2.5,
                solid_capstyle="butt", label="initial crack" if i == 0 else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def _bounds_mm(cfg) -> tuple[float, float, float, float]:
    from .case import make_shape

    return tuple(v * 1e3 for v in make_shape(cfg.body).outline().bounds)


def _draw_reference(ax, ref) -> None:
    if ref is None or getattr(ref, "points_mm", None) is None or len(ref.points_mm) == 0:
        return
    p = np.asarray(ref.points_mm, float)
    ax.plot(p[:, 0], p[:, 1], "k--", lw=1.8, label=f"reference ({ref.kind}: {getattr(ref, 'source', '')}"[:44] + ")")


def plot_overlay(study: Study, case: str, pts: pd.DataFrame, out: Path) -> Path:
    sc = study.cases[case]
    fig, (ax,) = _figure(study)
    _draw_specimen(ax, sc.cfg)
    _draw_reference(ax, sc.reference)
    for i, label in enumerate(study.labels):
        r = pts[pts["label"] == label]
        path_csv = out / "runs" / str(r["run_id"].iloc[0]) / "path.csv" if len(r) else None
        if path_csv is None or r["status"].iloc[0] not in ("ok", "unstable") or not path_csv.is_file():
            continue
        path = pd.read_csv(path_csv)
        for j, (_, br) in enumerate(path.groupby("branch", sort=False)):
            ax.plot(br["x_mm"], br["y_mm"], color=COLORS[i % len(COLORS)], lw=1.6,
                    label=f"{label} ({r['status'].iloc[0]})" if j == 0 else None)
    h, m = pts["horizon_mm"].iloc[0], pts["m"].iloc[0]
    ax.set_title(f"{case}: crack paths, delta = {h:g} mm, m = {m:g}")
    x0, y0, x1, y1 = _bounds_mm(sc.cfg)
    if x1 - x0 >= y1 - y0:  # a wide specimen: legend below it, else beside it
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=7)
    else:
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=7)
    fig.tight_layout()
    dest = out / case / "overlay.png"
    _save(fig, dest, study.cfg.outputs.dpi)
    return dest


def plot_damage(study: Study, case: str, row: pd.Series, out: Path) -> Path | None:
    run_dir = out / "runs" / str(row["run_id"])
    if not (run_dir / "result.npz").is_file():
        return None
    with np.load(run_dir / "result.npz") as z:
        x, phi = z["x"] * 1e3, np.asarray(z["damage"], float)
    dx = float(read_json(run_dir / "manifest.json")["dx"]) * 1e3
    ix = np.rint((x[:, 0] - x[:, 0].min()) / dx).astype(int)
    iy = np.rint((x[:, 1] - x[:, 1].min()) / dx).astype(int)
    img = np.full((iy.max() + 1, ix.max() + 1), np.nan)
    img[iy, ix] = phi
    fig, (ax,) = _figure(study)
    ext = (x[:, 0].min() - dx / 2, x[:, 0].max() + dx / 2, x[:, 1].min() - dx / 2, x[:, 1].max() + dx / 2)
    im = ax.imshow(img, origin="lower", extent=ext, cmap="inferno", vmin=0.0, vmax=1.0, interpolation="nearest")
    _draw_specimen(ax, study.cases[case].cfg)
    fig.colorbar(im, ax=ax, label="damage", shrink=0.8)
    ax.set_title(f"{case} / {row['label']}: damage ({row['status']}), delta = {row['horizon_mm']:g} mm, "
                 f"m = {row['m']:g}", fontsize=9)
    fig.tight_layout()
    dest = out / case / f"damage_{row['label']}.png"
    _save(fig, dest, study.cfg.outputs.dpi)
    return dest


def _conv_metric(df: pd.DataFrame, rank_by: list[str]) -> str:
    for metric in [*rank_by, "crack_length_mm"]:
        if pd.to_numeric(df[metric], errors="coerce").notna().any():
            return metric
    return rank_by[0]


def plot_convergence(study: Study, case: str, sub: pd.DataFrame, out: Path) -> Path | None:
    tags = sub["sweep"].str.split(";")
    panels = [(t, xcol, xlab) for t, xcol, xlab in (("delta", "horizon_mm", "horizon delta (mm)"),
                                                     ("m", "m", "m-ratio delta/dx"),
                                                     ("explicit", "dx_mm", "grid spacing dx (mm)"))
              if tags.apply(lambda ts, t=t: t in ts).any()]
    if not panels:
        return None
    fig, axes = _figure(study, len(panels))
    for ax, (tag, xcol, xlab) in zip(axes, panels):
        d = sub[tags.apply(lambda ts, t=tag: t in ts)]
        if tag == "delta":  # the base run belongs to the delta family when it shares its m (and vice versa)
            d = sub[sub["m"].isin(d["m"].unique())]
        elif tag == "m":
            d = sub[sub["horizon_mm"].isin(d["horizon_mm"].unique())]
        metric = _conv_metric(d, list(study.cfg.outputs.rank_by))
        for i, label in enumerate(study.labels):
            r = d[(d["label"] == label) & d["status"].isin(["ok", "unstable"])].sort_values(xcol)
            ax.plot(r[xcol], pd.to_numeric(r[metric], errors="coerce").abs(), "o-", color=COLORS[i % len(COLORS)],
                    label=label)
        ax.set_xlabel(xlab)
        ax.set_ylabel(metric.replace("_", " "))
        ax.set_title(f"{tag}-convergence", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(case)
    fig.tight_layout()
    dest = out / case / "convergence.png"
    _save(fig, dest, study.cfg.outputs.dpi)
    return dest


# ---------------------------------------------------------------- report
def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return "-" if math.isnan(v) else f"{v:.3g}"
    return str(v)


def _md_table(header: list[str], rows: list[list[Any]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_fmt(v).replace("|", "/") for v in r) + " |" for r in rows]
    return "\n".join(lines)


def write_outputs(study: Study, out: Path, rows: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """Final tables and figures, then report.md (complete unless runs are missing)."""
    df = write_summary(study, out, rows)
    comp = comparison_frame(study, df)
    write_text(out / "comparison.csv", comp.to_csv(index=False))
    oc = study.cfg.outputs
    figs: dict[str, list[Path]] = {c: [] for c in study.cases}
    warnings: list[str] = []
    for case in study.cases:
        sub = df[df["case"] == case]
        pts = _point_rows(sub)
        jobs = []
        if oc.overlay:
            jobs.append(lambda: plot_overlay(study, case, pts, out))
        if oc.damage_maps:
            jobs += [lambda r=r: plot_damage(study, case, r, out) for _, r in pts.iterrows()
                     if r["status"] in ("ok", "unstable")]
        if oc.convergence:
            jobs.append(lambda: plot_convergence(study, case, sub, out))
        for job in jobs:
            try:
                p = job()
            except Exception as exc:  # noqa: BLE001 - a broken figure must not lose the tables
                warnings.append(f"{case}: figure failed: {type(exc).__name__}: {exc}")
                continue
            if p is not None:
                figs[case].append(p)
    fast = df[pd.to_numeric(df["max_tip_speed_over_cR"], errors="coerce") > 1.0]
    warnings += [f"{r.run_id}: crack tip faster than the Rayleigh speed ({r.max_tip_speed_over_cR:.2f} cR)"
                 for r in fast.itertuples()]
    write_text(out / "report.md", render_report(study, df, comp, figs, warnings, out))
    return df


def render_report(study: Study, df: pd.DataFrame, comp: pd.DataFrame, figs: dict[str, list[Path]],
                  warnings: list[str], out: Path) -> str:
    counts = Counter(df["status"])
    pending = counts.get("pending", 0) + counts.get("interrupted", 0)
    state = f"**Status: incomplete** - {pending} runs did not finish" if pending else "**Status: complete**"
    lines = [f"# Study {study.cfg.name}", "", study.cfg.description, "", state + ": " +
             ", ".join(f"{n} {s}" for s, n in sorted(counts.items())) + f" of {len(df)} runs.", "",
             "Tables: [summary.csv](summary.csv) (one row per run), [comparison.csv](comparison.csv) "
             f"(criteria side by side; best by the first of {', '.join(study.cfg.outputs.rank_by)} "
             "that is known, lower is better).", ""]
    for rec in comp.to_dict("records"):
        case = rec["case"]
        sc = study.cases[case]
        ref = sc.reference
        lines += [f"## {case}", "", sc.cfg.description, "",
                  f"Compared at delta = {rec['horizon_mm']:g} mm, m = {rec['m']:g}. Reference: "
                  + (f"{ref.kind} ({getattr(ref, 'source', '')})" if ref is not None else "none") + ".", ""]
        table = [[f"**{lab}** (best)" if lab == rec["best_criterion"] else lab,
                  *[rec[f"{lab}:{m}"] for m in COMPARE_METRICS]] for lab in study.labels]
        lines += [_md_table(["criterion", *COMPARE_METRICS], table), ""]
        for p in figs.get(case, []):
            rel = p.relative_to(out).as_posix()
            lines += [f"![{p.stem}]({rel})", ""]
    failed = df[df["status"].isin(["failed", "unstable"])]
    if len(failed):
        lines += ["## Failed and unstable runs", ""]
        lines += [f"- `{r.run_id}` ({r.status}): {r.error}" for r in failed.itertuples()] + [""]
    if warnings:
        lines += ["## Warnings", ""] + [f"- {w}" for w in warnings] + [""]
    lines += ["Run folders: `runs/<run_id>/` (result.npz, path.csv, manifest.json).", ""]
    return "\n".join(lines)
