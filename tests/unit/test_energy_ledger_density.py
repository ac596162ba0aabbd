"""The energy ledger's one-pass strain energy density equals the model's two-pass LPS density (REFERENCE §2)."""
import numpy as np

from pdfail.model.geometry import Segment
from pdfail.model.lps import strain_energy_density
from pdfail.solver.observables import SERIAL_NODES, EnergyLedger
from tests.helpers import plate, simulation


def test_ledger_density_matches_lps_density_on_a_cracked_plate_with_broken_bonds():
    model = plate(40, 30, m=3.0, cracks=[Segment(0.01, 0.015, 0.02, 0.015)])
    sim = simulation(model)
    rng = np.random.default_rng(7)
    n = model.n_nodes
    ux, uy = 1e-5 * rng.standard_normal(n), 1e-5 * rng.standard_normal(n)  # far from affine: e varies bond by bond
    sim.set_displacement(ux, uy)
    sim.alive[rng.random(len(sim.alive)) < 0.1] = 0  # some bonds broken
    ledger = EnergyLedger(sim)
    expected = strain_energy_density(model, sim.u[0], sim.u[1], sim.alive)
    every = np.arange(n, dtype=np.int64)
    assert n < SERIAL_NODES  # the serial kernel here, the parallel one below
    assert np.allclose(ledger.node_energy(sim, every), expected, rtol=1e-9, atol=1e-12 * expected.max())
    from pdfail.solver import observables

    out = np.empty(n)
    observables.node_energy(every, model.bonds, sim.alive, model.tables, model.constants, sim.u,
                            model.energy_coefficient(), out)
    assert np.allclose(out, expected, rtol=1e-9, atol=1e-12 * expected.max())
