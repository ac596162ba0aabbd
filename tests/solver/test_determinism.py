"""Same input -> bitwise the same result, whatever the thread count (gather-only kernels)."""
import os
import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

from pdfail.model.geometry import Segment
from pdfail.solver.loading import Constraint, Loading
from pdfail.solver.simulation import Simulation
from pdfail.solver.threads import allowed_cores
from pdfail_plugins.critical_stretch import CriticalStretch
from tests.helpers import plate


def run_once(threads: int):
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        model = plate(40, 40, cracks=[Segment(0.012, 0.02, 0.028, 0.02)])
        y = model.disc.x[:, 1]
        top, bottom = np.flatnonzero(y > 0.038), np.flatnonzero(y < 0.002)
        loading = Loading(model.n_nodes, [Constraint(top, 1, "velocity", 2.0), Constraint(bottom, 1, "velocity", -2.0)], [])
        sim = Simulation(model, loading, CriticalStretch({"s0": 2e-3}), dt=0.8 * model.stable_dt())
        sim.run(300)
        return sim.u.copy(), sim.alive.copy(), sim.broken_pairs
    finally:
        numba.set_num_threads(before)


def test_two_runs_are_bitwise_equal():
    u1, a1, b1 = run_once(numba.get_num_threads())
    u2, a2, b2 = run_once(numba.get_num_threads())
    assert b1 > 0  # the crack grew, so the comparison covers bond breaking
    assert np.array_equal(u1, u2) and np.array_equal(a1, a2) and b1 == b2


THREADS_SCRIPT = """
import numpy as np
from tests.solver.test_determinism import run_once
u1, a1, _ = run_once(1)
u2, a2, _ = run_once(2)
print(np.array_equal(u1, u2) and np.array_equal(a1, a2), float(np.abs(u1).max()))
"""


@pytest.mark.skipif(allowed_cores() < 2, reason="needs 2 cores")
def test_thread_count_does_not_change_the_result():
    """One and two threads in a process whose numba pool has two (the test session's has one: tests/conftest.py)."""
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "NUMBA_NUM_THREADS": "2", "PYTHONPATH": str(root)}
    out = subprocess.run([sys.executable, "-c", THREADS_SCRIPT], env=env, cwd=root, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr[-2000:]
    same, umax = out.stdout.split()
    assert float(umax) > 0 and same == "True"
