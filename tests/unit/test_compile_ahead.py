"""Compiling ahead (pdfail.solver.compile_ahead): the force pass's kernels are ready after prepare(), the
helper's share is loaded from the cache it wrote, a failing or hanging helper costs nothing but time, and no
helper outlives its run."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from pdfail.solver import compile_ahead
from tests.helpers import affine, plate, simulation

NEEDS = [frozenset(), frozenset({"stress"}), frozenset({"node_stretch"}), frozenset({"stretch", "bond_work"})]


def _sim(needs=frozenset()):
    sim = simulation(plate(nx=24, ny=16), extra_fields=needs)
    ux, uy = affine(sim.model, [[1e-4, 2e-5], [0.0, -3e-5]])
    sim.set_displacement(ux, uy)
    return sim


@pytest.mark.parametrize("needs", NEEDS, ids=lambda n: "+".join(sorted(n)) or "plain")
def test_prepare_leaves_every_force_kernel_compiled_for_its_arguments(needs):
    sim = _sim(needs)
    report = compile_ahead.prepare(sim.kernel_calls(), helper=False)
    sigs = compile_ahead.kernel_signatures(sim.kernel_calls())
    assert report["kernels"] == len(sigs) >= 5
    for fn, sig in sigs:
        assert sig in fn.overloads, fn.py_func.__name__
    counts = {fn.py_func.__name__: len(fn.overloads) for fn, _ in sigs}
    sim.step()
    sim.damage()
    assert {fn.py_func.__name__: len(fn.overloads) for fn, _ in sigs} == counts  # a step compiles none of them
    helper, here = compile_ahead.split(sigs)
    assert {fn.py_func.__name__ for fn, _ in helper} & {"force_pairs", "force_runs"}
    names = {fn.py_func.__name__ for fn, _ in sigs}
    assert names >= {"verlet_drift", "verlet_kick", "damage", "force_state_coefficients"}
    assert len(helper) + len(here) == len(sigs)


def test_force_pass_is_its_call_list():
    """compute_forces is exactly force_calls(): the same forces as the calls made one by one."""
    a, b = _sim(), _sim()
    a.compute_forces()
    for fn, args in b.force_calls():
        fn(*args)
    assert np.array_equal(a.f, b.f) and np.any(a.f != 0.0)


def test_helper_runs_and_leaves_the_same_results(monkeypatch):
    started = []
    real = compile_ahead.start_helper
    monkeypatch.setattr(compile_ahead, "start_helper", lambda: started.append(real()) or started[-1])
    sim, ref = _sim({"node_stretch"}), _sim({"node_stretch"})
    report = compile_ahead.prepare(sim.kernel_calls(), helper=True)
    assert report["helper"] and report["helper_exit"] == 0
    assert started and started[0].poll() is not None  # gone once prepare returns
    sim.compute_forces()
    ref.compute_forces()
    assert np.array_equal(sim.f, ref.f) and np.array_equal(sim.stretch_max, ref.stretch_max)


def _fake_helper(code):
    return lambda: subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE)


def test_failing_helper_only_costs_time(monkeypatch):
    monkeypatch.setattr(compile_ahead, "start_helper", _fake_helper("import sys; sys.exit(3)"))
    sim = _sim()
    report = compile_ahead.prepare(sim.kernel_calls(), helper=True)
    assert report["helper_exit"] == 3
    for fn, sig in compile_ahead.kernel_signatures(sim.kernel_calls()):
        assert sig in fn.overloads


def test_hanging_helper_is_stopped(monkeypatch):
    procs = []

    def start():
        procs.append(subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"], stdin=subprocess.PIPE))
        return procs[-1]

    monkeypatch.setattr(compile_ahead, "start_helper", start)
    monkeypatch.setattr(compile_ahead, "HELPER_TIMEOUT_S", 0.5)
    report = compile_ahead.prepare(_sim().kernel_calls(), helper=True)
    assert report["helper_exit"] is None
    assert procs[0].poll() is not None


def test_helper_started_ahead_is_stopped_when_the_build_fails(monkeypatch):
    procs = []
    real = compile_ahead.start_helper
    monkeypatch.setattr(compile_ahead, "start_helper", lambda: procs.append(real()) or procs[-1])
    monkeypatch.setattr(compile_ahead, "_looks_cold", lambda: True)
    monkeypatch.setattr(compile_ahead, "_wanted", lambda: True)
    with pytest.raises(ValueError), compile_ahead.helper_ahead():
        raise ValueError("the case did not build")
    assert procs and procs[0].poll() is not None
    assert not compile_ahead._pending


def test_helper_exits_when_its_parent_closes_the_pipe():
    proc = compile_ahead.start_helper()
    proc.stdin.close()  # what the parent's death does
    assert proc.wait(timeout=60) in (0, 3)


def test_switch_turns_the_helper_off(monkeypatch):
    monkeypatch.setenv(compile_ahead.ENV_SWITCH, "0")
    assert not compile_ahead._wanted()


COLD = textwrap.dedent(
    """
    import json, sys
    sys.path.insert(0, sys.argv[1])
    from pdfail.solver import compile_ahead
    from tests.helpers import plate, simulation
    sim = simulation(plate(nx=24, ny=16), extra_fields=frozenset({"node_stretch"}))
    report = compile_ahead.prepare(sim.kernel_calls(), helper=True)
    sigs = compile_ahead.kernel_signatures(sim.kernel_calls())
    helper, here = compile_ahead.split(sigs)
    report["helper_loaded"] = [fn.stats.cache_hits.get(sig, 0) for fn, sig in helper]
    report["here_loaded"] = [fn.stats.cache_hits.get(sig, 0) for fn, sig in here]
    print(json.dumps(report))
    """
)


def test_cold_cache_helper_share_is_loaded_not_recompiled(tmp_path):
    """With an empty numba cache, this process loads what the helper compiled and compiles the rest."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    env.pop(compile_ahead.ENV_SWITCH, None)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = subprocess.run([sys.executable, "-c", COLD, root], env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    report = json.loads(out.stdout.strip().splitlines()[-1])
    assert report["helper"] and report["helper_exit"] == 0
    assert report["helper_loaded"] and all(n >= 1 for n in report["helper_loaded"])
    assert not any(report["here_loaded"])  # a cold cache: this process compiled its own share


ORPHAN = textwrap.dedent(
    """
    import os, signal, sys
    sys.path.insert(0, sys.argv[1])
    from pdfail.solver import compile_ahead
    from tests.helpers import plate, simulation
    sim = simulation(plate(nx=24, ny=16))
    proc = compile_ahead.start_helper()
    theirs, _ = compile_ahead.split(compile_ahead.kernel_signatures(sim.kernel_calls()))
    compile_ahead.send_work(proc, theirs)
    print(proc.pid, flush=True)
    os.kill(os.getpid(), signal.SIGKILL)
    """
)


def _alive(pid):
    try:
        with open(f"/proc/{pid}/status") as fh:
            return "\tZ" not in next(line for line in fh if line.startswith("State:"))
    except (FileNotFoundError, StopIteration):
        return False


def test_helper_does_not_outlive_a_killed_parent():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = subprocess.run([sys.executable, "-c", ORPHAN, root], capture_output=True, text=True, timeout=300)
    assert out.returncode == -9, out.stderr[-2000:]
    pid = int(out.stdout.split()[0])
    deadline = time.monotonic() + 60
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(pid)
