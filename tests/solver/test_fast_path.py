"""The structured-grid fast path (pdfail.solver.fast_path, pdfail.solver.kernels.grid) computes what the CSR kernels compute.

Every comparison runs the same Simulation twice, with ``fast_path=False`` (all nodes through the CSR
kernels) and with the default fast path, on bodies that exercise its edges: a pre-crack, a hole (offset
tables change row by row around it), a disc (one table per row), bond breaking (strips leave the fast path).
"""
import numpy as np
import pytest

from pdfail.model.geometry import Circle, Difference, Rectangle, Segment
from pdfail.solver.fast_path import MIN_STRIP, Strips, _update_open
from pdfail.solver.loading import Constraint, Loading
from pdfail.solver.simulation import Simulation
from pdfail_plugins.critical_stretch import CriticalStretch
from pdfail_plugins.mnsc import MNSC
from tests.helpers import plate

BODIES = {
    "cracked_plate": dict(nx=48, ny=40, cracks=[Segment(0.014, 0.02, 0.030, 0.02)]),
    "plate_with_hole": dict(shape=Difference(Rectangle(0.0, 0.0, 0.05, 0.04), (Circle(0.025, 0.02, 0.006),))),
    "disc": dict(shape=Circle(0.02, 0.02, 0.02)),
}


def smooth_field(model, seed=0):
    """A non-affine displacement field (strains ~1e-3) with a little noise, so every term is exercised."""
    x, y = model.disc.x[:, 0], model.disc.x[:, 1]
    rng = np.random.default_rng(seed)
    ux = 1e-3 * x + 2e-5 * np.sin(200 * y) + 1e-8 * rng.standard_normal(len(x))
    uy = -4e-4 * y + 3e-5 * np.cos(150 * x) * y / 0.04 + 1e-8 * rng.standard_normal(len(x))
    return ux, uy


def pair(model, criterion_cls, params, extra=frozenset()):
    sims = []
    for fast in (False, True):
        crit = criterion_cls(params) if criterion_cls else None
        sims.append(Simulation(model, None, crit, dt=0.7 * model.stable_dt(), fast_path=fast, extra_fields=extra))
    return sims


@pytest.mark.parametrize("body", sorted(BODIES))
def test_fast_path_is_used_and_partition_is_consistent(body):
    model = plate(m=3.0, **BODIES[body])
    d = model.disc
    sim = Simulation(model, None, None, dt=1e-8)
    r = sim.strips
    S = len(d.stencil.length)
    in_run = np.concatenate([np.arange(a, a + n) for a, n in zip(r.start, r.length)])
    # active strips and the slow list are a partition of the nodes
    assert len(np.intersect1d(in_run, r.slow)) == 0 and len(in_run) + len(r.slow) == d.n_nodes
    assert r.fast_nodes > 0.3 * d.n_nodes  # the fast path carries the bulk even of a small body
    for a, n, p in zip(r.start, r.length, r.pattern):
        m = r.NS[p]
        for i in range(a, a + n):
            row = slice(d.row_ptr[i], d.row_ptr[i + 1])
            assert d.row_ptr[i + 1] - d.row_ptr[i] == m and sim.alive[row].all()
            assert np.array_equal(d.sid[row], r.SID[p][:m])
            assert np.array_equal(d.col[row].astype(np.int64) - i, r.D[p][:m])
    partial = [p for p in r.pattern if r.NS[p] < S]
    assert partial  # bands along the top and bottom edges take the fast path with partial families
    if body == "disc":
        assert len(r.D) > 5  # row lengths change, so offset tables do
    if body == "cracked_plate":  # nodes whose bonds the pre-crack cut are never fast
        cut = np.unique(np.repeat(np.arange(d.n_nodes), np.diff(d.row_ptr))[d.alive0 == 0])
        assert len(cut) and np.isin(cut, r.slow).all()


@pytest.mark.parametrize("body", sorted(BODIES))
@pytest.mark.parametrize("needs", ["stress", "node_stretch", "stretch"])
def test_fast_path_matches_csr_kernels(body, needs):
    """'stress' and 'node_stretch' take the each-pair-once kernels, 'stretch' the per-bond strip kernels."""
    model = plate(m=3.0, **BODIES[body])
    if needs == "stress":
        slow, fast = pair(model, MNSC, {"sigma_t": 1e12})
    else:
        extra = frozenset({"stretch"}) if needs == "stretch" else frozenset()
        slow, fast = pair(model, CriticalStretch, {"s0": 1.0}, extra)
    ux, uy = smooth_field(model)
    for sim in (slow, fast):
        sim.set_displacement(ux, uy)
        sim.compute_forces()
    scale = np.abs(slow.f).max()
    assert np.abs(fast.f - slow.f).max() <= 1e-12 * scale
    assert np.abs(fast.theta - slow.theta).max() <= 1e-12 * np.abs(slow.theta).max()
    assert abs(fast.f.sum(axis=1)).max() <= 1e-12 * scale * model.n_nodes  # momentum: forces are antisymmetric
    if needs == "stress":
        assert np.abs(fast.stress - slow.stress).max() <= 1e-12 * np.abs(slow.stress).max()
    elif needs == "stretch":
        assert np.abs(fast.stretch - slow.stretch).max() <= 1e-6 * np.abs(slow.stretch).max()  # float32 storage
    else:  # node extremes agree with the on-demand rows
        for sim in (slow, fast):
            d = sim.model.disc
            offsets, values = sim.row_stretch(np.arange(d.n_nodes))
            assert np.array_equal(offsets, d.row_ptr)
            rows = np.split(values, d.row_ptr[1:-1])
            hi = np.array([max(0.0, r.max()) for r in rows])
            lo = np.array([min(0.0, r.min()) for r in rows])
            assert np.abs(sim.stretch_max - hi).max() <= 1e-12 and np.abs(sim.stretch_min - lo).max() <= 1e-12


def growing_crack(fast, criterion="critical_stretch"):
    model = plate(**BODIES["cracked_plate"])
    y = model.disc.x[:, 1]
    top, bottom = np.flatnonzero(y > 0.038), np.flatnonzero(y < 0.002)
    loading = Loading(model.n_nodes, [Constraint(top, 1, "velocity", 2.0), Constraint(bottom, 1, "velocity", -2.0)],
                      [])
    crit = CriticalStretch({"s0": 2e-3}) if criterion == "critical_stretch" else MNSC({"sigma_t": 4e6})
    sim = Simulation(model, loading, crit, dt=0.8 * model.stable_dt(), fast_path=fast)
    sim.run(300)
    return sim


@pytest.mark.parametrize("criterion", ["critical_stretch", "mnsc"])
def test_growing_crack_same_with_and_without_fast_path(criterion):
    slow, fast = growing_crack(False, criterion), growing_crack(True, criterion)
    assert slow.broken_pairs > 20  # the crack grew, so strips left the fast path during the run
    r = fast.strips
    assert r.fast_nodes < Strips(fast.model, fast.model.disc.alive0).fast_nodes  # strips shrank or left as it grew
    # the incrementally kept flags equal a fresh computation: h marks nodes of active strips, the open ranges
    # of lower pairs are exact
    in_active = (r.node_strip >= 0) & (r.active[np.maximum(r.node_strip, 0)] == 1)
    assert np.array_equal(r.h == 1.0, in_active)
    lo, hi = np.zeros_like(r.zlo), np.zeros_like(r.zhi)
    _update_open(np.arange(len(r.start)), r.tables, lo, hi)
    act = r.active == 1
    assert np.array_equal(lo[act], r.zlo[act]) and np.array_equal(hi[act], r.zhi[act])
    assert (hi[act] > 0).any()  # some lower pairs are evaluated from the strip's side (next to the crack)
    assert fast.broken_pairs == slow.broken_pairs and np.array_equal(fast.alive, slow.alive)
    assert np.abs(fast.u - slow.u).max() <= 1e-9 * np.abs(slow.u).max()


def test_a_strip_keeps_its_intact_spans_of_at_least_min_strip_nodes():
    model = plate(**BODIES["cracked_plate"])
    strips = Strips(model, model.disc.alive0.copy())
    r = int(np.flatnonzero(strips.length == strips.length.max())[0])
    s, n, P, count = int(strips.start[r]), int(strips.length[r]), int(strips.pattern[r]), len(strips.start)
    after = strips.node_strip[int(strips.start[r + 1])]
    slow = len(strips.slow)
    assert n - 14 >= MIN_STRIP
    strips.bonds_changed(np.array([s + 10, s + n - 3]))  # spans of 10, n - 14 and 2 nodes
    assert len(strips.start) == count + 1 and strips.node_strip[int(strips.start[r + 2])] == after + 1
    assert (strips.start[r], strips.length[r]) == (s, 10) and (strips.start[r + 1], strips.length[r + 1]) == (s + 11, n - 14)
    assert strips.pattern[r + 1] == P and strips.active[r] == strips.active[r + 1] == 1
    assert (strips.node_strip[s:s + 10] == r).all() and (strips.node_strip[s + 11:s + n - 3] == r + 1).all()
    left = np.array([s + 10, s + n - 3, s + n - 2, s + n - 1])
    assert len(strips.slow) == slow + 4 and np.isin(left, strips.slow).all() and (strips.h[left] == 0).all()
    strips.bonds_changed(np.arange(s, s + n, 2))  # no span of MIN_STRIP left: both leave the fast path
    assert strips.active[r] == strips.active[r + 1] == 0 and np.isin(np.arange(s, s + n), strips.slow).all()


def test_breaks_in_any_order_leave_the_same_strips():
    """A restart replays every lost node at once (Simulation.restore): it must give the strips the breaks left."""
    model = plate(**BODIES["cracked_plate"])
    steps = Strips(model, model.disc.alive0.copy())
    r = int(np.flatnonzero(steps.length == steps.length.max())[0])
    s, n = int(steps.start[r]), int(steps.length[r])
    lost = [[s + n // 3], [s + n - 2], [s + 2 * n // 3], [int(steps.start[r + 1]) + 9]]
    for nodes in lost:
        steps.bonds_changed(np.array(nodes))
    once = Strips(model, model.disc.alive0.copy())
    once.bonds_changed(np.concatenate(lost))
    for strips in (steps, once):
        assert np.array_equal(strips.h == 1.0, np.isin(np.arange(model.n_nodes), strips.slow, invert=True))
    act_s, act_o = steps.active == 1, once.active == 1
    for name in ("start", "length", "pattern", "zlo", "zhi"):
        assert np.array_equal(getattr(steps, name)[act_s], getattr(once, name)[act_o]), name
    assert np.array_equal(steps.slow, once.slow) and np.array_equal(steps.h, once.h)


def test_set_alive_rebuilds_the_partition():
    model = plate(**BODIES["cracked_plate"])
    sim = Simulation(model, None, None, dt=1e-8)
    before = sim.strips.fast_nodes
    alive = sim.alive.copy()
    i = int(sim.strips.start[len(sim.strips.start) // 2])  # a fast node: cut its whole family
    alive[model.disc.row_ptr[i]:model.disc.row_ptr[i + 1]] = 0
    sim.set_alive(alive)
    assert i in sim.strips.slow and sim.strips.fast_nodes < before


def test_fast_path_with_surface_correction_matches_csr_kernels():
    """With surface correction only nodes whose bonds all carry the interior factor are fast, and the strip
    kernels apply that factor: same forces as the CSR kernels, which read it per bond."""
    from pdfail.model.discretization import discretize
    from pdfail.model.lps import build_model
    from tests.helpers import PMMA

    model = build_model(discretize(Rectangle(0.0, 0.0, 0.05, 0.04), 1e-3, 3e-3, 5e-3), PMMA, surface_correction=True)
    slow, fast = pair(model, CriticalStretch, {"s0": 1.0})
    assert fast.strips.fast_nodes > 0 and fast.strips.scf != 1.0  # the interior factor is not 1 (discrete LPS)
    ux, uy = smooth_field(model)
    for sim in (slow, fast):
        sim.set_displacement(ux, uy)
        sim.compute_forces()
    assert np.abs(fast.f - slow.f).max() <= 1e-12 * np.abs(slow.f).max()


def test_simulation_runs_is_a_deprecated_alias_of_strips():
    sim = Simulation(plate(), None, None, dt=1e-8)
    with pytest.warns(DeprecationWarning, match="Simulation.strips"):
        assert sim.runs is sim.strips


def scan_partition(row_ptr, col, sid, alive, scf, use_scf, scf_ref, strip_length, gy):
    """The partition rule node by node (plain Python, small models only): a node extends the strip of the node
    before it when both are intact, on one grid row and of one row shape (a full strip starts a new one with the
    same pattern); otherwise it starts a strip when the next node matches it that way, reusing the last pattern
    when its row has it. Returns (start, length, pattern, [(row length, ids, offsets)])."""
    def intact(i):
        ks = range(row_ptr[i], row_ptr[i + 1])
        return len(ks) > 0 and all(alive[k] and not (use_scf and scf[k] != scf_ref) for k in ks)

    def shape(i):
        ks = range(row_ptr[i], row_ptr[i + 1])
        return [int(sid[k]) for k in ks], [int(col[k]) - i for k in ks]

    n = len(row_ptr) - 1
    start, length, pattern, patterns = [], [], [], []
    last = -2
    for i in range(n):
        if not intact(i):
            continue
        if last == i - 1 and gy[last] == gy[i] and shape(last) == shape(i):
            if length[-1] < strip_length:
                length[-1] += 1
                last = i
                continue
            cur = pattern[-1]
        elif i + 1 < n and gy[i + 1] == gy[i] and intact(i + 1) and shape(i) == shape(i + 1):
            if not (patterns and patterns[-1] == shape(i)):
                patterns.append(shape(i))
            cur = len(patterns) - 1
        else:
            continue
        start.append(i)
        length.append(1)
        pattern.append(cur)
        last = i
    return start, length, pattern, patterns


@pytest.mark.parametrize("body", sorted(BODIES))
@pytest.mark.parametrize("strip_length", [64, 5])
def test_partition_follows_the_node_by_node_rule(body, strip_length, monkeypatch):
    """The vectorised partition (with several row chunks) equals the rule applied node by node, also after bonds
    broke here and there and with surface-correction factors that differ from the interior's."""
    import pdfail.solver.fast_path as fp

    monkeypatch.setattr(fp, "CHUNK_ROWS", 37)
    model = plate(m=3.0, **BODIES[body])
    d = model.disc
    rng = np.random.default_rng(3)
    alive = d.alive0.copy()
    alive[rng.choice(len(alive), len(alive) // 200, replace=False)] = 0
    scf = np.ones(len(alive), np.float32)  # per-bond factors, some unlike the interior's
    scf[rng.choice(len(scf), len(scf) // 100, replace=False)] = 1.25
    ref = np.float32(1.0)
    for use_scf in (False, True):
        got = fp._classify(d.row_ptr, d.col, d.sid, alive, scf, use_scf, ref, len(d.stencil.length), strip_length,
                           np.ascontiguousarray(d.grid[:, 1]))
        start, length, pattern, patterns = scan_partition(d.row_ptr, d.col, d.sid, alive, scf, use_scf, ref,
                                                          strip_length, d.grid[:, 1])
        assert len(start) > 10
        assert got[0].tolist() == start and got[1].tolist() == length and got[2].tolist() == pattern
        assert len(got[3]) == len(patterns)
        for p, (ids, offs) in enumerate(patterns):
            m = int(got[3][p])
            assert m == len(ids) and got[4][p][:m].tolist() == ids and got[5][p][:m].tolist() == offs
            assert not got[4][p][m:].any() and not got[5][p][m:].any()
        expect = np.full(d.n_nodes, -1)
        for r, (a, n) in enumerate(zip(start, length)):
            expect[a:a + n] = r
        assert np.array_equal(got[6], expect) and got[6].dtype == np.int32
