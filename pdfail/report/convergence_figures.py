"""Convergence figures of a study: metrics against delta and m, and the path change between refinements.

Drawn with :mod:`pdfail.report.figures`' figure helpers (Agg backend); the numbers are
:mod:`pdfail.analysis.convergence`'s (convergence.csv).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..analysis.convergence import CONVERGED_DX, DELTA_M
from ..study.specs import Study
from .figures import COLORS, _figure, _save


def _label_panel(ax, xlabel: str, ylabel: str, title: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def _save_case_figure(fig, study: Study, case: str, dest: Path) -> Path:
    fig.suptitle(case)
    fig.tight_layout()
    _save(fig, dest, study.cfg.outputs.dpi)
    return dest


def _conv_metric(df: pd.DataFrame, rank_by: list[str]) -> str:
    for metric in [*rank_by, "crack_length_mm"]:
        if pd.to_numeric(df[metric], errors="coerce").notna().any():
            return metric
    return rank_by[0]


def plot_convergence(study: Study, case: str, sub: pd.DataFrame, out: Path) -> Path | None:
    tags = sub["sweep"].str.split(";")
    panels = [
        (t, xcol, xlab)
        for t, xcol, xlab in (
            ("delta", "horizon_mm", "horizon delta (mm)"),
            ("m", "m", "m-ratio delta/dx"),
            (DELTA_M, "dx_mm", "grid spacing dx (mm), delta and m refined together"),
            ("explicit", "dx_mm", "grid spacing dx (mm)"),
        )
        if tags.apply(lambda ts, t=t: t in ts).any()
    ]
    if not panels:
        return None
    fig, axes = _figure(study, len(panels))
    for ax, (tag, xcol, xlab) in zip(axes, panels, strict=True):
        d = sub[tags.apply(lambda ts, t=tag: t in ts)]
        if tag == "delta":  # the base run belongs to the delta family when it shares its m (and vice versa)
            d = sub[sub["m"].isin(d["m"].unique())]
        elif tag == "m":
            d = sub[sub["horizon_mm"].isin(d["horizon_mm"].unique())]
        metric = _conv_metric(d, list(study.cfg.outputs.rank_by))
        for i, label in enumerate(study.labels):
            r = d[(d["label"] == label) & d["status"].isin(["ok", "unstable"])].sort_values(xcol)
            ax.plot(
                r[xcol],
                pd.to_numeric(r[metric], errors="coerce").abs(),
                "o-",
                color=COLORS[i % len(COLORS)],
                label=label,
            )
        _label_panel(ax, xlab, metric.replace("_", " "), f"{tag}-convergence")
    return _save_case_figure(fig, study, case, out / case / "convergence.png")


def plot_path_convergence(study: Study, case: str, conv: pd.DataFrame, out: Path) -> Path | None:
    """Path change between successive refinements (convergence.csv), in grid spacings of the finer run, against
    the finer run's delta, m or dx, one panel per family, with the convergence tolerance drawn."""
    sub = conv[conv["case"] == case]
    fams = [f for f in ("delta", "m", DELTA_M) if (sub["family"] == f).any()]
    if not fams:
        return None
    fig, axes = _figure(study, len(fams))
    for ax, fam in zip(axes, fams, strict=True):
        d = sub[sub["family"] == fam]
        xcol, xlab = {
            "delta": ("fine_horizon_mm", "finer horizon delta (mm)"),
            "m": ("fine_m", "finer m"),
            DELTA_M: ("fine_dx_mm", "finer grid spacing dx (mm)"),
        }[fam]
        for i, label in enumerate(study.labels):
            r = d[d["label"] == label].sort_values(xcol)
            ax.plot(r[xcol], r["path_change_dx"], "o-", color=COLORS[i % len(COLORS)], label=label)
        ax.axhline(CONVERGED_DX, color="0.4", ls="--", lw=1, label=f"{CONVERGED_DX:g} dx")
        if fam != "m":
            ax.invert_xaxis()  # refinement to the right
        title = f"{fam}-refinement ({d['fixed'].iloc[0]})" if len(d) and fam != DELTA_M else f"{fam}-refinement"
        _label_panel(ax, xlab, "path change from the coarser run (finer dx)", title)
    return _save_case_figure(fig, study, case, out / case / "path_convergence.png")
