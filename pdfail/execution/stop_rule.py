"""The stop rule of a run (``time.stop``): end before ``end_time`` once the fracture is over.

Checked at each history.csv row only (explicit: every ``output.history_every`` steps; adr: every load step), so
the step loop pays nothing; the end time stays an upper bound.

- ``after_peak_quiet``: the load observable's force |F| (its column of history.csv,
  :func:`pdfail.config.case_file.load_observable`) has passed its peak and is below ``drop_fraction`` x the peak,
  and no bond has broken for ``after_peak_quiet`` seconds since the later of the peak and the last row at which
  the broken pairs grew.
- ``after_peak_drop``: the force |F| has fallen below ``drop_fraction`` x its peak and more pairs are broken than
  at the peak's row (the fall comes with fracture, not with a wave): a running crack, which keeps breaking bonds,
  ends the run here (a calibration's peak-force runs use it: pdfail.study.calibration).
- ``crack_quiet``: a crack has grown from a pre-crack (the crack zone, the 8-connected damaged zone of the node
  grid that holds a node within one horizon of a pre-crack, reaches a node farther than that) and the crack zone
  has not grown for ``crack_quiet`` seconds since the later of the force's peak and the last row at which it
  grew: the crack has arrested, whatever breaks elsewhere (a grip tearing). The zone is measured at rows where
  the broken pairs grew; a restarted run takes its last replayed break as the zone's last growth.
- ``crack_reaches_boundary``: a node of damage >= :data:`CRACK_DAMAGE`, within one dx of the body's outline and
  farther than one horizon from every pre-crack (an edge crack's mouth does not count), lies in the crack zone.
- ``every_tip_reaches_boundary``: for every pre-crack tip inside the body (pdfail.analysis.paths.crack_tips), the
  damaged zone grown from it (the crack zone with the pre-cracks' horizon band cut away farther than one horizon
  from that tip) holds a node within one dx of the outline or next to a ``no_fail`` node on the grid (a grip or a
  roller: the crack can grow no further), away from the pre-cracks. Never fires on a case without a tip.
The boundary rules are evaluated only at rows where the broken pairs grew.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import shapely
from scipy import ndimage

from ..analysis.paths import crack_tips
from ..config.case_file import StopCfg, load_observable
from ..solver.simulation import Simulation
from .analysis_setup import body_outline
from .build import BuiltCase

__all__ = ["CRACK_DAMAGE", "StopRule"]

#: Damage of a node in the cracked zone (the default threshold of the crack paths, pdfail.analysis.paths).
CRACK_DAMAGE = 0.35

_EIGHT = np.ones((3, 3), bool)  # 8-connectivity of the node grid


class StopRule:
    """The ``time.stop`` rules of one run; :meth:`check` takes each history row and says why to stop, if so."""

    def __init__(self, built: BuiltCase, stop: StopCfg, columns: Sequence[str]):
        self.stop = stop
        cols = list(columns)
        self.i_time, self.i_broken = cols.index("time_s"), cols.index("broken_pairs")
        self.i_force = None
        if stop.after_peak_quiet is not None or stop.after_peak_drop or stop.crack_quiet is not None:
            obs = load_observable(built.cfg)
            assert obs is not None  # the case validator requires one
            self.i_force = cols.index(f"{obs[0]}.f{obs[1]}_N")
        self.peak, self.t_peak, self.t_break = 0.0, 0.0, 0.0
        self.broken_at_peak = 0.0
        self.broken: float | None = None
        self.zone_nodes: int | None = None  # nodes of the crack zone at its last measurement (crack_quiet)
        self.zone_grown = False  # the crack zone reaches beyond the pre-cracks' horizon band
        self.t_zone = 0.0  # the last row at which the crack zone grew
        self.seeds: np.ndarray | None = None  # nodes within one horizon of a pre-crack
        self.band: np.ndarray | None = None  # the same as a mask of all nodes
        self.targets: np.ndarray | None = None  # nodes within one dx of the outline, away from the pre-cracks
        self.ends: np.ndarray | None = None  # targets of every_tip_reaches_boundary (outline and no_fail zones)
        self.tips: list[np.ndarray] = []  # per pre-crack tip: the nodes within one horizon of it
        self.cells: tuple[np.ndarray, np.ndarray] | None = None  # (row, column) of each node on the grid
        self.shape: tuple[int, ...] = (0, 0)
        if stop.crack_reaches_boundary or stop.every_tip_reaches_boundary or stop.crack_quiet is not None:
            self._crack_geometry(built)

    @classmethod
    def of(cls, built: BuiltCase, columns: Sequence[str]) -> StopRule | None:
        """The case's stop rule, or None without a ``time.stop`` block."""
        stop = built.cfg.time.stop
        return None if stop is None else cls(built, stop, columns)

    def _crack_geometry(self, built: BuiltCase) -> None:
        disc, cfg = built.disc, built.cfg
        pts = shapely.points(disc.x[:, 0], disc.x[:, 1])
        cracks = shapely.multilinestrings([[c.start, c.end] for c in cfg.precracks])
        outline = body_outline(cfg)
        near_crack = shapely.distance(pts, cracks) <= disc.horizon
        near_edge = shapely.distance(pts, outline.boundary) <= disc.dx
        self.band = near_crack
        self.seeds = np.flatnonzero(near_crack)
        self.targets = np.flatnonzero(near_edge & ~near_crack)
        grid = np.asarray(disc.grid, np.int64)
        self.cells = (grid[:, 1], grid[:, 0])
        self.shape = tuple(int(k) + 1 for k in grid.max(axis=0)[::-1])
        if not self.stop.every_tip_reaches_boundary:
            return
        ends = near_edge.copy()
        if built.protected is not None:  # the nodes next to a no_fail node on the grid (8-connected)
            image = self._image(built.protected)
            ends |= ndimage.binary_dilation(image, structure=_EIGHT)[self.cells] & ~built.protected
        self.ends = np.flatnonzero(ends & ~near_crack)
        precracks = [(c.start, c.end) for c in cfg.precracks]
        for tip in crack_tips(outline, precracks, 0.5 * disc.dx):
            self.tips.append(np.hypot(*(disc.x - np.asarray(tip)).T) <= disc.horizon)

    def observe(self, row: Sequence[float]) -> None:
        """Update the peak and the last break with one history row (also the rows before a restart)."""
        t, broken = float(row[self.i_time]), float(row[self.i_broken])
        if self.broken is not None and broken > self.broken:
            self.t_break = t
        self.broken = broken
        if self.i_force is not None:
            f = abs(float(row[self.i_force]))
            if f > self.peak:
                self.peak, self.t_peak, self.broken_at_peak = f, t, broken

    def check(self, sim: Simulation, row: Sequence[float]) -> str | None:
        """Observe ``row`` (the history row of ``sim``'s current state); the rule that ends the run, or None."""
        before = self.broken
        self.observe(row)
        t = float(row[self.i_time])
        grew = before is None or (self.broken or 0) > before
        quiet = self.stop.after_peak_quiet
        if self.i_force is not None and self.peak > 0:
            f = abs(float(row[self.i_force]))
            dropped = f < self.stop.drop_fraction * self.peak
            if dropped and quiet is not None and t - max(self.t_break, self.t_peak) >= quiet:
                return "after_peak_quiet"
            if dropped and self.stop.after_peak_drop and (self.broken or 0) > self.broken_at_peak:
                return "after_peak_drop"
        if self.seeds is None:
            return None
        first = self.stop.crack_quiet is not None and self.zone_nodes is None  # a restart measures the zone
        cracked = sim.damage() >= CRACK_DAMAGE if grew or first else None
        if self.stop.crack_quiet is not None and self._crack_quiet(cracked, t):
            return "crack_quiet"
        if cracked is None or not grew:
            return None
        if self.stop.crack_reaches_boundary and self._crack_at_boundary(cracked):
            return "crack_reaches_boundary"
        if self.stop.every_tip_reaches_boundary and self._every_tip_at_boundary(cracked):
            return "every_tip_reaches_boundary"
        return None

    def _image(self, nodes: np.ndarray) -> np.ndarray:
        """The node mask ``nodes`` as a boolean image of the node grid."""
        assert self.cells is not None
        image = np.zeros(self.shape, bool)
        image[self.cells[0][nodes], self.cells[1][nodes]] = True
        return image

    def _labels(self, cracked: np.ndarray) -> np.ndarray:
        """The 8-connected zone label of each node of ``cracked`` on the node grid (0 elsewhere)."""
        assert self.cells is not None
        labels, _ = ndimage.label(self._image(cracked), structure=_EIGHT)
        return labels[self.cells[0], self.cells[1]] * cracked

    def _crack_quiet(self, cracked: np.ndarray | None, t: float) -> bool:
        """Measure the crack zone when bonds broke (``cracked``); has it been still for ``crack_quiet`` s?"""
        assert self.seeds is not None and self.band is not None and self.stop.crack_quiet is not None
        if cracked is not None:
            labels = self._labels(cracked)
            zone = np.isin(labels, np.setdiff1d(labels[self.seeds], 0))
            n = int(np.count_nonzero(zone))
            if self.zone_nodes is None:
                self.t_zone = self.t_break  # a fresh run: 0; a restart: the last replayed break, at the latest
            elif n > self.zone_nodes:
                self.t_zone = t
            self.zone_nodes = n
            self.zone_grown = bool((zone & ~self.band).any())
        return self.zone_grown and self.peak > 0 and t - max(self.t_zone, self.t_peak) >= self.stop.crack_quiet

    def _crack_at_boundary(self, cracked: np.ndarray) -> bool:
        assert self.seeds is not None and self.targets is not None
        hit = self.targets[cracked[self.targets]]
        if not len(hit):
            return False
        labels = self._labels(cracked)
        return bool(np.intersect1d(labels[self.seeds], labels[hit]).any())

    def _every_tip_at_boundary(self, cracked: np.ndarray) -> bool:
        assert self.band is not None and self.ends is not None
        hit = self.ends[cracked[self.ends]]
        if not len(hit) or not self.tips:
            return False
        for near_tip in self.tips:
            grown = cracked & ~(self.band & ~near_tip)  # the band cut away but near this tip
            labels = self._labels(grown)
            if not np.intersect1d(labels[near_tip], labels[hit]).any():
                return False
        return True
