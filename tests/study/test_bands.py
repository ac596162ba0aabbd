"""The study's ``band:``: its expansion into member runs, the band statistics (bands.csv), the verdict between
two criteria (verdicts.csv), and one tiny study end to end."""
from __future__ import annotations

import copy
import math

import pandas as pd
import pytest

from pdfail.analysis.bands import BAND_COLUMNS, NOT_DISCRIMINATED, band_frame, family_frame, verdict, verdict_frame
from pdfail.errors import ConfigError
from pdfail.study.expand import expand_study
from pdfail.study.specs import SUMMARY_COLUMNS
from tests.study.conftest import CASE, study_dict, write_study

NAN = math.nan


# ---------------------------------------------------------------- expansion
def test_a_band_adds_one_member_case_per_perturbation_at_the_comparison_resolution(tmp_path):
    band = {"rotations_deg": [0, 15, 30], "jitter": {"amplitude": 0.2, "seeds": [1, 2, 3]}}
    study = expand_study(write_study(tmp_path, study_dict(band=band)))  # a sweep to m = 2 besides the base m = 3
    members = ["tiny_plate+r15", "tiny_plate+r30", "tiny_plate+j1", "tiny_plate+j2", "tiny_plate+j3"]
    assert list(study.cases) == ["tiny_plate", *members]
    for label in members:
        sc = study.cases[label]
        assert sc.band_of == "tiny_plate"
        runs = [r for r in study.runs if r.case == label]
        assert [(r.label, r.m, r.sweep) for r in runs] == [("cs", 3.0, "base"), ("cs_high", 3.0, "base")]
        assert all(r.band_of == "tiny_plate" and r.band_member == sc.band_member for r in runs)
    assert study.cases["tiny_plate+r15"].rotation_deg == 15.0 and study.cases["tiny_plate+r15"].band_member == (
        "rotation 15 deg")
    j2 = study.cases["tiny_plate+j2"]
    assert j2.band_member == "jitter 0.2 seed 2" and j2.cfg.discretization.jitter.seed == 2
    assert [r.cfg.discretization.jitter.amplitude for r in study.runs if r.case == "tiny_plate+j2"] == [0.2, 0.2]
    assert all(r.band_of == "" for r in study.runs if r.case == "tiny_plate")


def test_the_default_band_and_the_finest_resolution_without_the_base(tmp_path):
    data = study_dict(band={}, base_resolution=False, sweeps=[{"type": "m", "m": [2, 4]}])
    study = expand_study(write_study(tmp_path, data))
    assert [c for c in study.cases if "+" in c] == [
        "tiny_plate+r15", "tiny_plate+r30", "tiny_plate+j1", "tiny_plate+j2", "tiny_plate+j3"]
    assert {r.m for r in study.runs if r.band_of} == {4.0}  # the finest of the sweep: dx = delta / 4
    assert study.cases["tiny_plate+j1"].band_member == "jitter 0.1 seed 1"  # the default amplitude


def test_a_solver_member_for_a_quasi_static_case(tmp_path):
    case = copy.deepcopy(CASE)
    case["solver"] = {"type": "adr", "load_steps": 4}
    case["boundary_conditions"] = [
        {"type": "displacement", "set": "top", "component": "y", "value": 1e-5, "function": {"type": "ramp", "t_ramp": 4e-5}},
        {"type": "fixed", "set": "bottom"}]
    band = {"rotations_deg": [0], "jitter": None, "solvers": [{"type": "explicit"}, {"type": "adr", "load_steps": 4}]}
    study = expand_study(write_study(tmp_path, study_dict(band=band, sweeps=[]), case))
    assert list(study.cases) == ["tiny_plate", "tiny_plate+explicit"]  # the case's own solver is no member
    assert study.cases["tiny_plate+explicit"].cfg.solver.type == "explicit"


def test_a_member_the_case_cannot_take_is_an_error_naming_the_band(tmp_path):
    case = copy.deepcopy(CASE)
    band = {"rotations_deg": [0], "jitter": None, "solvers": [{"type": "adr", "load_steps": 4}]}
    case["initial_conditions"] = [{"set": "top", "component": "y", "value": 1.0}]
    with pytest.raises(ConfigError) as err:
        expand_study(write_study(tmp_path, study_dict(band=band, sweeps=[]), case))
    assert ": band.solvers.0: " in str(err.value) and "tiny_plate" in str(err.value)


def test_a_member_of_a_calibrated_case_runs_with_the_nominal_cases_fit(tmp_path):
    """Band members need no calibration entry of their own: each runs with the strength fitted for its nominal
    case at the comparison resolution (a member perturbs the discretisation, not the material)."""
    from pdfail.study.calibration import CALIBRATION_COLUMNS, apply_calibration
    from pdfail.study.calibration_plan import specimen_of

    cal = {"case": {"file": "case.yaml"}, "observable": "peak_force", "load": {"set": "top", "component": "y"},
           "target": {"value": 1.5, "unit": "kN", "source": "test target"}}
    band = {"rotations_deg": [0, 15], "jitter": {"seeds": [1]}}
    data = study_dict(band=band, sweeps=[], calibrate=cal, criteria=[{"name": "critical_stretch", "label": "cs"}])
    study = expand_study(write_study(tmp_path, data))
    assert [specimen_of(study, c) for c in study.cases] == ["tiny_plate"] * 3
    assert len(study.calibration) == 1  # one fit: the members add runs, not fits
    (job,) = study.calibration
    fit = {"calibration_case": job.case_name, "criterion": "cs", "horizon_mm": 4.0, "m": 3.0, "strength": "s0",
           "value": 0.0042, "converged": True}
    fit = {c: fit.get(c, 0) for c in CALIBRATION_COLUMNS}
    runs = apply_calibration(study, [fit]).runs
    assert len(runs) == 3 and all(r.cfg.criterion.params["s0"] == pytest.approx(0.0042) for r in runs)


def test_a_solver_member_leaves_the_explicit_damping_behind(tmp_path):
    """A quasi-static case damped for the explicit solver still gets its adr member: the mass damping belongs to
    the explicit solver (the adr solver refuses one), everything else stays the case's."""
    case = copy.deepcopy(CASE)
    case["damping"] = 2000.0
    band = {"rotations_deg": [0], "jitter": None, "solvers": [{"type": "adr", "load_steps": 4}]}
    study = expand_study(write_study(tmp_path, study_dict(band=band, sweeps=[]), case))
    adr = study.cases["tiny_plate+adr"].cfg
    assert adr.solver.type == "adr" and adr.damping == 0.0 and study.cases["tiny_plate"].cfg.damping == 2000.0
    assert adr.boundary_conditions == study.cases["tiny_plate"].cfg.boundary_conditions


# ---------------------------------------------------------------- statistics and verdict
def rows(spec):
    """Summary rows from (case, band_of, band_member, label, rotation_deg, status, metrics)."""
    out = []
    for case, of, what, label, rot, status, metrics in spec:
        row = dict.fromkeys(SUMMARY_COLUMNS, NAN)
        row.update(case=case, band_of=of, band_member=what, label=label, rotation_deg=rot, status=status,
                   horizon_mm=4.0, m=3.0, sweep="base")
        row.update(metrics)
        out.append(row)
    return pd.DataFrame(out, columns=list(SUMMARY_COLUMNS))


SYNTH = rows([
    ("p", "", "", "a", 0.0, "ok", {"mean_deviation_mm": 1.0, "kink_angle_deg": 178.0, "peak_force_N": 100.0}),
    ("p", "", "", "b", 0.0, "ok", {"mean_deviation_mm": 2.0, "kink_angle_deg": 10.0}),
    ("p+r15", "p", "rotation 15 deg", "a", 15.0, "ok", {"mean_deviation_mm": 1.2, "kink_angle_deg": -163.0,
                                                         "peak_force_N": 104.0}),
    ("p+r15", "p", "rotation 15 deg", "b", 15.0, "ok", {"mean_deviation_mm": 2.5, "kink_angle_deg": 26.0}),
    ("p+j1", "p", "jitter 0.1 seed 1", "a", 0.0, "ok", {"mean_deviation_mm": 0.7, "kink_angle_deg": 179.0,
                                                         "peak_force_N": 98.0}),
    ("p+j1", "p", "jitter 0.1 seed 1", "b", 0.0, "failed", {"mean_deviation_mm": 2.1}),
    ("q", "", "", "a", 0.0, "ok", {"mean_deviation_mm": 5.0}),  # a case without a band: not in bands.csv
])


def test_the_band_is_the_largest_deviation_of_a_member_from_the_nominal():
    bands = band_frame(SYNTH)
    assert list(bands.columns) == list(BAND_COLUMNS) and set(bands["case"]) == {"p"}
    get = bands.set_index(["criterion", "metric"])
    a = get.loc[("a", "mean_deviation_mm")]
    assert a["value"] == 1.0 and a["band"] == pytest.approx(0.3) and a["members"] == 2
    assert a["band_rotation"] == pytest.approx(0.2) and a["band_jitter"] == pytest.approx(0.3)
    assert math.isnan(a["band_solver"]) and a["widest"] == "jitter 0.1 seed 1"
    # the kink in the specimen's frame (-163 - 15 = -178), differences wrapped: 4 and 1 deg, not 356
    k = get.loc[("a", "kink_angle_deg")]
    assert k["value"] == 178.0 and k["band"] == pytest.approx(4.0) and k["band_rotation"] == pytest.approx(4.0)
    assert get.loc[("a", "peak_force_N"), "band"] == pytest.approx(4.0)
    # b's jittered member failed: its band is unknown (NaN), the rotation's is known
    b = get.loc[("b", "mean_deviation_mm")]
    assert b["value"] == 2.0 and math.isnan(b["band"]) and b["band_rotation"] == pytest.approx(0.5)
    assert b["widest"] == "rotation 15 deg"
    assert math.isnan(get.loc[("a", "hausdorff_mm"), "band"])  # no value anywhere


def _fam_bands(spec):
    """bands rows (case, criterion, value, band) of mean_deviation_mm."""
    return pd.DataFrame([{"case": c, "criterion": k, "metric": "mean_deviation_mm", "value": v, "band": b}
                         for c, k, v, b in spec])


def test_a_family_has_a_best_criterion_only_beyond_both_mean_bands():
    fams = {"F": ["p", "q"]}
    # a: mean 1.0 +- 0.2; b: mean 2.0 +- 0.3; c: mean 1.1 +- 0.2 (within a's band)
    bands = _fam_bands([("p", "a", 0.8, 0.1), ("q", "a", -1.2, 0.3), ("p", "b", 2.0, 0.2), ("q", "b", 2.0, 0.4),
                        ("p", "c", 1.0, 0.2), ("q", "c", 1.2, 0.2), ("r", "a", 9.0, 0.0)])
    got = family_frame(bands, fams).set_index("criterion")
    assert got.loc["a", "value"] == pytest.approx(1.0) and got.loc["a", "band"] == pytest.approx(0.2)
    assert list(got["rank"]) == [1, 3, 2]
    assert got.loc["a", "verdict"] == NOT_DISCRIMINATED and got.loc["c", "verdict"] == NOT_DISCRIMINATED
    assert got.loc["b", "verdict"] == "worse"
    alone = family_frame(bands[bands["criterion"] != "c"], fams).set_index("criterion")
    assert alone.loc["a", "verdict"] == "best" and alone.loc["b", "verdict"] == "worse"
    # an unknown band on one case makes the family band unknown: nothing is discriminated from it
    unknown = bands.assign(band=bands["band"].where(~((bands["case"] == "q") & (bands["criterion"] == "b"))))
    fu = family_frame(unknown[unknown["criterion"] != "c"], fams).set_index("criterion")
    assert fu.loc["a", "verdict"] == NOT_DISCRIMINATED and fu.loc["b", "verdict"] == NOT_DISCRIMINATED
    # a criterion missing a case of the family has no family value
    fm = family_frame(bands[~((bands["case"] == "q") & (bands["criterion"] == "c"))], fams).set_index("criterion")
    assert math.isnan(fm.loc["c", "value"]) and fm.loc["c", "verdict"] == NOT_DISCRIMINATED


def test_no_member_no_band():
    assert not len(band_frame(SYNTH[SYNTH["band_of"] == ""])) and not len(verdict_frame(band_frame(SYNTH.iloc[:0])))


@pytest.mark.parametrize("va, ba, vb, bb, want", [
    (1.0, 0.3, 2.0, 0.5, 1),         # gap 1 beyond both bands: a better
    (2.0, 0.5, 1.0, 0.3, -1),        # and the other way round
    (1.0, 0.3, 1.4, 0.5, 0),         # gap 0.4 inside b's band
    (1.0, 0.5, 1.4, 0.3, 0),         # inside a's band
    (1.0, 0.4, 1.4, 0.4, 0),         # exactly the band: not beyond it
    (-3.0, 0.1, 1.0, 0.1, -1),       # magnitudes: |-3| is worse than |1|
    (1.0, NAN, 9.0, 0.1, 0),         # an unknown band discriminates nothing
    (NAN, 0.0, 1.0, 0.0, 0),
])
def test_verdict_needs_the_gap_to_exceed_both_bands(va, ba, vb, bb, want):
    assert verdict(va, ba, vb, bb) == want


def test_verdicts_csv_names_the_better_criterion_or_none():
    v = verdict_frame(band_frame(SYNTH)).set_index("metric")
    assert v.loc["mean_deviation_mm", "verdict"] == NOT_DISCRIMINATED  # b's band is unknown
    bands = band_frame(SYNTH[~((SYNTH["case"] == "p+j1") & (SYNTH["label"] == "b"))])  # without the failed run
    # a's band is 0.3, b's 0.5 (its rotation member only); the gap 1.0 exceeds both
    v = verdict_frame(bands).set_index("metric").loc["mean_deviation_mm"]
    assert (v["criterion_a"], v["criterion_b"], v["better"], v["verdict"]) == ("a", "b", "a", "a better")
    assert v["gap"] == pytest.approx(1.0) and v["band_a"] == pytest.approx(0.3) and v["band_b"] == pytest.approx(0.5)


# ---------------------------------------------------------------- end to end
def test_a_tiny_study_with_a_band_writes_bands_and_verdicts(tmp_path):
    from pdfail.report.outputs import write_outputs
    from pdfail.study.runner import execute_study

    data = study_dict(
        sweeps=[], criteria=[{"name": "critical_stretch", "label": "cs", "params": {"s0": 0.003}}],
        band={"rotations_deg": [0, 20], "jitter": {"seeds": [1, 2]}},
        outputs={"overlay": False, "damage_maps": False, "load_displacement": False, "damage_evolution": False,
                 "convergence": False},
    )
    study = expand_study(write_study(tmp_path, data))
    out = tmp_path / "out"
    execute_study(study, out, executor="local", workers=1, progress=None, report=write_outputs)
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["case"]) == ["tiny_plate", "tiny_plate+r20", "tiny_plate+j1", "tiny_plate+j2"]
    assert (summary["status"] == "ok").all()
    assert list(summary["band_member"].fillna("")) == ["", "rotation 20 deg", "jitter 0.1 seed 1", "jitter 0.1 seed 2"]
    bands = pd.read_csv(out / "bands.csv")
    dev = bands[bands["metric"] == "mean_deviation_mm"].iloc[0]
    assert dev["case"] == "tiny_plate" and dev["criterion"] == "cs" and dev["members"] == 3
    member_devs = summary["mean_deviation_mm"].iloc[1:] - summary["mean_deviation_mm"].iloc[0]
    assert dev["band"] == pytest.approx(member_devs.abs().max())
    assert (out / "verdicts.csv").exists()  # one criterion: no pair, the header only
    report = (out / "report.md").read_text()
    assert "## Bands" in report and f"{dev['value']:.3g} ± {dev['band']:.2g}" in report
    comparison = pd.read_csv(out / "comparison.csv")
    assert list(comparison["case"]) == ["tiny_plate"]  # members are in bands.csv, not compared as cases
