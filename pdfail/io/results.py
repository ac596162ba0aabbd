"""The run folder's result file: result.npz (arrays) read back with one-line errors naming the file.

A result that is empty, truncated, not a zip, holds an unreadable member, lacks a required array or holds
arrays of inconsistent shapes is a :class:`pdfail.errors.ConfigError`, never a traceback.
"""

from __future__ import annotations

import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError

#: Arrays every result.npz holds, with their expected number of dimensions.
REQUIRED = {"x": 2, "damage": 1}


def _check_shapes(arrays: dict[str, np.ndarray], file: str) -> None:
    for key, ndim in REQUIRED.items():
        if key not in arrays:
            raise ConfigError(f"no array {key!r} (has {sorted(arrays) or 'none'}): not a pdfail result", file=file)
        if arrays[key].ndim != ndim:
            raise ConfigError(f"array {key!r} has {arrays[key].ndim} dimensions, not {ndim}", file=file)
    x, damage = arrays["x"], arrays["damage"]
    n = len(x)
    if x.shape[1:] != (2,) or damage.shape != (n,):
        raise ConfigError(f"arrays x {x.shape} and damage {damage.shape} do not describe the same {n} nodes", file=file)
    if not np.isfinite(x).all():
        raise ConfigError("node positions x are not all finite", file=file)
    snaps, times = arrays.get("snap_damage"), arrays.get("snap_time")
    if snaps is not None and (snaps.ndim != 2 or snaps.shape[1] != n or times is None or times.shape != (len(snaps),)):
        raise ConfigError(
            f"snapshots snap_damage {snaps.shape} and snap_time "
            f"{None if times is None else times.shape} do not match {n} nodes",
            file=file,
        )


def read_result(run_dir: str | Path) -> dict[str, np.ndarray]:
    """Every array of ``run_dir/result.npz``, checked for the keys and shapes the analysis needs."""
    p = Path(run_dir) / "result.npz"
    if not p.is_file():
        raise ConfigError("no result.npz in the run folder", file=str(run_dir))
    if p.stat().st_size == 0:
        raise ConfigError("result.npz is empty", file=str(p))
    try:
        z = np.load(p, allow_pickle=False)
        if not isinstance(z, np.lib.npyio.NpzFile):
            raise ConfigError("not an .npz archive (a single array)", file=str(p))
        with z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error) as exc:
        text = " ".join(str(exc).split()) or type(exc).__name__
        raise ConfigError(
            f"cannot read result.npz (truncated or not written by pdfail?): {text}"[:300], file=str(p)
        ) from None
    _check_shapes(arrays, str(p))
    return arrays


@dataclass(frozen=True)
class NodeGrid:
    """The uniform node grid of a run: x = origin + (index + 0.5) dx; ``shape`` = (rows, columns) = (ny, nx)."""

    dx: float  # m
    index: np.ndarray  # (n, 2) int, (ix, iy) cell of each node
    shape: tuple[int, int]
    origin: np.ndarray  # (2,) m, lower-left corner of cell (0, 0)

    def image(self, values: np.ndarray, fill: float = np.nan) -> np.ndarray:
        """A node field as a (ny, nx) image, row iy and column ix; cells without a node hold ``fill``."""
        img = np.full(self.shape, fill, float)
        img[self.index[:, 1], self.index[:, 0]] = values
        return img

    def extent(self) -> tuple[float, float, float, float]:
        """(x0, x1, y0, y1) of the image in m (for matplotlib's ``imshow(extent=...)``)."""
        x0, y0 = self.origin
        return (x0, x0 + self.shape[1] * self.dx, y0, y0 + self.shape[0] * self.dx)


def node_grid(arrays: dict[str, np.ndarray], dx: float | None = None) -> NodeGrid:
    """The node grid stored in result.npz (``dx``, ``grid``, ``grid_shape``, ``grid_origin``).

    Files written before those arrays were stored get them from the coordinates: ``dx`` (e.g. the manifest's)
    when given, else the smallest gap between node columns.
    """
    if "grid" in arrays and "dx" in arrays:
        shape = tuple(int(v) for v in arrays["grid_shape"])
        return NodeGrid(
            float(arrays["dx"]),
            np.asarray(arrays["grid"], np.int64),
            (shape[0], shape[1]),
            np.asarray(arrays["grid_origin"], float),
        )
    x = np.asarray(arrays["x"], float)
    if dx is None:
        gaps = np.diff(np.unique(np.round(x[:, 0], 12)))
        gaps = gaps[gaps > 1e-12]
        if not len(gaps):
            raise ValueError("cannot tell the grid spacing of a one-column result without dx")
        dx = float(gaps.min())
    lo = x.min(axis=0)
    index = np.rint((x - lo) / dx).astype(np.int64)
    ny, nx = (index.max(axis=0) + 1)[::-1]
    return NodeGrid(float(dx), index, (int(ny), int(nx)), lo - 0.5 * dx)
