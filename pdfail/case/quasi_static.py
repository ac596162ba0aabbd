"""The adr solver in a case run: the relaxation driver of a built case, reactions, and the load-step history.

One history row per converged load step (the load-displacement curve), written to ``history.csv``: the
step, its pseudo-time, iterations, relative residual, re-equilibrations, broken pairs, and for each node set
with a boundary condition the mean displacement (m) and the reaction (N) of its nodes,
R = -Σ_i (L_i + b_i) V_i (the force the support applies to the body; REFERENCE §2 for L).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.files import write_text
from ..solver.relaxation import ADRSettings, LoadStep, Relaxation
from ..solver.simulation import Simulation
from .build import BuiltCase

HISTORY = "history.csv"
STEP_COLUMNS = ("step", "time", "iterations", "residual", "reequilibrations", "bound_reached", "broken_pairs")


def make_relaxation(built: BuiltCase, sim: Simulation) -> Relaxation:
    """The relaxation driver of an adr case: its settings, load steps spanning the case's end time."""
    s = built.cfg.solver
    assert s.type == "adr"  # only called for adr cases
    settings = ADRSettings(s.load_steps, s.tolerance, s.max_iterations, s.max_reequilibrations)
    return Relaxation(sim, settings, built.end_time)


def reaction(sim: Simulation, nodes: np.ndarray) -> tuple[float, float]:
    """(Rx, Ry) in N: -Σ (L + b) V over ``nodes``, what the supports of those nodes apply to the body."""
    V = sim.model.disc.volume
    rx = -(sim.f[0][nodes] + sim.loading.bx[nodes]).sum() * V
    ry = -(sim.f[1][nodes] + sim.loading.by[nodes]).sum() * V
    return float(rx), float(ry)


def supported_sets(built: BuiltCase) -> dict[str, np.ndarray]:
    """The node sets that carry a boundary condition, in the order of the case file."""
    names = dict.fromkeys(bc.set for bc in built.cfg.boundary_conditions)
    return {name: built.node_sets[name] for name in names}


class LoadStepLog:
    """The load-step history of an adr run: rows in memory, ``history.csv`` rewritten atomically per row."""

    def __init__(self, built: BuiltCase, out: str | Path | None):
        self.sets = supported_sets(built)
        self.path = None if out is None else Path(out) / HISTORY
        self.columns = list(STEP_COLUMNS) + [f"{name}_{q}" for name in self.sets
                                             for q in ("ux_m", "uy_m", "Rx_N", "Ry_N")]
        self.rows: list[list[float]] = []

    def record(self, sim: Simulation, step: LoadStep) -> None:
        """Append the row of a converged load step (``sim`` at that state) and rewrite the file."""
        row = [float(getattr(step, c)) for c in STEP_COLUMNS]
        for nodes in self.sets.values():
            row += [float(sim.u[0][nodes].mean()), float(sim.u[1][nodes].mean()), *reaction(sim, nodes)]
        self.rows.append(row)
        self.write()

    def write(self) -> None:
        if self.path is None:
            return
        lines = [",".join(self.columns)]
        lines += [",".join(_fmt(c, v) for c, v in zip(self.columns, r, strict=True)) for r in self.rows]
        write_text(self.path, "\n".join(lines) + "\n")

    def array(self) -> np.ndarray:
        return np.array(self.rows, float).reshape(len(self.rows), len(self.columns))

    def restore(self, rows: np.ndarray) -> None:
        self.rows = [list(map(float, r)) for r in rows]


def _fmt(column: str, value: float) -> str:
    if column in ("step", "iterations", "reequilibrations", "bound_reached", "broken_pairs"):
        return str(int(value))
    return f"{value:.9g}"
