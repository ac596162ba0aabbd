"""Adaptive dynamic relaxation (ADR) for quasi-static, displacement-controlled loading (Kilic & Madenci 2010).

Kilic B., Madenci E. (2010), Theor. Appl. Fract. Mech. 53:194. The static problem L(u) + b = 0 is solved as
the steady state of the damped fictitious dynamics  Λ ü + c Λ u̇ = F(u) = L(u) + b,  integrated by central
differences with a unit step (Δt = 1):

- fictitious diagonal density (their eq. 22, Gershgorin): λ_i = ¼ Δt² max over i's two rows of Σ_j |K_ij|,
  K = -∂L/∂u the linearised LPS stiffness (:func:`fictitious_density`);
- damping from the local (Rayleigh-quotient) stiffness each iteration (their eqs. 17-18):
  c^n = 2 sqrt(uᵀ ¹K u / uᵀ u), ¹K_ii = -(F_i^n - F_i^{n-1}) / (λ_i Δt v_i^{n-1/2}) over the free degrees of
  freedom (0 where v_i = 0; c = 0 when the quotient is not positive; c is capped at 1.9 so that 2 - c > 0);
- update (their eqs. 19-21): v^{1/2} = Δt F^0 / (2 λ),
  v^{n+1/2} = [(2 - c^n Δt) v^{n-1/2} + 2 Δt F^n / λ] / (2 + c^n Δt), u^{n+1} = u^n + Δt v^{n+1/2};
  prescribed degrees of freedom do not move. A node held along a unit direction n (a turned roller) moves along
  t = (-n_y, n_x) only, by the same update of its components F.t and v.t (:class:`_Directed`; λ is one number
  per node, so the update does not depend on the frame).

Convergence: ||F||₂ over the free degrees of freedom <= tolerance x max(||F_ext||₂, peak), with F_ext the body
forces on the free degrees of freedom and the reactions -(L + b) on the prescribed ones (all force densities;
V is uniform so the ratio is that of the nodal forces), and peak the largest ||F_ext||₂ of the converged states
so far, so that a body that has lost its load-carrying capacity (a crack through it) is not held to a
vanishing external force.

Load steps: step k of N holds the prescribed motion the explicit run reaches at the pseudo-time
t_k = (k / N) T (T the case's end time): a prescribed displacement u = value f(t_k), a prescribed velocity
u = value ∫_0^t_k f(t) dt, body forces and tractions b(t_k). Each step starts from the scaled-increment
predictor u_k + α_k Δu on the free degrees of freedom: Δu is what the previous step's first equilibrium moved
them (its response to the load increment, without the jumps of bonds it broke afterwards) and
α_k = (Δd_k · Δd_{k-1}) / |Δd_{k-1}|² the ratio of the prescribed increments (d: the constraints' amplitudes,
or the loads' when no constraint moves), so the start is exact for a linear elastic body under proportional
loading, ramps included. The step is equilibrated, then the criterion is evaluated at the converged state; while
it breaks bonds (at most ``max_reequilibrations`` times per load step) the state is re-equilibrated to the
looser ``cascade_tolerance`` and the criterion evaluated again; when it breaks nothing at such a state, the state
is equilibrated to ``tolerance`` and the criterion evaluated once more. So every recorded state is converged to
``tolerance`` and the criterion has been evaluated there; only the intermediate states of a running crack are
held to the looser tolerance. Those re-equilibrations move only the nodes within ``local_radius`` horizons of the
ends of the bonds just broken (the rest held; forces of the patch by the CSR kernels, the dilatation of its
families), so that a running crack costs iterations over a patch rather than over the body; when the criterion
breaks nothing at such a local state, the whole body is equilibrated to ``cascade_tolerance`` and the criterion
evaluated there before the state is taken to ``tolerance``. With a criterion that keeps the bond work (it accrues
on every force pass) and with ``local_radius`` 0 the re-equilibrations relax the whole body.
Reductions are summed in fixed chunks, so the iterates do not depend on the thread count.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numba as nb
import numpy as np
from scipy.spatial import cKDTree

from ..errors import UnstableError
from ..model.bond_expressions import dilatation_coefficient, theta_from_sum, unit_vector
from ..model.bond_index import bonds_of
from ..model.lps import Model
from .kernels import csr
from .kernels.arguments import State
from .loading import Constraint, DirectedConstraint
from .simulation import Simulation

#: nodes per reduction chunk (fixed, so sums do not depend on the thread count)
CHUNK = 4096
#: cap of the damping coefficient (2 - c must stay > 0 in the update)
C_MAX = 1.9
#: what a load step's current state is converged to (:meth:`Relaxation.load_step`)
_FULL, _CASCADE, _LOCAL = 0, 1, 2


class NotConvergedError(UnstableError):
    """An equilibrium solve did not reach the tolerance within ``max_iterations``."""


@dataclass(frozen=True)
class ADRSettings:
    """``load_steps`` N; ``tolerance`` on the relative residual; ``max_iterations`` per equilibrium solve;
    ``max_reequilibrations`` (>= 1): criterion evaluations that break bonds, each followed by a re-equilibration,
    per load step; ``cascade_factor``: the re-equilibrations between two criterion evaluations of a running
    crack stop at ``cascade_factor x tolerance`` (1: every state at ``tolerance``); ``local_radius``: they move
    only the nodes within this many horizons of the ends of the bonds just broken, the rest held (0: the whole
    body)."""

    load_steps: int
    tolerance: float = 1e-4
    max_iterations: int = 100_000
    max_reequilibrations: int = 50
    cascade_factor: float = 10.0
    local_radius: float = 3.0

    @property
    def cascade_tolerance(self) -> float:
        """The relative residual of the intermediate states of a running crack (below 1)."""
        return min(self.cascade_factor * self.tolerance, math.sqrt(self.tolerance))


@dataclass
class LoadStep:
    """What one converged load step did (one history row)."""

    step: int
    time: float  # pseudo-time t_k, s
    iterations: int
    residual: float  # ||F_free|| / max(||F_ext||, peak) at the recorded state
    reequilibrations: int
    bound_reached: bool  # the last allowed re-equilibration was used
    broken_pairs: int  # total so far

    def row(self) -> dict:
        return asdict(self)


# ---------------------------------------------------------------- fictitious density
# Serial and without fastmath (unlike the model's set-up kernels): the density is the same to the last bit as
# the expressions evaluated in order.
@nb.njit(cache=True)
def _dilatation_row_sums(bonds, alive, st, lps, S, cx, cy):
    """S_i = Σ_l |∂θ_i/∂u_l|₁ (θ is linear in its bond sum) and (cx, cy) = Σ_j ω β V |ξ| n_ij (zero for a full,
    symmetric family); ``bonds``, ``st``, ``lps``: the named tuples of :mod:`pdfail.model.kernel_arrays`."""
    row_ptr, sid = bonds.row_ptr, bonds.sid
    L, s_wv = st.length, st.wv
    for i in range(len(row_ptr) - 1):
        sa = 0.0
        ax = 0.0
        ay = 0.0
        for k in range(row_ptr[i], row_ptr[i + 1]):
            if alive[k]:
                s = sid[k]
                w = s_wv[s] * L[s]
                nx, ny = unit_vector(st.xi_x[s], st.xi_y[s], L[s])
                sa += w * (abs(nx) + abs(ny))
                ax += w * nx
                ay += w * ny
        S[i] = theta_from_sum(lps.two_f, lps.inv_m[i], sa + abs(ax) + abs(ay))
        cx[i] = ax
        cy[i] = ay


@nb.njit(cache=True)
def _stiffness_row_bound(bonds, alive, st, lps, S, cx, cy, out):
    """out_i = max over i's x and y rows of Σ |K| for L_i = Σ_j ω β V n [a|ξ|(θ_i/m_i + θ_j/m_j) + B(1/m_i + 1/m_j) e]
    (docs/theory.md §2 with a = A - B/3; e = n·(u_j - u_i)): bond terms to i's and j's columns, θ_i and θ_j terms."""
    row_ptr, col, sid = bonds
    L, s_wv, inv_m, B, scf = st.length, st.wv, lps.inv_m, lps.B, lps.scf
    a = dilatation_coefficient(lps.A, lps.B)
    for i in range(len(row_ptr) - 1):
        rx = abs(a) * inv_m[i] * abs(cx[i]) * S[i]
        ry = abs(a) * inv_m[i] * abs(cy[i]) * S[i]
        for k in range(row_ptr[i], row_ptr[i + 1]):
            if alive[k]:
                s = sid[k]
                j = col[k]
                nx, ny = unit_vector(st.xi_x[s], st.xi_y[s], L[s])
                nx = abs(nx)
                ny = abs(ny)
                g = scf[k] if lps.use_scf else 1.0
                kb = 2.0 * s_wv[s] * B * (inv_m[i] + inv_m[j]) * g
                kt = s_wv[s] * abs(a) * L[s] * inv_m[j] * S[j] * g
                rx += kb * nx * (nx + ny) + kt * nx
                ry += kb * ny * (nx + ny) + kt * ny
        out[i] = max(rx, ry)


def fictitious_density(model: Model, alive: np.ndarray) -> np.ndarray:
    """λ_i = ¼ Σ_j |K_ij| (Δt = 1), the Gershgorin bound of the linearised LPS stiffness over the intact bonds
    (Kilic & Madenci 2010, eq. 22): every eigenvalue of Λ⁻¹K is <= 4, the central-difference limit for Δt = 1.
    Nodes without bonds get the median density (they feel no internal force)."""
    n = model.n_nodes
    S, cx, cy, out = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    bonds, st, lps = model.bonds, model.tables, model.constants
    _dilatation_row_sums(bonds, alive, st, lps, S, cx, cy)
    _stiffness_row_bound(bonds, alive, st, lps, S, cx, cy, out)
    pos = out > 0
    out[~pos] = float(np.median(out[pos])) if pos.any() else 1.0
    return 0.25 * out


# ---------------------------------------------------------------- the iteration
@nb.njit(inline="always", cache=True)
def _local_stiffness(F, F_old, lam, v):
    """¹K_ii = -(F^n - F^{n-1}) / (λ_i Δt v^{n-1/2}) of one degree of freedom (Kilic & Madenci 2010, eq. 18)."""
    return -(F - F_old) / (lam * v)


@nb.njit(inline="always", cache=True)
def _velocity(F, v, lam, c, first):
    """v^{n+1/2} of one free degree of freedom (Kilic & Madenci 2010, eqs. 19-20; Δt = 1)."""
    if first:
        return 0.5 * F / lam
    return ((2.0 - c) * v + 2.0 * F / lam) / (2.0 + c)


@nb.njit(inline="always", cache=True)
def _add_node_sums(i, f, b, f_old, v, u, lam, free, sums):
    """``sums`` = (Σ u ¹K u, Σ u², Σ F², Σ F_ext²) with node i's degrees of freedom added, in their order: F² and
    F_ext = b over its free ones, the reaction F² over its prescribed ones; ``b`` = (bx, by), read only."""
    bx, by = b
    num, den, res, ext = sums
    for d in range(2):
        bd = bx[i] if d == 0 else by[i]
        F = f[d, i] + bd
        if free[d, i]:
            res += F * F
            ext += bd * bd
            den += u[d, i] * u[d, i]
            if v[d, i] != 0.0:
                num += _local_stiffness(F, f_old[d, i], lam[i], v[d, i]) * u[d, i] * u[d, i]
        else:
            ext += F * F
    return num, den, res, ext


@nb.njit(parallel=True, cache=True)
def _measure(f, bx, by, f_old, v, u, lam, free, part):
    """Per chunk: Σ u ¹K u, Σ u², Σ F² over the free DOFs, Σ F_ext² (body forces free, reactions prescribed)."""
    n = f.shape[1]
    b = (bx, by)
    for c in nb.prange(part.shape[0]):
        sums = (0.0, 0.0, 0.0, 0.0)
        for i in range(c * CHUNK, min(n, (c + 1) * CHUNK)):
            sums = _add_node_sums(i, f, b, f_old, v, u, lam, free, sums)
        for k in range(4):
            part[c, k] = sums[k]


@nb.njit(inline="always", cache=True)
def _advance_node(i, f, b, f_old, v, u, lam, free, c, first):
    """The central-difference update of node i's free DOFs, and F^n of both kept for the next stiffness estimate;
    ``b`` = (bx, by), the body forces (a tuple: read only)."""
    bx, by = b
    for d in range(2):
        F = f[d, i] + (bx[i] if d == 0 else by[i])
        if free[d, i]:
            v[d, i] = _velocity(F, v[d, i], lam[i], c, first)
            u[d, i] += v[d, i]
        f_old[d, i] = F


@nb.njit(parallel=True, cache=True)
def _advance(f, bx, by, f_old, v, u, lam, free, c, first):
    """Central-difference update of the free DOFs (module doc); stores F^n for the next stiffness estimate."""
    b = (bx, by)
    for i in nb.prange(f.shape[1]):
        _advance_node(i, f, b, f_old, v, u, lam, free, c, first)


@nb.njit(cache=True)
def _measure_nodes(nodes, f, bx, by, f_old, v, u, lam, free, out):
    """:func:`_measure` over the listed nodes, in their order (serial): out = (Σ u ¹K u, Σ u², Σ F²) of their
    free DOFs."""
    b = (bx, by)
    sums = (0.0, 0.0, 0.0, 0.0)
    for i in nodes:
        sums = _add_node_sums(i, f, b, f_old, v, u, lam, free, sums)
    for k in range(3):
        out[k] = sums[k]


@nb.njit(cache=True)
def _advance_nodes(nodes, f, b, f_old, v, u, lam, free, c, first):
    """:func:`_advance` of the listed nodes only (the others are held); ``b`` = (bx, by), read only (serial)."""
    for i in nodes:
        _advance_node(i, f, b, f_old, v, u, lam, free, c, first)


def amplitude(con: Constraint | DirectedConstraint, t: float) -> float:
    """The displacement a constraint prescribes at pseudo-time t: value f(t_k), or value ∫_0^t f for a velocity."""
    return con.value * (con.fn(t) if con.kind == "displacement" else con.fn.integral(t))


class _Directed:
    """The nodes of the loading's directed constraints (held along n, free along t = (-n_y, n_x)): the ADR
    update and sums of their t components, which the kernels (grid components) leave out."""

    def __init__(self, directed):
        self.constraints = directed
        self.nodes = np.concatenate([d.nodes for d in directed]).astype(np.int64)
        self.tx = np.concatenate([np.full(len(d.nodes), -d.direction[1]) for d in directed])
        self.ty = np.concatenate([np.full(len(d.nodes), d.direction[0]) for d in directed])

    def along_t(self, w) -> np.ndarray:
        return w[0][self.nodes] * self.tx + w[1][self.nodes] * self.ty

    def forces(self, f, bx, by) -> np.ndarray:
        """F = f + b at the nodes, (2, k)."""
        i = self.nodes
        return np.stack([f[0][i] + bx[i], f[1][i] + by[i]])

    def sums(self, f, bx, by, f_old, v, u, lam) -> np.ndarray:
        """What :func:`_measure` sums over free DOFs, for the t components: (num, den, res, -F.t^2 for ext)."""
        F = self.forces(f, bx, by)
        ft, vt, ut = F[0] * self.tx + F[1] * self.ty, self.along_t(v), self.along_t(u)
        moving = vt != 0.0
        ft_old = self.along_t(f_old)
        num = float(np.sum(-(ft[moving] - ft_old[moving]) / (lam[self.nodes][moving] * vt[moving]) * ut[moving] ** 2))
        return np.array([num, float(np.sum(ut * ut)), float(np.sum(ft * ft)), -float(np.sum(ft * ft))])

    def advance(self, f_old, v, u, lam, c: float, first: bool) -> None:
        """The central-difference update along t (after :func:`_advance` stored F^n in ``f_old``)."""
        ft, vt, lam_i = self.along_t(f_old), self.along_t(v), lam[self.nodes]
        vt = 0.5 * ft / lam_i if first else ((2.0 - c) * vt + 2.0 * ft / lam_i) / (2.0 + c)
        for d, t in ((0, self.tx), (1, self.ty)):
            v[d][self.nodes] = vt * t
            u[d][self.nodes] += vt * t

    def prescribe(self, u, t: float) -> None:
        """u.n on each constraint's nodes to its value at pseudo-time t; u.t unchanged."""
        for con in self.constraints:
            dn = amplitude(con, t) - con.normal(u)
            u[0][con.nodes] += dn * con.direction[0]
            u[1][con.nodes] += dn * con.direction[1]


def damping_coefficient(num: float, den: float) -> float:
    """c = 2 sqrt(num/den) (Kilic & Madenci 2010, eq. 17), 0 when not positive, capped at :data:`C_MAX`."""
    if den <= 0.0 or num <= 0.0:
        return 0.0
    return min(2.0 * math.sqrt(num / den), C_MAX)


class Relaxation:
    """Quasi-static driver of a :class:`Simulation`: load steps, equilibrium by ADR, failure at converged states.

    ``end_time`` T maps load step k of N to the pseudo-time t_k = k T / N of the loading's time functions.
    The simulation's ``u`` is the state; its ``v`` and ``a`` stay zero (a static state); ``time`` is t_k
    and ``step_count`` the load steps done.
    """

    def __init__(self, sim: Simulation, settings: ADRSettings, end_time: float):
        self.sim = sim
        self.settings = settings
        self.end_time = float(end_time)
        n = sim.model.n_nodes
        self.free = np.ones((2, n), np.uint8)
        for con in sim.loading.constraints:
            self.free[con.component][con.nodes] = 0
        self.directed = _Directed(sim.loading.directed) if sim.loading.directed else None
        if self.directed is not None:
            self.free[:, self.directed.nodes] = 0
        self._extra = np.zeros(4)  # the directed nodes' t-component sums (num, den, res, ext)
        self.v = np.zeros((2, n))
        self.f_old = np.zeros((2, n))
        self.du = np.zeros((2, n))  # the previous step's elastic increment on the free DOFs (predictor)
        self.lam = fictitious_density(sim.model, sim.alive)
        self._part = np.zeros((max(1, -(-n // CHUNK)), 4))
        self.iterations = 0  # total over the run (whole-body iterations)
        self.local_iterations = 0  # total of the local relaxations (:meth:`equilibrate_near`)
        self.reequilibrations = 0
        # local relaxation: not with a criterion that keeps the bond work (it accrues on every force pass)
        work = "bond_work" in sim.needs or "node_work" in sim.needs
        self.local = settings.local_radius > 0 and not work
        self._tree: cKDTree | None = None  # of the node positions, built at the first local relaxation
        self._state = State(sim.u[0], sim.u[1], sim.alive, sim.p, sim.q)
        self._no_stretch, self._no_extremes = np.zeros(1, np.float32), np.zeros((2, 1))
        self._sums = np.zeros(3)
        self.residual = 0.0  # of the last solve
        self.ext_peak = 0.0  # largest external force norm of the converged states (convergence reference)
        self._c = 0.0

    @property
    def step(self) -> int:
        return self.sim.step_count

    def pseudo_time(self, k: int) -> float:
        return self.end_time * k / self.settings.load_steps

    def prescribe(self, t: float) -> None:
        """Prescribed displacements and loads at pseudo-time t (module doc)."""
        sim = self.sim
        sim.loading.update_loads(t)
        for con in sim.loading.constraints:
            sim.u[con.component][con.nodes] = amplitude(con, t)
        if self.directed is not None:
            self.directed.prescribe(sim.u, t)

    def _sweep(self) -> tuple[float, float]:
        """Forces at the current u and the chunk sums of :func:`_measure`; returns (||F_free||, ||F_ext||)."""
        sim = self.sim
        sim.compute_forces()
        _measure(sim.f, sim.loading.bx, sim.loading.by, self.f_old, self.v, sim.u, self.lam, self.free, self._part)
        res, ext = self._part[:, 2].sum(), self._part[:, 3].sum()
        if self.directed is not None:
            args = (sim.f, sim.loading.bx, sim.loading.by, self.f_old, self.v, sim.u, self.lam)
            self._extra = self.directed.sums(*args)
            res, ext = res + self._extra[2], max(ext + self._extra[3], 0.0)
        return math.sqrt(res), math.sqrt(ext)

    def reference(self, ext: float) -> float:
        """The force norm the residual is measured against: max(||F_ext||, its peak at converged states)."""
        return max(ext, self.ext_peak)

    def iterate(self, n: int) -> None:
        """Exactly ``n`` ADR iterations without a convergence test (for ``pdfail bench --solver adr``)."""
        for it in range(n):
            self._sweep()
            self._update(it == 0)

    def _update(self, first: bool) -> None:
        sim = self.sim
        num, den = self._part[:, 0].sum(), self._part[:, 1].sum()
        if self.directed is not None:
            num, den = num + self._extra[0], den + self._extra[1]
        self._c = 0.0 if first else damping_coefficient(num, den)
        _advance(sim.f, sim.loading.bx, sim.loading.by, self.f_old, self.v, sim.u, self.lam, self.free, self._c, first)
        if self.directed is not None:
            self.directed.advance(self.f_old, self.v, sim.u, self.lam, self._c, first)

    def equilibrate(self, tolerance: float | None = None) -> int:
        """ADR from the current u (zero fictitious velocity) to ``tolerance`` (default the settings'); returns
        the iterations.

        Raises :class:`NotConvergedError` after ``max_iterations``."""
        s = self.settings
        tol = s.tolerance if tolerance is None else tolerance
        self.v.fill(0.0)
        for it in range(s.max_iterations + 1):
            res, ext = self._sweep()
            ref = self.reference(ext)
            if res <= tol * ref:
                self.residual = res / ref if ref > 0 else 0.0
                self.ext_peak = ref
                self.iterations += it
                return it
            if not math.isfinite(res):
                break
            if it < s.max_iterations:
                self._update(it == 0)
        ratio = res / ref if ref > 0 else math.inf
        if not math.isfinite(ratio):
            raise NotConvergedError(f"adr: load step {self.step + 1} diverged (non-finite residual)")
        raise NotConvergedError(
            f"adr: load step {self.step + 1} did not converge within {s.max_iterations} "
            f"iterations (residual {ratio:.3g} > tolerance {tol:g}); raise "
            "solver.max_iterations or solver.load_steps"
        )

    def patch(self, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(moving, halo): the nodes within ``local_radius`` horizons of the nodes ``ends`` (sorted, int64), and
        those with their families, whose dilatation the moving nodes' forces read."""
        disc = self.sim.model.disc
        if self._tree is None:
            self._tree = cKDTree(disc.x)
        near = self._tree.query_ball_point(disc.x[ends], self.settings.local_radius * disc.horizon)
        moving = np.unique(np.concatenate([np.asarray(k, np.int64) for k in near]))
        ks, _ = bonds_of(moving, disc.row_ptr)
        halo = np.unique(np.concatenate([moving, disc.col[ks].astype(np.int64)]))
        return moving, halo

    def _local_forces(self, moving: np.ndarray, halo: np.ndarray) -> None:
        """The internal forces of the ``moving`` nodes at the current u (CSR kernels; the dilatation of ``halo``)."""
        sim, m = self.sim, self.sim.model
        csr.dilatation(halo, m.bonds, m.tables, m.constants, self._state, sim.theta)
        csr.force_state_coefficients(sim.theta, m.constants, sim.p, sim.q)
        csr.force(moving, m.bonds, m.tables, m.constants, self._state, sim.f, self._no_stretch, self._no_extremes)

    def equilibrate_near(self, ends: np.ndarray, tolerance: float) -> int:
        """ADR of the nodes near ``ends`` (:meth:`patch`), all others held, from zero fictitious velocity until
        their residual is <= ``tolerance`` x the last converged reference; returns the iterations (counted in
        ``local_iterations``). The forces elsewhere are stale until the next force pass.

        Raises :class:`NotConvergedError` after ``max_iterations``."""
        sim, s = self.sim, self.settings
        ld = sim.loading
        moving, halo = self.patch(ends)
        self.v[:, moving] = 0.0
        ref = self.ext_peak
        res = math.inf
        for it in range(s.max_iterations + 1):
            self._local_forces(moving, halo)
            _measure_nodes(moving, sim.f, ld.bx, ld.by, self.f_old, self.v, sim.u, self.lam, self.free, self._sums)
            res = math.sqrt(self._sums[2])
            if res <= tolerance * ref:
                self.local_iterations += it
                return it
            if not math.isfinite(res) or it == s.max_iterations:
                break
            c = 0.0 if it == 0 else damping_coefficient(self._sums[0], self._sums[1])
            _advance_nodes(moving, sim.f, (ld.bx, ld.by), self.f_old, self.v, sim.u, self.lam, self.free, c, it == 0)
        raise NotConvergedError(
            f"adr: load step {self.step + 1}: the relaxation near the new crack faces did not converge within "
            f"{s.max_iterations} iterations (residual {res / ref if ref > 0 else math.inf:.3g} > tolerance "
            f"{tolerance:g})"
        )

    def drive(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The loading's amplitudes at pseudo-time t, each weighted by the root of its node count: (constraints'
        prescribed displacements, loads' body forces)."""
        ld = self.sim.loading
        cons: list[Constraint | DirectedConstraint] = [*ld.constraints, *ld.directed]
        disp = [amplitude(c, t) * len(c.nodes) ** 0.5 for c in cons]
        loads = [f.value * f.fn(t) * len(f.nodes) ** 0.5 for f in ld.loads]
        return np.array(disp, float), np.array(loads, float)

    def increment_ratio(self, k: int) -> float:
        """α_k = (Δd_k · Δd_{k-1}) / |Δd_{k-1}|² of the prescribed displacements (of the loads when no
        constraint moved in step k - 1; 1 when nothing did): the predictor's scale (module doc)."""
        if k < 2:
            return 0.0
        now, last, before = (self.drive(self.pseudo_time(j)) for j in (k, k - 1, k - 2))
        for d1, d0 in ((now[0] - last[0], last[0] - before[0]), (now[1] - last[1], last[1] - before[1])):
            norm = float(d0 @ d0)
            if norm > 0.0:
                return float(d1 @ d0) / norm
        return 1.0

    def load_step(self) -> LoadStep:
        """Advance one load step: predictor, prescribed motion, equilibrium, failure with re-equilibration."""
        sim, s = self.sim, self.settings
        k = self.step + 1
        u_now = sim.u.copy()
        sim.u += self.increment_ratio(k) * self.du  # scaled-increment predictor (du is zero on prescribed DOFs)
        t = self.pseudo_time(k)
        self.prescribe(t)
        iters = self.equilibrate()
        self.du = np.where(self.free == 1, sim.u - u_now, 0.0)
        # the current state: whole body at the tolerance (FULL), at the cascade tolerance (CASCADE), or only the
        # nodes near the last broken bonds relaxed (LOCAL)
        reeq, state = 0, _FULL
        while sim.criterion is not None and reeq < s.max_reequilibrations:
            if sim.apply_criterion() > 0:
                self.lam = fictitious_density(sim.model, sim.alive)  # crack faces change the stiffness bound
                if self.local:
                    self.equilibrate_near(sim.broken_ends, s.cascade_tolerance)
                    state = _LOCAL
                else:
                    iters += self.equilibrate(s.cascade_tolerance)
                    state = _CASCADE
                reeq += 1
            elif state == _LOCAL:
                iters += self.equilibrate(s.cascade_tolerance)
                state = _CASCADE
            elif state == _CASCADE:
                iters += self.equilibrate()
                state = _FULL
            else:
                break
        if state != _FULL:
            iters += self.equilibrate()
        self.reequilibrations += reeq
        sim.time = t
        sim.step_count = k
        return LoadStep(k, t, iters, self.residual, reeq, reeq == s.max_reequilibrations, sim.broken_pairs)

    def run(self, *, on_step: Callable[[LoadStep], None] | None = None) -> None:
        """Run the remaining load steps; ``on_step`` after each converged one."""
        while self.step < self.settings.load_steps:
            rec = self.load_step()
            if on_step is not None:
                on_step(rec)

    def summary(self) -> dict:
        """For the run manifest: settings, load steps done, iteration and re-equilibration totals."""
        return {
            **asdict(self.settings),
            "load_steps_done": self.step,
            "iterations": self.iterations,
            "local_iterations": self.local_iterations,
            "reequilibrations": self.reequilibrations,
        }

    # ---------------------------------------------------------------- checkpoint
    def state(self) -> dict[str, np.ndarray]:
        """What a restart needs beyond the simulation's state (at a load-step boundary)."""
        return {
            "du": self.du.copy(),
            "counters": np.array([self.iterations, self.reequilibrations, self.local_iterations], np.int64),
            "norms": np.array([self.residual, self.ext_peak]),
        }

    def restore(self, state: dict[str, np.ndarray]) -> None:
        """After the simulation's state; a checkpoint of pdfail 0.2.0 holds the previous state (``u_prev``)
        instead of the increment, whose secant is what its predictor used."""
        if "du" in state:
            self.du[:] = state["du"]
        else:
            self.du[:] = np.where(self.free == 1, self.sim.u - state["u_prev"], 0.0)
        counters = [int(x) for x in state["counters"]] + [0]  # pdfail 0.3.0 kept no local count
        self.iterations, self.reequilibrations, self.local_iterations = counters[:3]
        self.residual, self.ext_peak = (float(x) for x in state["norms"])
        self.lam = fictitious_density(self.sim.model, self.sim.alive)
