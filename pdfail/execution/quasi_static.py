"""The adr solver in a case run: the relaxation driver of a built case, reactions, and the load-step history.

One history row per converged load step (the load-displacement curve), written to ``history.csv``: ``step``,
``time_s`` (the step's pseudo-time), ``iterations`` (of the whole body; the local relaxations of a running crack
are counted in the manifest's ``adr`` block), ``residual`` (relative), ``reequilibrations``, ``bound_reached``;
for each node set of the history (:func:`pdfail.execution.history.history_set_names`) the mean displacement
``<set>.ux_m``, ``<set>.uy_m`` and the force the outside exerts on the body through it, ``<set>.fx_N``,
``<set>.fy_N`` (the reaction on prescribed components, the same columns and sign convention as the explicit
solver's history, :mod:`pdfail.solver.observables`); then ``strain_energy_J``,
``external_work_J`` (the trapezoidal work of the set forces over the load steps' mean displacements, exact for
grips that move rigidly), ``broken_bond_energy_J``, ``energy_residual_J`` (W - (U - U_0 + E_b)) and
``broken_pairs``. Kinetic energy and damping loss are those of fictitious dynamics and are left out.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.atomic import write_text
from ..solver.observables import EnergyLedger
from ..solver.relaxation import ADRSettings, LoadStep, Relaxation
from ..solver.simulation import Simulation
from .build import BuiltCase
from .history import ENERGY_COLUMNS as _ALL_ENERGY
from .history import SET_FIELDS

ENERGY_COLUMNS = tuple(c for c in _ALL_ENERGY if c not in ("kinetic_energy_J", "damping_loss_J"))

HISTORY = "history.csv"
STEP_COLUMNS = ("step", "time_s", "iterations", "residual", "reequilibrations", "bound_reached", "broken_pairs")


def make_relaxation(built: BuiltCase, sim: Simulation) -> Relaxation:
    """The relaxation driver of an adr case: its settings, load steps spanning the case's end time."""
    s = built.cfg.solver
    assert s.type == "adr"  # only called for adr cases
    settings = ADRSettings(s.load_steps, s.tolerance, s.max_iterations, s.max_reequilibrations)
    return Relaxation(sim, settings, built.end_time)


class LoadStepLog:
    """The load-step history of an adr run: rows in memory, ``history.csv`` rewritten atomically per row."""

    def __init__(self, built: BuiltCase, out: str | Path | None, sim: Simulation):
        self.sets = built.history_sets
        self.ledger = EnergyLedger.attach(sim)
        self.path = None if out is None else Path(out) / HISTORY
        self.columns = (
            [*STEP_COLUMNS[:-1]]
            + [f"{name}.{q}" for name in self.sets for q in SET_FIELDS]
            + list(ENERGY_COLUMNS)
            + ["broken_pairs"]
        )
        self.rows: list[list[float]] = []
        # the previous row's set displacements and forces: at first the state the run starts from, at rest
        self._last = np.zeros((len(self.sets), 4))

    def record(self, sim: Simulation, step: LoadStep) -> None:
        """Append the row of a converged load step (``sim`` at that state) and rewrite the file."""
        led = self.ledger
        row = [float(getattr(step, "time" if c == "time_s" else c)) for c in STEP_COLUMNS[:-1]]
        sets = []
        for nodes in self.sets.values():
            sets += [float(sim.u[0][nodes].mean()), float(sim.u[1][nodes].mean()), *led.set_force(sim, nodes)]
        now = np.array(sets, float).reshape(-1, 4)
        # trapezoidal work of the set forces on the set displacements since the previous row
        f_mean, du = 0.5 * (now[:, 2:] + self._last[:, 2:]), now[:, :2] - self._last[:, :2]
        led.reaction_work += float((f_mean * du).sum())
        self._last = now
        U, W, B = led.strain_energy(sim), led.external_work, led.broken_bond_energy
        row += [*sets, U, W, B, W - (U + B - led.initial_energy), float(sim.broken_pairs)]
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
        if self.rows:
            k = len(STEP_COLUMNS) - 1
            self._last = np.array(self.rows[-1][k : k + 4 * len(self.sets)], float).reshape(-1, 4)

    def as_dict(self) -> dict[str, np.ndarray]:
        """The recorded rows as {column: array}."""
        data = self.array()
        return {c: data[:, k] for k, c in enumerate(self.columns)}


def _fmt(column: str, value: float) -> str:
    if column in ("step", "iterations", "reequilibrations", "bound_reached", "broken_pairs"):
        return str(int(value))
    return f"{value:.9g}"
