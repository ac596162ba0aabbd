"""The explicit time loop (velocity-Verlet, paper eq. 9) and the invariants it owns:

- bond breaking is irreversible and symmetric (both directions of a pair break together);
- damage is derived from the bond flags, never stored as state;
- a criterion only *proposes* bonds to break; the solver applies the proposal after the step;
- only the fields a criterion (or the output) needs are computed.

The compiled calls of a step are data, (function, arguments) pairs (:meth:`Simulation.kernel_calls`): the
simulation executes these lists, and :func:`pdfail.solver.compile_ahead.prepare` reads the same lists to compile
every kernel for the very argument types the step will pass, before the first step. One source for both, so the
two cannot drift apart.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable

import numpy as np

from ..criteria.containment import call_bind, call_propose
from ..criteria.interface import CriterionContext, FailureCriterion, Fields
from ..errors import UnstableError
from ..model.bond_index import pair_slots, row_slots, slot_bonds, source_nodes, sources_of
from ..model.lps import RCOND_MIN, Model, strain_energy_density
from .fast_path import Strips
from .kernels import bonds as bond_kernels
from .kernels import csr, grid, integrate
from .kernels.arguments import ShapeTensors, State
from .loading import Loading
from .observables import EnergyLedger

#: One compiled call of a step: (function, arguments).
Call = tuple[Callable[..., object], tuple]


def _zero(a: np.ndarray) -> None:
    a.fill(0.0)


class Simulation:
    """One run of a model with a loading and (optionally) a failure criterion.

    ``fast_path=False`` sends every node through the CSR kernels instead of the structured-grid strips of
    :mod:`pdfail.solver.fast_path` (same results to rounding; for tests and comparisons)."""

    def __init__(
        self,
        model: Model,
        loading: Loading | None = None,
        criterion: FailureCriterion | None = None,
        *,
        dt: float,
        damping: float = 0.0,
        extra_fields: frozenset[str] = frozenset(),
        protected: np.ndarray | None = None,
        fast_path: bool = True,
    ):
        d = model.disc
        n, nb = d.n_nodes, d.n_bonds
        self.model = model
        self.loading = loading or Loading(n, [], [])
        self.criterion = criterion
        self.dt = float(dt)
        self.damping = float(damping)
        self.needs = frozenset(criterion.needs if criterion else ()) | frozenset(extra_fields)
        self.u = np.zeros((2, n))
        self.v = np.zeros((2, n))
        self.a = np.zeros((2, n))
        self.f = np.zeros((2, n))
        self.theta = np.zeros(n)
        self.p = np.zeros(n)
        self.q = np.zeros(n)
        self.alive = d.alive0.copy()
        self.strips = Strips(model, self.alive, enabled=fast_path)  # the structured-grid fast path (fast_path.py)
        # the model's and the simulation's arrays as the kernels read them (the same arrays, updated in place)
        self._bonds, self._tables, self._lps = model.bonds, model.tables, model.constants
        self._state = State(self.u[0], self.u[1], self.alive, self.p, self.q)
        self._allocate_fields(n, nb)
        # the each-pair-once forces and dilatation (without stress), unless the per-bond stretch is wanted or the
        # work is kept per pair: "node_work" runs keep the strip kernels' sums, to the last bit those of the energy
        # criterion before it needed "node_work" (it needed "stretch"), and as fast without the stretch writes
        self.pair_forces = "stretch" not in self.needs and "node_work" not in self.needs
        self.pair_dilatation = self.pair_forces and self.stress is None
        self._A = np.zeros(n if self.pair_dilatation else 1)
        self.protected = None if protected is None else np.asarray(protected, bool)  # nodes whose bonds never break
        self.time = 0.0
        self.step_count = 0
        self.broken_pairs = 0
        self.broken_ends = np.zeros(0, np.int64)  # end nodes of the bonds the last _apply broke (sorted)
        self._size = float(np.ptp(d.x, axis=0).max() + d.dx)
        self._ready = False
        self.ledger: EnergyLedger | None = None  # energy bookkeeping (pdfail.solver.observables), when attached
        if criterion is not None:
            ctx = CriterionContext.of(model.material, d)
            if criterion.context != ctx:  # build_case binds once already to validate the parameters
                call_bind(criterion, ctx)

    def _allocate_fields(self, n: int, nb: int) -> None:
        """The fields ``needs`` asks for; those not wanted are 1-element dummies, as the kernels fill an
        output only when it has a slot per bond or node."""
        self.stretch = np.zeros(nb if "stretch" in self.needs else 1, np.float32)
        self._extremes = np.zeros((2, n if "node_stretch" in self.needs else 1))
        self.stretch_max, self.stretch_min = self._extremes
        self.stress: np.ndarray | None = None
        self.stress_valid: np.ndarray | None = None
        self.strain: np.ndarray | None = None
        self.strain_valid: np.ndarray | None = None
        # K^-1 is cached (and rebuilt where bonds break) when the stress or the strain is computed from it
        self._shape_cached = "stress" in self.needs or "strain" in self.needs
        if self._shape_cached:
            valid = np.ones(n, np.uint8)
            if "stress" in self.needs:
                self.stress = np.zeros((3, n))
                self.stress_valid = valid
            if "strain" in self.needs:
                self.strain = np.zeros((3, n))
                self.strain_valid = valid
            self._shape = ShapeTensors(np.zeros((n, 3)), valid)
            self._update_shape_tensors(np.arange(n))
        else:
            self._shape = ShapeTensors(np.zeros((1, 3)), np.zeros(1, np.uint8))
        self._stress_out = self.stress if self.stress is not None else np.zeros((3, 1))
        # bond work: per directed bond for "bond_work" (row_slots), else each pair once for "node_work" (pair_slots:
        # half the memory and half the updates, column-major in each initial strip so that the strip kernel's
        # update is contiguous); see csr.accumulate_bond_work
        self._work: np.ndarray | None = None
        d = self.model.disc
        self._per_pair = "bond_work" not in self.needs and "node_work" in self.needs
        self._work_slots = np.zeros((4, 0), np.int64)  # no work kept: no layout
        if self._per_pair:
            blocks = list(zip(self.strips.start.tolist(), self.strips.length.tolist(), strict=True))
            self._work_slots = pair_slots(d.row_ptr, d.col, blocks)
        elif "bond_work" in self.needs:
            self._work_slots = row_slots(d.row_ptr)
        if "bond_work" in self.needs or "node_work" in self.needs:
            slots = int(self._work_slots[2].sum())
            self._work = np.zeros(slots)
            self._old = np.zeros((2, slots), np.float32)  # e and T of the last pass
            self._e_old, self._t_old = self._old
        self.work_max = np.zeros(n if "node_work" in self.needs else 1)

    @property
    def runs(self) -> Strips:
        """Deprecated alias of :attr:`strips` (a "run" is one simulation; the fast path's node sequences are
        strips)."""
        warnings.warn("Simulation.runs is deprecated; use Simulation.strips", DeprecationWarning, stacklevel=2)
        return self.strips

    # ------------------------------------------------------------------ state set-up
    def set_displacement(self, ux: np.ndarray, uy: np.ndarray) -> None:
        self.u[0][:] = ux
        self.u[1][:] = uy
        self._ready = False

    def set_alive(self, alive: np.ndarray) -> None:
        """Replace the bond flags (tests, restarts); cached shape tensors are rebuilt."""
        self.alive[:] = alive
        self.strips.reset(self.alive)
        if self._shape_cached:
            self._update_shape_tensors(np.arange(self.model.n_nodes))

    def set_velocity(self, vx: np.ndarray, vy: np.ndarray) -> None:
        self.v[0][:] = vx
        self.v[1][:] = vy

    # ------------------------------------------------------------------ physics
    def compute_forces(self) -> None:
        """One force pass: the calls of :meth:`force_calls`, in order."""
        for fn, args in self.force_calls():
            fn(*args)

    # ------------------------------------------------------------------ the compiled calls of a step
    def force_calls(self) -> list[Call]:
        """The calls of one force pass: dilatation (fused with F-bar and stress when needed), then force-state
        coefficients, pair forces (and stretch), then bond work (docs/theory.md §2-3, §5, paper eqs. 10-13).

        Nodes of intact strips take the structured-grid kernels: forces (and, without stress, the dilatation)
        each pair once unless the per-bond ``stretch`` field is wanted. All other nodes take the CSR kernels
        (same sums, each pair from both ends). Built anew on each pass: the fast-path partition changes as bonds
        break."""
        bonds, st, lps, state, shape = self._bonds, self._tables, self._lps, self._state, self._shape
        slow, strips = self.strips.slow, self.strips.tables
        stress = self._stress_out
        pairs = self.pair_forces
        calls: list[Call] = []
        if self.stress is not None:
            calls.append((csr.dilatation_and_stress, (slow, bonds, st, lps, state, shape, self.theta, stress)))
        else:
            calls.append((csr.dilatation, (slow, bonds, st, lps, state, self.theta)))
        if self.pair_dilatation:  # with stress, H needs every bond anyway: the full strip kernel is faster
            A = self._A
            calls.append((_zero, (A,)))
            calls += [(grid.dilatation_pairs, (parity, strips, st, state, A)) for parity in (0, 1)]
            calls.append((grid.finish_dilatation, (strips, lps, A, self.theta)))
        else:
            calls.append((grid.dilatation_strips, (strips, st, lps, state, shape, self.theta, stress)))
        if self.strain is not None:
            calls.append((csr.small_strain, (bonds, st, state, shape, self.strain)))
        calls.append((csr.force_state_coefficients, (self.theta, lps, self.p, self.q)))
        if pairs:  # strip nodes accumulate, so start from zero; the CSR kernel then assigns its own nodes
            calls += [(_zero, (self.f,)), (_zero, (self._extremes,))]
        calls.append((csr.force, (slow, bonds, st, lps, state, self.f, self.stretch, self._extremes)))
        work = (self._work_slots, self._e_old, self._t_old, self._work, self.work_max) if self._work is not None else ()
        # the strips' forces and bond work in one pass over their bonds, with the work once per pair and no stretch
        fused = bool(work) and self._per_pair and "stretch" not in self.needs
        if pairs:
            calls += [(grid.force_pairs, (parity, strips, st, state, self.f, self._extremes)) for parity in (0, 1)]
        elif fused:
            fw = (self._work_slots, self._old, self._work, self.work_max)
            calls.append((grid.force_and_work_strips, (strips, st, lps, state, self.f, self._extremes, *fw)))
        else:
            calls.append((grid.force_strips, (strips, bonds, st, state, self.f, self.stretch, self._extremes)))
        if work:
            calls.append((csr.accumulate_bond_work, (slow, bonds, st, lps, state, *work)))
        if work and not fused:
            calls.append((grid.bond_work_strips, (strips, self._work_slots, st, lps, state, *work[1:])))
        return calls

    def _integration_calls(self) -> list[Call]:
        """The velocity-Verlet drift and kick of one step (paper eq. 9)."""
        dt, inv_rho = self.dt, 1.0 / self.model.material.rho
        ld = self.loading
        return [
            (integrate.verlet_drift, (self.u, self.v, self.a, dt)),
            (integrate.verlet_kick, (self.v, self.a, self.f, ld.bx, ld.by, inv_rho, self.damping, dt)),
        ]

    def _damage_call(self, phi: np.ndarray) -> Call:
        """The damage field into ``phi`` (n,)."""
        return bond_kernels.damage, (self._bonds, self._tables, self.alive, phi)

    def _break_call(self, ks: np.ndarray) -> Call:
        """Breaking the bonds ``ks`` (int64) and their opposites."""
        return bond_kernels.break_bonds, (self._bonds, self.alive, ks)

    def _row_stretch_call(self, nodes: np.ndarray, offsets: np.ndarray, values: np.ndarray) -> Call:
        """The stretches of the CSR rows of ``nodes`` (int64) into ``values`` at ``offsets`` (int64)."""
        return bond_kernels.row_stretch, (nodes, offsets, self._bonds, self._tables, self._state, values)

    def _row_work_call(self, nodes: np.ndarray, offsets: np.ndarray, values: np.ndarray, out: np.ndarray) -> Call:
        """The per-bond ``values`` (kept at the bond-work slots) of the CSR rows of ``nodes`` into ``out``."""
        return csr.row_values, (nodes, offsets, self._bonds, self._work_slots, values, out)

    def kernel_calls(self) -> list[Call]:
        """What a run calls on every step and snapshot: the force pass, the integration and the damage field,
        and (with arguments of the same types) the bond breaking and, for a criterion that reads them, the row
        stretches."""
        ids = np.zeros(1, np.int64)
        calls = [*self.force_calls(), *self._integration_calls(), self._damage_call(np.empty(self.model.n_nodes))]
        calls.append(self._break_call(ids[:0].copy()))
        if "node_stretch" in self.needs:
            calls.append(self._row_stretch_call(ids[:0].copy(), ids.copy(), np.empty(0)))
        if self._work is not None:
            calls.append(self._row_work_call(ids[:0].copy(), ids.copy(), self._work, np.empty(0)))
        return calls

    def _accelerate(self) -> None:
        """a from the current forces: the kick's expression on whole arrays (numpy, as before the first step)."""
        inv_rho = 1.0 / self.model.material.rho
        a_of = integrate.acceleration.py_func
        self.a[0][:] = a_of(self.f[0], self.loading.bx, inv_rho, self.damping, self.v[0])
        self.a[1][:] = a_of(self.f[1], self.loading.by, inv_rho, self.damping, self.v[1])

    def _prepare(self) -> None:
        self.loading.update_loads(self.time)
        self.compute_forces()
        self._accelerate()
        self._ready = True

    def fields(self) -> Fields:
        d = self.model.disc
        ext = "node_stretch" in self.needs
        return Fields(
            step=self.step_count,
            time=self.time,
            row_ptr=d.row_ptr,
            col=d.col,
            sid=d.sid,
            stencil=d.stencil,
            alive=self.alive,
            stretch=self.stretch if "stretch" in self.needs else None,
            stress=self.stress,
            stress_valid=self.stress_valid,
            bond_work=self._work if "bond_work" in self.needs else None,
            stretch_max=self.stretch_max if ext else None,
            stretch_min=self.stretch_min if ext else None,
            row_stretch=self.row_stretch if ext else None,
            strain=self.strain,
            strain_valid=self.strain_valid,
            work_max=self.work_max if "node_work" in self.needs else None,
            row_work=self.row_work if "node_work" in self.needs else None,
        )

    def row_stretch(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(offsets, values): float64 stretch e/|xi| (0 for broken bonds) of the CSR rows of ``nodes``."""
        nodes = np.asarray(nodes, np.int64)
        offsets, values = self._row_offsets(nodes)
        fn, args = self._row_stretch_call(nodes, offsets, values)
        fn(*args)
        return offsets, values

    def row_work(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(offsets, values): the bond work (float64, J/m^6) of the CSR rows of ``nodes``, as :meth:`row_stretch`."""
        nodes = np.asarray(nodes, np.int64)
        offsets, values = self._row_offsets(nodes)
        assert self._work is not None  # asked for with "node_work" (or "bond_work")
        fn, args = self._row_work_call(nodes, offsets, self._work, values)
        fn(*args)
        return offsets, values

    def _row_offsets(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(offsets, an empty float64 buffer) for the concatenated CSR rows of ``nodes`` (int64)."""
        row_ptr = self.model.disc.row_ptr
        offsets = np.zeros(len(nodes) + 1, np.int64)
        np.cumsum(row_ptr[nodes + 1] - row_ptr[nodes], out=offsets[1:])
        return offsets, np.empty(offsets[-1])

    @property
    def work(self) -> np.ndarray | None:
        """The bond work per directed bond (n_bonds,) float64, J/m^6 per V_i V_j (both directions of a pair hold
        the same value), when "bond_work" or "node_work" is needed: the solver's array with "bond_work", else a
        copy expanded from the pair slots."""
        return None if self._work is None else self._per_bond(self._work)

    def _per_bond(self, values: np.ndarray) -> np.ndarray:
        """Bond-work slot values per directed bond: ``values`` itself when the slots are the bonds, else a copy."""
        d = self.model.disc
        if not self._per_pair:
            return values
        out = np.empty(d.n_bonds, values.dtype)
        fn, args = self._row_work_call(np.arange(d.n_nodes, dtype=np.int64), d.row_ptr, values, out)
        fn(*args)
        return out

    def step(self) -> None:
        """One velocity-Verlet step (paper eq. 9), then the criterion's proposal is applied."""
        if not self._ready:
            self._prepare()
        if self.ledger is not None:
            self.ledger.begin(self)
        dt, t = self.dt, self.time
        self.loading.before_drift(t, dt, self.u, self.v, self.a)
        drift, kick = self._integration_calls()
        drift[0](*drift[1])
        self.loading.update_loads(t + dt)
        self.compute_forces()
        kick[0](*kick[1])
        self.time = t + dt
        self.step_count += 1
        self.loading.after_kick(self.time, dt, self.v, self.a)
        if self.ledger is not None:
            self.ledger.end(self)
        if self.criterion is not None:
            self._apply(call_propose(self.criterion, self.fields()))

    def apply_criterion(self) -> int:
        """Evaluate the criterion at the current state (forces recomputed) and apply it; returns pairs broken."""
        before = self.broken_pairs
        self.compute_forces()
        if self.criterion is not None:
            self._apply(call_propose(self.criterion, self.fields()))
        return self.broken_pairs - before

    def _apply(self, ks: np.ndarray | None) -> None:
        """Break the proposed bonds ``ks`` (int64 indices from :func:`pdfail.criteria.containment.call_propose`);
        bonds already broken are skipped; ``broken_ends`` becomes the end nodes of those it broke."""
        self.broken_ends = np.zeros(0, np.int64)
        if ks is None:
            return
        ks = ks[self.alive[ks] != 0]
        if not len(ks):
            return
        d = self.model.disc
        src = sources_of(ks, d.row_ptr)
        if self.protected is not None:
            keep = ~(self.protected[src] | self.protected[d.col[ks]])
            ks, src = ks[keep], src[keep]
        if len(ks):
            ends = np.unique(np.concatenate([src, d.col[ks]]))  # K and the fast path change only here
            self.broken_ends = ends
            before = self.ledger.before_break(self, ends) if self.ledger is not None else None
            fn, args = self._break_call(ks)
            self.broken_pairs += int(fn(*args))  # type: ignore[call-overload]
            if self.ledger is not None:
                self.ledger.after_break(self, ends, before)
            self.strips.bonds_changed(ends)
            if self._shape_cached:
                self._update_shape_tensors(ends)

    def _update_shape_tensors(self, nodes: np.ndarray) -> None:
        nodes = np.asarray(nodes, np.int64)
        csr.inverse_shape_tensor(nodes, self._bonds, self._tables, self.alive, RCOND_MIN, *self._shape)

    def check_stable(self) -> None:
        u = self.u
        if not np.isfinite(u).all():
            raise UnstableError(
                f"the run went unstable at step {self.step_count} (t = {self.time:.4g} s): "
                "non-finite displacement; reduce dt"
            )
        umax = float(np.abs(u).max())
        if umax > self._size:
            raise UnstableError(
                f"the run went unstable at step {self.step_count} (t = {self.time:.4g} s): "
                f"displacement {umax:.3g} m exceeds the body size {self._size:.3g} m; reduce dt"
            )

    def run(
        self,
        n_steps: int,
        *,
        every: int = 0,
        on_output: Callable[[Simulation], None] | None = None,
        progress: Callable[[int], None] | None = None,
        check_every: int = 20,
        on_step: Callable[[Simulation], None] | None = None,
    ) -> float:
        """Advance ``n_steps``; call ``on_output`` when the step count is a multiple of ``every`` and after the
        last step, and ``on_step`` after every step. Counts are the run's (``step_count``), so a run continued
        from a checkpoint keeps the schedule of an uninterrupted one. Returns the wall time (s)."""
        t0 = _time.perf_counter()
        end = self.step_count + n_steps
        for _ in range(n_steps):
            self.step()
            s = self.step_count
            if s % check_every == 0 or s == end:
                self.check_stable()
            if every and on_output is not None and (s % every == 0 or s == end):
                on_output(self)
            if on_step is not None:
                on_step(self)
            if progress is not None:
                progress(1)
        return _time.perf_counter() - t0

    # ------------------------------------------------------------------ checkpoint
    def state(self) -> dict[str, np.ndarray]:
        """Everything the next step depends on (copies): motion, clock, bond flags, bond work; the fields the
        step recomputes (forces, dilatation, stress) are left out. :meth:`restore` continues bit-identically."""
        out = {
            "u": self.u.copy(),
            "v": self.v.copy(),
            "a": self.a.copy(),
            "f": self.f.copy(),
            "alive": self.alive.copy(),
            "clock": np.array([self.time]),
            "counts": np.array([self.step_count, self.broken_pairs], np.int64),
            "ready": np.array(self._ready),
        }
        if self._work is not None:  # per directed bond, whichever slots the run keeps
            out.update(
                {
                    k: self._per_bond(a).copy()
                    for k, a in (("work", self._work), ("e_old", self._e_old), ("t_old", self._t_old))
                }
            )
        return out

    def restore(self, state: dict[str, np.ndarray]) -> None:
        """Continue from :meth:`state`. The fast-path partition is rebuilt as the run left it (the initial strips,
        less the nodes that lost a bond since: :meth:`Strips.bonds_changed` gives the same strips whatever the order
        of the breaks), so every node takes the same kernels as before the interruption."""
        d = self.model.disc
        for name in ("u", "v", "a", "f"):
            if name in state:  # f: the last forces, for the energy ledger's first step (pdfail.solver.observables)
                getattr(self, name)[:] = state[name]
        self.time = float(state["clock"][0])
        self.step_count, self.broken_pairs = (int(c) for c in state["counts"])
        self.alive[:] = d.alive0
        self.strips.reset(self.alive)
        self.alive[:] = state["alive"]
        src = source_nodes(d.row_ptr)
        lost = np.unique(src[(d.alive0 != 0) & (self.alive == 0)])
        if len(lost):
            self.strips.bonds_changed(lost)
        if self._shape_cached:
            self._update_shape_tensors(np.arange(d.n_nodes))
        if self._work is not None:
            slots = slot_bonds(d.row_ptr, self._work_slots) if self._per_pair else slice(None)
            self._work[:] = state["work"][slots]
            self._e_old[:] = state["e_old"][slots]
            self._t_old[:] = state["t_old"][slots]
        self._ready = bool(state["ready"])

    # ------------------------------------------------------------------ derived quantities
    def damage(self) -> np.ndarray:
        phi = np.empty(self.model.n_nodes)
        fn, args = self._damage_call(phi)
        fn(*args)
        return phi

    def kinetic_energy(self) -> float:
        d = self.model.disc
        return 0.5 * self.model.material.rho * d.volume * float((self.v**2).sum())

    def strain_energy(self) -> float:
        W = strain_energy_density(self.model, self.u[0], self.u[1], self.alive)
        return float(W.sum() * self.model.disc.volume)

    def deformation_gradient(self) -> tuple[np.ndarray, np.ndarray]:
        """(F (n, 4) as Fxx, Fxy, Fyx, Fyy; valid (n,) uint8) over intact bonds (paper eq. 10)."""
        n = self.model.n_nodes
        F = np.empty((n, 4))
        valid = np.empty(n, np.uint8)
        csr.deformation_gradient(self._bonds, self._tables, self._state, RCOND_MIN, F, valid)
        return F, valid


def steps_for(end_time: float, dt: float) -> int:
    return max(1, math.ceil(end_time / dt - 1e-9))
