"""Adaptive dynamic relaxation (pdfail.solver.relaxation) reaches static solutions.

- the fictitious density bounds the stiffness: every eigenvalue of Λ⁻¹K lies below 4, the limit of central
  differences with Δt = 1, and not far below (the bound is not so loose that convergence crawls);
- a plate in uniaxial tension whose boundary layer holds the affine field relaxes to Hooke's uniform strain;
- a plate with free sides relaxes to the solution of the assembled linear system (K u = 0, direct solve);
- under a ramped pull the load steps after the first start at the linear solution (scaled-increment predictor):
  each takes at most a tenth of the first step's iterations and equals the direct solution;
- a plate with a circular hole relaxes to Kirsch's field: concentration factor within the grid's error of 3;
- the fast path and the CSR kernels give the same iterates.
"""
import numpy as np
import pytest
import scipy.sparse.linalg as spla
from scipy import sparse

from pdfail.model.discretization import discretize
from pdfail.model.geometry import Circle, Difference, Rectangle, Segment
from pdfail.model.lps import build_model
from pdfail.model.materials import Material
from pdfail.solver.loading import Constraint, Loading, TimeFunction
from pdfail.solver.relaxation import ADRSettings, Relaxation, damping_coefficient, fictitious_density
from pdfail.solver.simulation import Simulation
from tests.helpers import PMMA, interior, plate


def power_iteration(sim, lam, iterations=300):
    """Largest eigenvalue of Λ⁻¹K with K u = -L(u) (tiny displacements: linear)."""
    rng = np.random.default_rng(1)
    u = rng.standard_normal(sim.u.shape) * 1e-9
    value = 0.0
    for _ in range(iterations):
        sim.u[:] = u
        sim.compute_forces()
        w = -sim.f / lam
        value = float((u * w).sum() / (u * u).sum())
        u = w / np.abs(w).max() * 1e-9
    return value


@pytest.mark.parametrize("plane,nu,scf", [("stress", 0.3, False), ("stress", 0.38, True), ("strain", 0.3, False),
                                          ("strain", 0.45, False)])
def test_fictitious_density_bounds_the_stiffness(plane, nu, scf):
    mat = Material(3e9, nu, 1190.0, plane)
    disc = discretize(Rectangle(0, 0, 0.03, 0.03), 1e-3, 3e-3, 5e-3, cracks=[Segment(0.01, 0.015, 0.02, 0.015)])
    model = build_model(disc, mat, surface_correction=scf)
    sim = Simulation(model, dt=1.0)
    lam_max = power_iteration(sim, fictitious_density(model, sim.alive))
    assert 1.0 < lam_max < 4.0  # stable for Δt = 1, and within 4x of the bound (Gershgorin)


def test_fictitious_density_follows_broken_bonds():
    """Crack faces make families one-sided; the bound recomputed on the intact bonds still holds."""
    model = plate(30, 30)
    sim = Simulation(model, dt=1.0)
    alive = sim.alive.copy()
    rng = np.random.default_rng(0)
    alive[rng.random(len(alive)) < 0.3] = 0  # one direction only: asymmetric families everywhere
    sim.set_alive(alive)
    assert power_iteration(sim, fictitious_density(model, sim.alive)) < 4.0


def test_damping_coefficient_is_twice_the_root_of_the_rayleigh_quotient():
    assert damping_coefficient(0.01, 1.0) == pytest.approx(0.2)
    assert damping_coefficient(-1.0, 1.0) == 0.0 and damping_coefficient(1.0, 0.0) == 0.0
    assert damping_coefficient(100.0, 1.0) < 2.0  # capped so that 2 - c stays positive


def affine_uniaxial(model, eps):
    x, y = model.disc.x[:, 0], model.disc.x[:, 1]
    xc, yc = model.disc.x.mean(axis=0)
    return np.vstack([-PMMA.nu * eps * (x - xc), eps * (y - yc)])


def test_plate_in_tension_relaxes_to_hookes_uniform_strain():
    """Boundary layer 2 (delta + dx) thick held at the uniaxial-stress field; the interior starts at rest."""
    model = plate(40, 40)
    sim = Simulation(model, dt=1.0, extra_fields=frozenset({"stress"}))
    eps = 1e-3
    target = affine_uniaxial(model, eps)
    relax = Relaxation(sim, ADRSettings(1, tolerance=1e-9), end_time=1.0)
    layer = ~interior(model, 2 * (model.disc.horizon + model.disc.dx))
    relax.free[:, layer] = 0
    sim.u[:, layer] = target[:, layer]
    iterations = relax.equilibrate()
    assert iterations > 50  # the interior had to move from rest
    F, _ = sim.deformation_gradient()
    inner = interior(model, 3 * model.disc.horizon)
    strain = np.vstack([F[inner, 0] - 1, F[inner, 3] - 1, 0.5 * (F[inner, 1] + F[inner, 2])])
    expected = np.array([-PMMA.nu * eps, eps, 0.0])[:, None]
    assert np.abs(strain - expected).max() < 1e-4 * eps  # uniform strain within 1e-4
    sim.compute_forces()
    s = sim.stress[:, inner]
    assert np.abs(s[1] / (PMMA.E * eps) - 1).max() < 1e-4  # Hooke: sigma_yy = E eps, sigma_xx = sigma_xy = 0
    assert np.abs(s[[0, 2]]).max() < 1e-4 * PMMA.E * eps


def stiffness(sim, h=1e-9):
    """The assembled linear stiffness K (2n x 2n, DOF order x then y) by unit displacements of size h."""
    n = sim.model.n_nodes
    cols = []
    for k in range(2 * n):
        sim.u[:] = 0.0
        sim.u.reshape(-1)[k] = h
        sim.compute_forces()
        cols.append(sparse.csc_matrix(-sim.f.reshape(-1, 1) / h))
    return sparse.hstack(cols).tocsc()


def test_free_sided_tension_relaxes_to_the_direct_static_solution():
    """Top and bottom rows pulled apart in y (x free), free sides: ADR equals K_ff u_f = -K_fc u_c solved directly."""
    model = plate(12, 16)
    d = model.disc
    y = d.x[:, 1]
    top, bottom = np.flatnonzero(y > 15e-3), np.flatnonzero(y < 1e-3)
    U = 1e-8  # tiny, so that the geometric nonlinearity of the force is below the tolerance
    loading = Loading(d.n_nodes, [Constraint(top, 1, "displacement", U), Constraint(bottom, 1, "displacement", -U)], [])
    sim = Simulation(model, loading, dt=1.0)
    relax = Relaxation(sim, ADRSettings(1, tolerance=1e-8), end_time=1.0)
    relax.load_step()
    u_adr = sim.u.reshape(-1).copy()
    K = stiffness(Simulation(model, dt=1.0))
    free = relax.free.reshape(-1) == 1
    u = np.zeros(2 * d.n_nodes)
    u[~free] = u_adr[~free]
    Kff = K[free][:, free] + 1e-12 * abs(K).max() * sparse.identity(int(free.sum()))  # x rigid translation is free
    u[free] = spla.spsolve(Kff.tocsc(), -K[free][:, ~free] @ u[~free])
    uy = slice(d.n_nodes, None)
    assert np.abs(u_adr[uy] - u[uy]).max() < 1e-5 * U
    sx = u[: d.n_nodes] - u[: d.n_nodes].mean()  # Poisson contraction, up to the free x translation
    ax = u_adr[: d.n_nodes] - u_adr[: d.n_nodes].mean()
    assert np.abs(ax - sx).max() < 1e-5 * U
    Ry_top = -sim.f[1][top].sum() * d.volume
    Ry_bottom = -sim.f[1][bottom].sum() * d.volume
    assert Ry_top > 0 and abs(Ry_top + Ry_bottom) < 1e-6 * Ry_top  # the supports balance


def direct_solution(K, free, u):
    """u with its free DOFs replaced by the solution of K_ff u_f = -K_fc u_c (x translation pinned softly)."""
    u = u.copy()
    Kff = K[free][:, free] + 1e-12 * abs(K).max() * sparse.identity(int(free.sum()))
    u[free] = spla.spsolve(Kff.tocsc(), -K[free][:, ~free] @ u[~free])
    return u


def test_ramped_load_steps_start_from_the_scaled_increment():
    """Free-sided plate pulled by a velocity ramped over the whole run: the grips' displacement grows as t², each
    increment (2k - 1)/(2k - 3) times the last. The scaled-increment predictor starts every step after the first at
    the linear solution up to the previous steps' convergence error, (1 + α) x tolerance with α <= 3, less than a
    decade above the tolerance; the first step from rest gains eight decades. So each later step takes at most a
    tenth of the first one's iterations (the secant u_k + (u_k - u_(k-1)) of earlier versions needed 52-65 of the
    first's 68 here), and every step's state is the direct solution at its displacement."""
    model = plate(12, 16)
    d = model.disc
    y = d.x[:, 1]
    top, bottom = np.flatnonzero(y > 15e-3), np.flatnonzero(y < 1e-3)
    V, N = 2e-8, 8  # final grip displacement V/2 = 1e-8: the geometric nonlinearity is below the tolerance
    ramp = TimeFunction("ramp", t_ramp=1.0)
    cons = [Constraint(top, 1, "velocity", V, ramp), Constraint(bottom, 1, "velocity", -V, ramp)]
    sim = Simulation(model, Loading(d.n_nodes, cons, []), dt=1.0)
    relax = Relaxation(sim, ADRSettings(N, tolerance=1e-8), end_time=1.0)
    K = stiffness(Simulation(model, dt=1.0))
    free = relax.free.reshape(-1) == 1
    iterations = []
    for _ in range(N):
        step = relax.load_step()
        iterations.append(step.iterations)
        U = 0.5 * V * step.time**2
        u_adr = sim.u.reshape(-1)
        u = direct_solution(K, free, u_adr)
        n = d.n_nodes
        assert np.abs(u_adr[n:] - u[n:]).max() < 1e-5 * U
        assert np.abs((u_adr[:n] - u_adr[:n].mean()) - (u[:n] - u[:n].mean())).max() < 1e-5 * U
    assert iterations[0] > 50  # from rest
    assert max(iterations[1:]) <= iterations[0] / 10


def kirsch(x, y, a, s, E, nu):
    """Infinite plane-stress plate with a hole of radius a under remote sigma_xx = s: (u (2,n), sxx (n,))."""
    mu, k = E / (2 * (1 + nu)), (3 - nu) / (1 + nu)
    r, t = np.hypot(x, y), np.arctan2(y, x)
    q = a / r
    c1, c3, s1, s3 = np.cos(t), np.cos(3 * t), np.sin(t), np.sin(3 * t)
    ux = a * s / (8 * mu) * ((k + 1) * c1 / q + 2 * q * ((1 + k) * c1 + c3) - 2 * q**3 * c3)
    uy = a * s / (8 * mu) * ((k - 3) * s1 / q + 2 * q * ((1 - k) * s1 + s3) - 2 * q**3 * s3)
    sxx = s * (1 - q**2 * (1.5 * np.cos(2 * t) + np.cos(4 * t)) + 1.5 * q**4 * np.cos(4 * t))
    return np.vstack([ux, uy]), sxx


def test_kirsch_displacements_give_kirsch_stress():
    """Guard of the reference field: Hooke's law applied to the displacement's derivatives gives sxx."""
    E, nu, h = PMMA.E, PMMA.nu, 1e-7
    x0, y0 = np.array([1.3, -0.2, 3.0]), np.array([0.4, 2.0, -1.0])
    ux = lambda dx, dy: kirsch(x0 + dx, y0 + dy, 1.0, 1.0, E, nu)[0]  # noqa: E731
    exx = (ux(h, 0)[0] - ux(-h, 0)[0]) / (2 * h)
    eyy = (ux(0, h)[1] - ux(0, -h)[1]) / (2 * h)
    assert np.allclose(E / (1 - nu**2) * (exx + nu * eyy), kirsch(x0, y0, 1.0, 1.0, E, nu)[1], rtol=1e-6)


def kirsch_factor(ratio: int) -> tuple[float, float, float]:
    """Hole radius a = ratio dx, delta = 3 dx, plate 10a x 10a whose outer layer (2 delta + dx) holds Kirsch's
    displacements for sigma_xx = 1 MPa, relaxed. Along theta = 90 deg: (largest error against Kirsch of the
    nodes beyond one horizon from the hole, / sigma; concentration factor extrapolated from them to the edge with
    Kirsch's form 1 + A (a/r)^2 + B (a/r)^4; largest nodal sigma_xx / sigma on the line)."""
    dx, s = 1e-3, 1e6
    a = ratio * dx
    R = 5 * a
    disc = discretize(Difference(Rectangle(-R, -R, R, R), (Circle(0.0, 0.0, a),)), dx, 3 * dx, 5e-3)
    model = build_model(disc, PMMA)
    sim = Simulation(model, dt=1.0, extra_fields=frozenset({"stress"}))
    x, y = disc.x[:, 0], disc.x[:, 1]
    u_ref, sxx_ref = kirsch(x, y, a, s, PMMA.E, PMMA.nu)
    relax = Relaxation(sim, ADRSettings(1, tolerance=1e-6), end_time=1.0)
    layer = np.maximum(abs(x), abs(y)) > R - 2 * disc.horizon - dx
    relax.free[:, layer] = 0
    sim.u[:, layer] = u_ref[:, layer]
    relax.equilibrate()
    sim.compute_forces()
    line = (abs(x) < dx) & (y > 0) & ~layer
    r, sxx = y[line], sim.stress[0][line] / s
    beyond = r >= a + disc.horizon
    err = float(np.abs(sxx[beyond] - sxx_ref[line][beyond] / s).max())
    A = np.vstack([(a / r[beyond]) ** 2, (a / r[beyond]) ** 4]).T
    coef = np.linalg.lstsq(A, sxx[beyond] - 1.0, rcond=None)[0]
    return err, 1.0 + float(coef.sum()), float(sxx.max())


def test_plate_with_a_hole_relaxes_to_kirschs_stress_concentration():
    """a = 10 dx: beyond one horizon the stress follows Kirsch within 3 % of 3 sigma; the extrapolated
    concentration factor is 2.83 (Kirsch: 3; the grid's error, of order delta / a = 0.3, is -5.6 %)."""
    err, K, peak = kirsch_factor(10)
    assert err < 0.03 * 3
    assert abs(K - 3.0) < 0.25
    assert peak < K  # the nodes sit at r >= a + dx/2 with one-sided families and read less than the edge value


@pytest.mark.slow
def test_kirsch_factor_approaches_three_as_the_hole_is_resolved():
    """a = 20 dx (40,000 nodes): K = 2.88, closer to 3 than at a = 10 dx."""
    (_, K10, _), (err, K20, _) = kirsch_factor(10), kirsch_factor(20)
    assert K10 < K20 < 3.0 and abs(K20 - 3.0) < 0.15 and err < 0.03 * 3


def test_fast_path_and_csr_kernels_give_the_same_iterates():
    """Structured-grid runs and CSR kernels alone: the first iterations agree to rounding; the damping estimate
    (a ratio over the degrees of freedom) then amplifies rounding, so the solves are compared where they end:
    at the converged state (tolerance 1e-8), before and after a criterion evaluation that breaks bonds."""
    from pdfail_plugins.critical_stretch import CriticalStretch

    model = plate(30, 20, cracks=[Segment(-1e-3, 10e-3, 10e-3, 10e-3)])
    d = model.disc
    y = d.x[:, 1]
    top, bottom = np.flatnonzero(y > 18e-3), np.flatnonzero(y < 2e-3)
    out = []
    for fast in (False, True):
        cons = [Constraint(top, 1, "displacement", 1e-4), Constraint(bottom, 1, "displacement", -1e-4)]
        sim = Simulation(model, Loading(d.n_nodes, cons, []), CriticalStretch({"s0": 4e-3}), dt=1.0, fast_path=fast)
        relax = Relaxation(sim, ADRSettings(1, tolerance=1e-8), end_time=1.0)
        relax.prescribe(1.0)
        relax.iterate(20)
        early = sim.u.copy()
        relax.equilibrate()
        before = sim.u.copy()
        broken = sim.apply_criterion()
        relax.equilibrate()
        out.append((early, before, sim.u.copy(), sim.alive.copy(), broken))
    (e0, b0, u0, a0, n0), (e1, b1, u1, a1, n1) = out
    scale = np.abs(u0).max()
    assert np.abs(e0 - e1).max() < 1e-12 * scale
    assert np.abs(b0 - b1).max() < 1e-6 * scale
    assert n0 == n1 > 0 and np.array_equal(a0, a1)
    assert np.abs(u0 - u1).max() < 1e-6 * scale


def test_local_relaxation_moves_only_the_patch_and_reaches_its_tolerance():
    """After the bonds of a node break, :meth:`Relaxation.equilibrate_near` moves only the nodes within
    ``local_radius`` horizons of the broken bonds' ends, and a whole-body force pass at its state finds their
    residual below the tolerance (the patch's CSR force pass is the body's)."""
    model = plate(40, 20)
    d = model.disc
    y = d.x[:, 1]
    top, bottom = np.flatnonzero(y > 19e-3), np.flatnonzero(y < 1e-3)
    U = 1e-7
    loading = Loading(d.n_nodes, [Constraint(top, 1, "displacement", U), Constraint(bottom, 1, "displacement", -U)], [])
    sim = Simulation(model, loading, dt=1.0)
    relax = Relaxation(sim, ADRSettings(1, tolerance=1e-8, local_radius=2.0), end_time=1.0)
    relax.load_step()
    centre = int(np.argmin(np.hypot(d.x[:, 0] - 20e-3, y - 10e-3)))
    row = np.arange(d.row_ptr[centre], d.row_ptr[centre + 1])
    into = np.flatnonzero(d.col == centre)
    alive = sim.alive.copy()
    alive[row], alive[into] = 0, 0
    sim.set_alive(alive)
    relax.lam = fictitious_density(model, sim.alive)
    ends = np.unique(np.concatenate([[centre], d.col[row]])).astype(np.int64)
    before = sim.u.copy()
    assert relax.equilibrate_near(ends, 1e-6) > 0
    moved = np.flatnonzero(np.abs(sim.u - before).max(axis=0) > 0)
    reach = np.min(np.hypot(*(d.x[moved][:, None, :] - d.x[ends][None, :, :]).transpose(2, 0, 1)), axis=1)
    assert len(moved) > 0 and reach.max() <= 2.0 * d.horizon * (1 + 1e-9)
    moving, _ = relax.patch(ends)
    sim.compute_forces()
    F = (sim.f + np.stack([loading.bx, loading.by]))[:, moving] * relax.free[:, moving]
    assert np.sqrt((F * F).sum()) <= 1.0001e-6 * relax.ext_peak
    assert relax.local_iterations > 0


def test_broken_ends_are_the_ends_of_the_bonds_the_criterion_broke():
    """``Simulation.broken_ends`` (what the local relaxation starts from) holds the end nodes of exactly the bonds
    that the last criterion application broke, and is empty after one that breaks nothing."""
    from pdfail.model.bond_index import sources_of
    from pdfail_plugins.critical_stretch import CriticalStretch

    model = plate(40, 20, cracks=[Segment(0.014, 0.01, 0.026, 0.01)])
    d = model.disc
    y = d.x[:, 1]
    top, bottom = np.flatnonzero(y > 19e-3), np.flatnonzero(y < 1e-3)
    U = 4e-6
    loading = Loading(d.n_nodes, [Constraint(top, 1, "displacement", U), Constraint(bottom, 1, "displacement", -U)], [])
    for s0, breaks in ((2e-4, True), (1.0, False)):
        sim = Simulation(model, loading, CriticalStretch({"s0": s0}), dt=1.0)
        relax = Relaxation(sim, ADRSettings(1, tolerance=1e-6), end_time=1.0)
        relax.prescribe(1.0)
        relax.equilibrate()
        alive = sim.alive.copy()
        assert (sim.apply_criterion() > 0) == breaks
        ks = np.flatnonzero(alive != sim.alive)
        expect = np.unique(np.concatenate([sources_of(ks, d.row_ptr), d.col[ks]]))
        assert np.array_equal(sim.broken_ends, expect) and (len(expect) > 0) == breaks
