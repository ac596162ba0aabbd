"""Figures: a study's crack-path overlays, damage maps and convergence plots (Agg backend, PNGs written
atomically), and the damage and path plots of one result in a notebook (``pdfail.Result.plot_*``).

The reporting layer is the only place that imports matplotlib, lazily, so nothing else pays for it.
"""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pandas as pd

from ..io.files import read_json, write_bytes
from ..io.results import NodeGrid, node_grid, read_result
from ..study.expand import Study, reference_label

COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive")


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
    write_bytes(path, buf.getvalue())


def _draw_specimen(ax, cfg) -> None:
    import shapely

    from ..model.shapes import make_shape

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
    from ..model.shapes import make_shape

    return tuple(v * 1e3 for v in make_shape(cfg.body).outline().bounds)


def _draw_reference(ax, ref) -> None:
    if ref is None or getattr(ref, "points_mm", None) is None or len(ref.points_mm) == 0:
        return
    p = np.asarray(ref.points_mm, float)
    label = f"reference ({reference_label(ref)}: {getattr(ref, 'source', '')}"[:44] + ")"
    ax.plot(p[:, 0], p[:, 1], "k--", lw=1.8, label=label)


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


def draw_damage(ax, grid: NodeGrid, damage: np.ndarray, cfg=None):
    """A damage field on its node grid (mm), 0 to 1, with the specimen outline when ``cfg`` is given."""
    img = grid.image(np.asarray(damage, float))
    im = ax.imshow(img, origin="lower", extent=tuple(v * 1e3 for v in grid.extent()), cmap="inferno", vmin=0.0,
                   vmax=1.0, interpolation="nearest")
    if cfg is not None:
        _draw_specimen(ax, cfg)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return im


def plot_damage(study: Study, case: str, row: pd.Series, out: Path) -> Path | None:
    run_dir = out / "runs" / str(row["run_id"])
    if not (run_dir / "result.npz").is_file():
        return None
    arrays = read_result(run_dir)
    dx = arrays.get("dx")
    grid = node_grid(arrays, dx=float(read_json(run_dir / "manifest.json")["dx"]) if dx is None else None)
    fig, (ax,) = _figure(study)
    im = draw_damage(ax, grid, arrays["damage"], study.cases[case].cfg)
    fig.colorbar(im, ax=ax, label="damage", shrink=0.8)
    ax.set_title(f"{case} / {row['label']}: damage ({row['status']}), delta = {row['horizon_mm']:g} mm, "
                 f"m = {row['m']:g}", fontsize=9)
    fig.tight_layout()
    dest = out / case / f"damage_{row['label']}.png"
    _save(fig, dest, study.cfg.outputs.dpi)
    return dest


# ---------------------------------------------------------------- one result in a notebook (pdfail.Result)
def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt  # the notebook's backend, not Agg

    _, ax = plt.subplots()
    return ax


def result_damage(result, ax=None, time: float | None = None, colorbar: bool = True):
    """``Result.plot_damage``: the final damage (or the snapshot nearest ``time``, s) over the specimen."""
    ax = _axes(ax)
    t, damage = result.damage_at(time)
    im = draw_damage(ax, result.grid, damage, result.case)
    if colorbar:
        ax.figure.colorbar(im, ax=ax, label="damage", shrink=0.8)
    ax.set_title(f"{result.name}: damage at t = {t:.4g} s", fontsize=9)
    return ax


def result_path(result, ax=None, reference=None, threshold: float = 0.35, time: float | None = None):
    """``Result.plot_path``: the crack path's branches over the specimen, with the reference path if given."""
    ax = _axes(ax)
    if result.case is not None:
        _draw_specimen(ax, result.case)
    _draw_reference(ax, reference)
    path = result.path(threshold=threshold, time=time)
    for j, (_, br) in enumerate(path.groupby("branch", sort=True)):
        ax.plot(br["x_mm"], br["y_mm"], color=COLORS[0], lw=1.6, label="crack path" if j == 0 else None)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{result.name}: crack path (damage >= {threshold:g})", fontsize=9)
    ax.legend(fontsize=7)
    return ax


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
    for ax, (tag, xcol, xlab) in zip(axes, panels, strict=True):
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
