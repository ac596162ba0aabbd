"""Validation runs (slow, opt-in: ``pytest -m slow tests/validation``); numbers go to docs/validation.md."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pdfail.analysis.run_analysis import analyse_run
from pdfail.config.case_file import read_case_file
from pdfail.execution.analysis_setup import analysis_setup, body_outline
from pdfail.execution.run import run_case
from pdfail.io.references import load_reference
from pdfail.io.results import node_grid, read_result

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def run(name, tmp_path, criterion=None, ref=None, horizon=None, m=None, params=None):
    cfg = read_case_file(ROOT / "studies" / "cases" / f"{name}.yaml")
    if horizon:
        cfg = cfg.model_copy(update={"discretization": cfg.discretization.model_copy(update={"horizon": horizon, "m": m})})
    if criterion:
        update = {"name": criterion} if params is None else {"name": criterion, "params": params}
        cfg = cfg.model_copy(update={"criterion": cfg.criterion.model_copy(update=update)})
    out = run_case(cfg, tmp_path / name, progress=False)
    assert out.status == "ok"
    ref_file = ROOT / "studies" / "references" / f"{ref}.yaml"
    reference = load_reference(ref_file, outline=body_outline(cfg)) if ref else None
    return analyse_run(tmp_path / name, analysis_setup(cfg), reference)


# Kalthoff-Winkler at the impedance-matched loading (the case file: 16 m/s on the edge), each criterion with its
# strength fitted on the steel mode-I plate cct_steel_mode1 (LEFM peak load 102 kN, tolerance 3 %) at the run's
# grid, by the studies of docs/validation.md "Kalthoff-Winkler at the impedance-matched loading":
#   pdfail study kw_calibrated.yaml --out kw --workers 1 --threads 1        -> kw/calibration.csv (coarse)
#   pdfail study kw_calibrated_fine.yaml --out kwf --workers 1 --threads 1  -> kwf/calibration.csv (fine)
# The numbers are given here, not fitted in the test (a fit takes 2-8 runs of the plate).
KW_STRENGTHS = {
    (0.003, 3): {  # the case's default grid, dx = 1 mm
        "critical_stretch": {"s0": 0.006624851181770931},  # 103.4 / 102 kN, 2 runs
        "mnsc": {"sigma_t": 655123327.109972},  # Pa; 101.8 / 102 kN, 3 runs
    },
    (0.002, 4): {  # the case header's recommended grid, dx = 0.5 mm
        "critical_stretch": {"s0": 0.008104671094516168},  # 103.6 / 102 kN, 2 runs
        "mnsc": {"sigma_t": 769288043.47981},  # Pa; 102.5 / 102 kN, 2 runs
    },
}
KW_TIPS_MM = ((50.1, 25.0), (50.1, -25.0))
# The band is a check that each tip crack turns steeply, towards the experiment's ~70 deg and away from the
# ligament, not a measure of agreement: 55-85 deg keeps out straight-ahead growth (0 deg) and both lattice
# directions (45 deg, where a coarse square lattice pulls a crack, docs/validation.md "Lattice band", and 90 deg)
# by more than the kink metric's error at these grids (2 deg at dx = 1 mm, docs/metrics.md). The source gives one
# angle, "about 70 deg", and no scatter, so the project's 70 +- 5 deg is the band for agreement; what the runs
# give against it is in docs/results.md ("Kalthoff–Winkler").
KW_KINK_BAND_DEG = 15.0


def _mirror_difference(run_dir: Path) -> float:
    """Largest |D(x, y) - D(x, -y)| of the final damage: 0 for a result symmetric about y = 0."""
    r = read_result(run_dir)
    cells = node_grid(r).index
    rows = int(cells[:, 1].min() + cells[:, 1].max())  # row j mirrors to rows - j
    index = {(int(i), int(j)): k for k, (i, j) in enumerate(cells)}
    mirror = np.array([index[(int(i), rows - int(j))] for i, j in cells])
    assert np.abs(r["x"][:, 1] + r["x"][mirror, 1]).max() < 1e-12  # the nodes are mirror images
    return float(np.abs(r["damage"] - r["damage"][mirror]).max())


def _grown_near(run_dir: Path, tip_mm, radius_mm: float = 10.0, threshold: float = 0.35) -> int:
    """Nodes ahead of a notch tip (x beyond it, within ``radius_mm``) whose damage grew past ``threshold``."""
    r = read_result(run_dir)
    x = r["x"] * 1e3
    grown = (r["damage"] >= threshold) & (r["snap_damage"][0] < threshold)
    near = (x[:, 0] > tip_mm[0]) & (np.hypot(x[:, 0] - tip_mm[0], x[:, 1] - tip_mm[1]) <= radius_mm)
    return int((grown & near).sum())


@pytest.mark.parametrize("criterion", ["critical_stretch", "mnsc"])
@pytest.mark.parametrize("grid", list(KW_STRENGTHS), ids=["coarse", "fine"])
def test_kalthoff_winkler_calibrated_two_symmetric_steep_tip_cracks(tmp_path, grid, criterion):
    """At the fair loading with a strength fitted on a steel mode-I plate (no fit to this case), each criterion
    grows a crack from each notch tip, the damage is symmetric about y = 0 (one bond's share of a node's damage
    is about 1/28 at m = 3 and 1/48 at m = 4, so 1e-6 means no bond breaks on one side only), the crack kinks
    within 70 +- 15 deg (KW_KINK_BAND_DEG), and no tip outruns c_R."""
    horizon, m = grid
    params = KW_STRENGTHS[grid][criterion]
    _, metrics = run("kalthoff_winkler", tmp_path, criterion, "kalthoff_winkler_70", horizon, m, params=params)
    run_dir = tmp_path / "kalthoff_winkler"
    assert _mirror_difference(run_dir) < 1e-6
    assert all(_grown_near(run_dir, tip) >= 10 for tip in KW_TIPS_MM)
    assert abs(metrics["kink_angle_error_deg"]) <= KW_KINK_BAND_DEG
    assert metrics["max_tip_speed_over_cR"] < 1.0 and metrics["tip_speed_flag"] == ""


def test_glass_branches(tmp_path):
    """2 MPa step (the case's choice): one crack from the notch that branches; a mid-line wave failure would
    show up as a tip speed far above c_R."""
    path, m = run("glass_branching", tmp_path)
    assert m["n_branches"] >= 2
    assert m["max_tip_speed_over_cR"] <= 1.0


def test_glass_12mpa_branches_repeatedly_below_cR(tmp_path):
    """12 MPa ramped (the case's choice) at Ha & Bobaru's grid: the crack from the notch branches more than once
    and the straight-line front of the cracks stays below c_R; a tracked speed above c_R carries its cause."""
    _, m = run("glass_branching_12mpa", tmp_path)
    assert m["n_branch_points"] >= 2
    assert m["max_front_speed_over_cR"] <= 1.0
    assert (m["max_tip_speed_over_cR"] <= 1.0) == (m["tip_speed_flag"] == "")


@pytest.mark.parametrize("name, ref", [
    ("dlsp_a30", "dlsp_a30_mts"), ("dlsp_a45", "dlsp_a45_mts"),
    # the kinks of all five criteria on these cases, with their noise bands: docs/results.md
    ("dlsp_a62p5", "dlsp_a62p5_mts"),
    ("scb_pmma_b30", "scb_pmma_b30_experiment")])
def test_mnsc_vs_critical_stretch_kink(tmp_path, name, ref):
    """The paper's claim: MNSC follows the mixed-mode kink better than critical stretch."""
    _, cs = run(name, tmp_path / "cs", ref=ref)
    _, mn = run(name, tmp_path / "mnsc", criterion="mnsc", ref=ref)
    assert abs(mn["kink_angle_error_deg"]) <= abs(cs["kink_angle_error_deg"])
