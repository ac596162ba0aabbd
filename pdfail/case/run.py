"""One simulation from a case: build, run with snapshots, write result.npz + manifest.json atomically.

The output folder is created only after the case has been fully built and checked, so bad input leaves
nothing behind. Snapshots are written as the run goes: an interrupted or unstable run keeps them.
The solver is the explicit time loop or, with ``solver: {type: adr}``, the quasi-static load steps of
:mod:`pdfail.case.quasi_static` (one ``history.csv`` row per converged load step). With
``output.checkpoint_every`` the run writes ``checkpoint.npz`` (:mod:`pdfail.case.restart`) and can be continued.
"""
from __future__ import annotations

import os
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..config.case_file import CaseCfg
from ..errors import ConfigError, CriterionFault, UnstableError
from ..interrupts import deferred
from ..io.files import write_json, write_npz
from ..io.provenance import config_hash, versions
from ..solver.relaxation import LoadStep
from ..solver.simulation import Simulation
from .build import BuiltCase, build_case
from .failure import write_bind_failure, write_error
from .quasi_static import LoadStepLog, make_relaxation
from .restart import RunRecord, read_checkpoint, remove_checkpoint, restore_checkpoint, write_checkpoint


@dataclass
class RunOutcome:
    status: str  # ok | unstable | interrupted (a criterion fault is raised, after writing status failed)
    sim: Simulation
    built: BuiltCase
    manifest: dict[str, Any]
    error: str = ""
    snapshots: list[tuple[float, np.ndarray]] = field(default_factory=list)
    broken_pairs: list[int] = field(default_factory=list)  # broken pairs at each snapshot

    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays of result.npz, in memory (see :func:`result_arrays`)."""
        return result_arrays(self.sim, self.snapshots, self.broken_pairs)


def prepare_output(out: str | Path) -> Path:
    """Check that the output folder can be written, leaving nothing behind: a temporary folder is created and
    removed in ``out`` or in its nearest existing parent (permission bits alone do not tell, e.g. for root
    or in /proc and /sys)."""
    if not str(out).strip():
        raise ConfigError("the output folder name is empty", file="--out")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError("exists and is not a folder", file=str(out))
    probe = out if out.exists() else next((p for p in out.parents if p.exists()), Path("."))
    if not probe.is_dir():
        raise ConfigError(f"output folder cannot be created: {probe} is not a folder", file=str(out))
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".pdfail-probe-", dir=probe))
    except OSError as exc:
        raise ConfigError(f"output folder cannot be written: no new entry can be made in {probe} "
                          f"({exc.strerror or exc})", file=str(out)) from None
    return out


def grid_arrays(disc) -> dict[str, np.ndarray]:
    """The node grid of result.npz: ``dx`` (m), ``grid`` (n,2) integer cell coordinates (ix, iy) of each node,
    ``grid_shape`` (rows, columns) = (ny, nx) and ``grid_origin`` (m), the lower-left corner of cell (0, 0):
    x = grid_origin + (grid + 0.5) dx."""
    grid = np.asarray(disc.grid, np.int32)
    shape = grid.max(axis=0)[::-1] + 1 if len(grid) else np.zeros(2, np.int64)
    origin = disc.x[0] - (grid[0] + 0.5) * disc.dx if len(grid) else np.zeros(2)
    return {"dx": np.array(float(disc.dx)), "grid": grid, "grid_shape": np.asarray(shape, np.int64),
            "grid_origin": np.asarray(origin, float)}


def result_arrays(sim: Simulation, snaps: list[tuple[float, np.ndarray]], broken: list[int]) -> dict[str, np.ndarray]:
    d = sim.model.disc
    arrays = {
        **grid_arrays(d),
        "x": d.x, "u": sim.u.T.copy(), "v": sim.v.T.copy(), "damage": sim.damage(), "time": np.array(sim.time),
        "snap_time": np.array([t for t, _ in snaps]),
        "snap_damage": np.array([phi for _, phi in snaps], np.float32).reshape(len(snaps), d.n_nodes),
        "snap_broken_pairs": np.array(broken, np.int64),
    }
    if sim.stress is not None:
        arrays["stress"] = sim.stress.T.copy()
        arrays["stress_valid"] = sim.stress_valid.copy()
    return arrays


def _manifest(built: BuiltCase, file: str | None, resolved: dict[str, Any], chash: str,
              extra: dict[str, Any] | None) -> dict[str, Any]:
    cfg = built.cfg
    return {
        "case": cfg.name, "case_file": file, "resolved_config": resolved, "config_hash": chash,
        "versions": versions(), "nodes": built.disc.n_nodes, "bonds": built.disc.n_bonds,
        "dx": built.disc.dx, "horizon": built.disc.horizon, "m": built.disc.m_ratio,
        "dt": built.dt, "dt_stable": built.dt_stable, "steps_planned": built.n_steps, "solver": cfg.solver.type,
        "criterion": cfg.criterion.name if cfg.criterion else None,
        "criterion_resolved": built.criterion.describe() if built.criterion else None,
        "threads": _threads(), **(extra or {}),
    }


class _CaseRun:
    """One run of a built case: the solver loop, snapshots, checkpoints and the files written as it goes."""

    def __init__(self, built: BuiltCase, out: str | Path | None, chash: str, manifest: dict[str, Any],
                 on_record: Callable[[Simulation], None] | None):
        self.built, self.out, self.chash, self.manifest, self.on_record = built, out, chash, manifest, on_record
        cfg = built.cfg
        self.sim = built.simulation()
        self.relax = make_relaxation(built, self.sim) if built.quasi_static else None
        self.log = LoadStepLog(built, out) if self.relax is not None else None
        self.rec = RunRecord([(0.0, self.sim.damage().astype(np.float32))], [0])
        self.every = max(1, built.n_steps // cfg.output.snapshots)
        self.checkpoint_every = cfg.output.checkpoint_every or 0
        self.t_start = time.perf_counter()

    def restart(self) -> None:
        """Continue from the run folder's checkpoint (ConfigError when there is none or it is another case's)."""
        if self.out is None:
            raise ConfigError("a restart needs the run folder of the interrupted run")
        self.rec = restore_checkpoint(read_checkpoint(self.out, self.chash), self.sim, self.relax)
        if self.log is not None and self.rec.history is not None:
            self.log.restore(self.rec.history)
        self.manifest["restarted_from_step"] = self.sim.step_count

    def write(self, status: str, error: str = "") -> None:
        sim = self.sim
        invalid = int((sim.stress_valid == 0).sum()) if sim.stress_valid is not None else None
        self.manifest.update(status=status, error=error, steps=sim.step_count, time=sim.time,
                             wall_s=round(time.perf_counter() - self.t_start, 3), broken_pairs=sim.broken_pairs,
                             stress_invalid_nodes=invalid)
        if self.relax is not None:
            self.manifest["adr"] = self.relax.summary()
        if self.out is not None:
            write_npz(Path(self.out) / "result.npz", **result_arrays(sim, self.rec.snapshots, self.rec.broken))
            write_json(Path(self.out) / "manifest.json", self.manifest)

    def on_output(self, s: Simulation) -> None:
        self.rec.snapshots.append((s.time, s.damage().astype(np.float32)))
        self.rec.broken.append(s.broken_pairs)
        if self.relax is None and self.on_record is not None:
            self.on_record(s)
        if self.out is not None and len(self.rec.snapshots) % 4 == 0:
            self.write("running")

    def after_step(self, s: Simulation) -> None:
        """Checkpoint every ``output.checkpoint_every`` steps (explicit) or load steps (adr)."""
        if self.out is not None and self.checkpoint_every and s.step_count % self.checkpoint_every == 0:
            if self.log is not None:
                self.rec.history = self.log.array()
            write_checkpoint(self.out, self.chash, s, self.rec, self.relax)

    def on_load_step(self, step: LoadStep) -> None:
        """The history row of a converged load step (the seam of the history output), snapshot, checkpoint."""
        sim = self.sim
        assert self.log is not None
        self.log.record(sim, step)
        if self.on_record is not None:
            self.on_record(sim)
        if step.step % self.every == 0 or step.step == self.built.n_steps:
            self.on_output(sim)
        self.after_step(sim)

    def execute(self, progress: bool | None) -> tuple[str, str, CriterionFault | None]:
        """Run the remaining steps; (status, error, fault) with status ok, unstable, interrupted or failed (a
        fault in the criterion's code, :class:`pdfail.errors.CriterionFault`)."""
        show = sys.stderr.isatty() if progress is None else progress
        bar = None
        if show:
            from tqdm import tqdm

            bar = tqdm(total=self.built.n_steps, initial=self.sim.step_count, unit="step", desc=self.built.cfg.name,
                       leave=False, mininterval=0.5)

        def load_step(step: LoadStep) -> None:
            self.on_load_step(step)
            if bar is not None:
                bar.update(1)

        try:
            if self.relax is not None:
                self.relax.run(on_step=load_step)
            else:
                self.sim.run(self.built.n_steps - self.sim.step_count, every=self.every, on_output=self.on_output,
                             progress=bar.update if bar else None, on_step=self.after_step)
        except UnstableError as exc:
            return "unstable", str(exc), None
        except CriterionFault as exc:
            return "failed", str(exc), exc
        except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM/SIGHUP as pdfail.errors.Interrupted
            return "interrupted", str(exc) or "interrupted by the user", None
        finally:
            if bar is not None:
                bar.close()
        return "ok", "", None


def run_built(built: BuiltCase, out: str | Path | None, *, progress: bool | None = None, file: str | None = None,
              extra_manifest: dict[str, Any] | None = None, restart: bool = False,
              on_record: Callable[[Simulation], None] | None = None) -> RunOutcome:
    """Run a built case; write into ``out`` (if given) as snapshots are taken and at the end.

    ``restart`` continues from ``out``'s checkpoint (:mod:`pdfail.case.restart`). ``on_record(sim)`` is called
    at each snapshot (explicit) or each converged load step (adr), after its history row."""
    resolved = built.cfg.model_dump(mode="json")
    chash = config_hash(resolved)
    run = _CaseRun(built, out, chash, _manifest(built, file, resolved, chash, extra_manifest), on_record)
    if restart:
        run.restart()
    status, error, fault = run.execute(progress)
    with deferred():  # a stop signal now would leave the manifest at "running"
        run.write(status, error)
        if fault is not None and out is not None:
            write_error(out, fault)
    if status not in ("interrupted", "failed"):
        remove_checkpoint(out)
    if fault is not None:
        raise fault
    return RunOutcome(status, run.sim, built, run.manifest, error, run.rec.snapshots, run.rec.broken)


def run_case(cfg: CaseCfg, out: str | Path | None, *, file: str | None = None, progress: bool | None = None,
             extra_manifest: dict[str, Any] | None = None, restart: bool = False,
             on_record: Callable[[Simulation], None] | None = None) -> RunOutcome:
    """Validate everything, then run and write. Nothing is written when the case is invalid; a fault in the
    criterion's code (:class:`pdfail.errors.CriterionFault`) writes error.txt and a ``failed`` manifest, then
    is raised.

    ``restart``: continue from ``out``'s checkpoint instead of step 0 (see :func:`run_built`)."""
    if out is not None:
        prepare_output(out)
    try:
        built = build_case(cfg, file=file)
    except CriterionFault as fault:  # the plugin's bind failed: keep the error with the run
        if out is not None:
            resolved = cfg.model_dump(mode="json")
            write_bind_failure(out, {"case": cfg.name, "case_file": file, "resolved_config": resolved,
                                     "config_hash": config_hash(resolved), "versions": versions(),
                                     "criterion": cfg.criterion.name if cfg.criterion else None,
                                     **(extra_manifest or {})}, fault)
        raise
    return run_built(built, out, progress=progress, file=file, extra_manifest=extra_manifest, restart=restart,
                     on_record=on_record)


def _threads() -> int:
    import numba

    return int(numba.get_num_threads())
