"""Small builders shared by the tests (no case file needed)."""
from __future__ import annotations

import numba
import numpy as np
import pytest

from pdfail.model.discretization import discretize
from pdfail.model.geometry import Rectangle
from pdfail.model.lps import build_model
from pdfail.model.materials import Material
from pdfail.solver.simulation import Simulation

PMMA = Material(2.94e9, 0.3, 1190.0, "stress", 300.0, 5e6)


def plate(nx=30, ny=20, dx=1e-3, m=3.0, material=PMMA, shape=None, cracks=None, **kw):
    shape = shape or Rectangle(0.0, 0.0, nx * dx, ny * dx)
    disc = discretize(shape, dx, m * dx, 5e-3, cracks=cracks, **kw)
    return build_model(disc, material)


def simulation(model, criterion=None, dt_factor=0.5, **kw):
    return Simulation(model, criterion=criterion, dt=dt_factor * model.stable_dt(), **kw)


def affine(model, H):
    x, y = model.disc.x[:, 0], model.disc.x[:, 1]
    return H[0][0] * x + H[0][1] * y, H[1][0] * x + H[1][1] * y


def interior(model, margin):
    x, y = model.disc.x[:, 0], model.disc.x[:, 1]
    (x0, y0), (x1, y1) = model.disc.x.min(0), model.disc.x.max(0)
    return (x > x0 + margin) & (x < x1 - margin) & (y > y0 + margin) & (y < y1 - margin)


class Interrupt:
    """on_record callback: KeyboardInterrupt at the n-th record (after a checkpoint was written)."""

    def __init__(self, n):
        self.n, self.calls = n, 0

    def __call__(self, sim):
        self.calls += 1
        if self.calls == self.n:
            raise KeyboardInterrupt


def as_mask(proposal, n_bonds):
    """A criterion's proposal (None, bond indices or a bool mask) as a bool mask of shape (n_bonds,), or None."""
    if proposal is None or proposal.dtype == np.bool_:
        return proposal
    mask = np.zeros(n_bonds, bool)
    mask[proposal] = True
    return mask


def study_script(name):
    """The module of ``studies/scripts/<name>.py`` (the scripts are not a package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "studies" / "scripts" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def one_thread():
    """Tiny models: one numba thread is faster than two on a shared machine (threads only change rounding)."""
    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def assert_bad_case_is_one_line(tmp_path, capsys, data, where):
    """``pdfail run`` on the case ``data`` (a dict) exits 2 with one error line naming ``where``, writing nothing."""
    import yaml

    from pdfail.cli.main import main

    path = tmp_path / "case.yaml"
    path.write_text(yaml.safe_dump(data))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and where in err, err
    assert not (tmp_path / "out").exists()
