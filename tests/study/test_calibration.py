"""The calibration stage (calibrate:): the log-strength root find, a real fit on a tiny mode-I plate whose value
the study's runs use, resume, and one-line errors for bad calibrate: input."""
from __future__ import annotations

import copy
import math

import pandas as pd
import pytest

from pdfail.cli.main import main
from pdfail.io.atomic import read_json, write_json
from pdfail.study.strength_fit import fit_strength

from .conftest import CASE, study_dict, write_study

# ---------------------------------------------------------------- the root find on a synthetic observable


@pytest.mark.parametrize("initial", [1e-3, 0.3, 40.0])
@pytest.mark.parametrize("power", [0.5, 1.0, 2.0])
def test_root_find_hits_a_monotone_observable_in_few_runs(initial, power):
    calls = []

    def obs(s):
        calls.append(s)
        return 700.0 * s**power + 3.0 * math.sin(s)  # monotone for s > 0 with these powers near the root

    target = 700.0 * 1.7**power
    fit = fit_strength(obs, initial, target, factor=2.0, tolerance=0.005, max_runs=30)
    assert fit.converged and abs(obs(fit.value) / target - 1) <= 0.005
    # growing a bracket by the factor alone takes ceil(|ln(s*/s0)| / ln 2) + 1 runs (and Brent a handful more):
    # the Newton and secant steps (from the default exponent 1) need no more than the bracket alone
    bracket = math.ceil(abs(math.log(1.7 / initial)) / math.log(2.0)) + 1
    assert fit.runs == len(calls) - 1 <= bracket
    assert fit.trials == [(c, obs(c)) for c in calls[:-1]]


def test_root_find_treats_no_failure_as_too_strong():
    # an initiation time: t = s^2 while the bond breaks before t_end = 4, none (+inf) for s >= 2
    fit = fit_strength(lambda s: s * s if s < 2.0 else math.inf, 50.0, 1.21, factor=3.0, tolerance=0.01)
    assert fit.converged and abs(fit.value - 1.1) < 0.011 and fit.runs <= 12


def test_root_find_is_bounded_and_says_why_it_stopped():
    fit = fit_strength(lambda s: s, 1.0, 1000.0, factor=1.5, tolerance=0.01, max_runs=4)
    assert not fit.converged and fit.runs == 4 and "max_runs" in fit.note
    assert fit.value == pytest.approx(1.5**3)  # the closest of the four
    jump = fit_strength(lambda s: 1.0 if s < 1.3 else 3.0, 1.0, 2.0, factor=2.0, tolerance=0.01, max_runs=40)
    assert not jump.converged and jump.runs < 40 and "jumps" in jump.note


# ---------------------------------------------------------------- a real calibration on a tiny mode-I plate
MODE1 = copy.deepcopy(CASE)
MODE1.update(name="tiny_mode1", description="tiny PMMA plate, central crack normal to the pull",
             precracks=[{"start": [0.012, 0.02], "end": [0.028, 0.02]}],
             output={"snapshots": 4, "history_every": 1})  # the peak force of every step
TARGET_KN = 1.5
CALIBRATE = {"case": {"file": "case.yaml"}, "observable": "peak_force", "load": {"set": "top", "component": "y"},
             "target": {"value": TARGET_KN, "unit": "kN", "source": "test target"}, "tolerance": 0.02,
             "factor": 1.5, "max_runs": 10}


def cal_study(**over):
    return study_dict(cases=[{"file": "case.yaml", "reference": False}],
                      criteria=[{"name": "critical_stretch", "label": "cs"}], sweeps=[{"type": "m", "m": [2]}],
                      calibrate={**CALIBRATE, **over})


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    from pdfail.report.outputs import write_outputs
    from pdfail.study.expand import expand_study
    from pdfail.study.runner import execute_study

    root = tmp_path_factory.mktemp("calibrated")
    path = write_study(root, cal_study(), MODE1)
    rows = execute_study(expand_study(path), root / "out", executor="local", workers=2, progress=None,
                         report=write_outputs)
    return path, root / "out", rows


def test_calibration_fits_the_peak_force_at_each_resolution(calibrated):
    _, out, _ = calibrated
    cal = pd.read_csv(out / "calibration.csv")
    assert sorted(zip(cal["horizon_mm"], cal["m"], strict=True)) == [(4.0, 2.0), (4.0, 3.0)]
    assert cal["converged"].all() and (cal["strength"] == "s0").all()
    assert (abs(cal["achieved"] / TARGET_KN - 1) <= 0.02).all() and (cal["runs"] <= 10).all()
    for r in cal.itertuples():  # the achieved value is the peak of a real run folder's history
        folder = out / "calibration" / "cs" / f"d4mm_m{r.m:g}"
        peaks = []
        for run in sorted(folder.glob("run*")):
            man = read_json(run / "manifest.json")
            h = pd.read_csv(run / "history.csv")
            peaks.append((man["criterion_resolved"]["s0_resolved"], h["top.fy_N"].abs().max()))
        assert len(peaks) == r.runs
        s0, peak = min(peaks, key=lambda p: abs(p[1] / 1e3 / TARGET_KN - 1))
        assert s0 == pytest.approx(r.value) and peak / 1e3 == pytest.approx(r.achieved, rel=1e-6)
        default, first_peak = peaks[0]  # the first guess: s0 from G0; the target is far from what it gives
        assert abs(first_peak / 1e3 / TARGET_KN - 1) > 4 * 0.02 and abs(r.value / default - 1) > 0.05


def test_study_runs_use_the_fitted_strength(calibrated):
    _, out, rows = calibrated
    cal = pd.read_csv(out / "calibration.csv").set_index("m")
    assert len(rows) == 2
    for rid, row in rows.items():
        assert row["status"] == "ok"
        man = read_json(out / "runs" / rid / "manifest.json")
        fit = cal.loc[man["m"]]
        assert man["calibration"]["value"] == pytest.approx(fit["value"]) and man["calibration"]["converged"]
        assert man["criterion_resolved"]["s0_resolved"] == pytest.approx(fit["value"])
        # the study case is the calibration case: its peak force is the calibrated one
        assert abs(row["peak_force_N"] / 1e3 / TARGET_KN - 1) <= 0.02
    report = (out / "report.md").read_text()
    assert "## Calibration" in report and "test target" in report


def test_calibration_csv_carries_the_running_crack_dissipation_of_each_fit(calibrated):
    """One DCB run (pdfail.execution.dcb) of the calibration case's material, thickness and resolution with
    the fitted s0 per fit: its G_eff/G0 in calibration.csv (after ``converged``) and in every study run's
    manifest."""
    _, out, rows = calibrated
    cal = pd.read_csv(out / "calibration.csv").set_index("m")
    assert list(cal.columns).index("g_eff_ratio") == list(cal.columns).index("converged") + 1
    g = cal["g_eff_ratio"]
    assert g.notna().all() and (g > 0).all(), g
    for rid in rows:
        man = read_json(out / "runs" / rid / "manifest.json")
        assert man["calibration"]["g_eff_ratio"] == pytest.approx(cal.loc[man["m"], "g_eff_ratio"])


def test_resume_reuses_calibration_runs(calibrated, tmp_path):
    import shutil

    from pdfail.report.outputs import write_outputs
    from pdfail.study.expand import expand_study
    from pdfail.study.runner import execute_study

    path, out, rows = calibrated
    dest = tmp_path / "out"
    shutil.copytree(out, dest)
    stamps = {p: p.stat().st_mtime_ns for p in dest.glob("**/manifest.json")}
    # the fits' DCB measurements: one kept as it was measured (a marked value shows it is read, not measured
    # again), one made for other parameters (measured again)
    kept, stale = (dest / "calibration" / "cs" / f"d4mm_m{m}" / "dcb.json" for m in (2, 3))
    write_json(kept, {**read_json(kept), "g_eff": 0.123})
    write_json(stale, {**read_json(stale), "key": "another fit"})
    again = execute_study(expand_study(path), dest, executor="local", workers=2, resume=True, progress=None,
                          report=write_outputs)
    assert {p: p.stat().st_mtime_ns for p in dest.glob("**/manifest.json")} == stamps  # nothing ran again
    cal = pd.read_csv(dest / "calibration.csv")
    assert all(f"{n} runs reused" in note for n, note in zip(cal["runs"], cal["note"], strict=True))
    assert pd.read_csv(out / "calibration.csv")["value"].tolist() == cal["value"].tolist()
    first = pd.read_csv(out / "calibration.csv").set_index("m")["g_eff_ratio"]
    g = cal.set_index("m")["g_eff_ratio"]
    assert g[2] == 0.123 and g[3] == pytest.approx(first[3], rel=1e-12) and read_json(stale)["key"] != "another fit"
    assert {k: v["peak_force_N"] for k, v in again.items()} == {k: v["peak_force_N"] for k, v in rows.items()}


# ---------------------------------------------------------------- bad calibrate: input
BAD = {
    "unknown key": ({"bogus": 1}, "calibrate.bogus: unknown key"),
    "unit of another observable": ({"target": {"value": 1.0, "unit": "ms", "source": "x"}},
                                   "target.unit 'ms' is not a unit of peak_force"),
    "no source": ({"target": {"value": 1.0, "unit": "kN"}}, "calibrate.target.source: required key missing"),
    "factor not above 1": ({"factor": 1.0}, "calibrate.factor"),
    "unknown label": ({"initial": {"nope": 0.01}}, "calibrate.initial.nope: 'nope' is not a criterion label"),
    "unknown set": ({"load": {"set": "middle", "component": "y"}}, "calibrate.load.set: unknown node set"),
    "unknown case": ({"case": {"case": "no_such_case"}}, "calibrate.case.case: unknown case 'no_such_case'"),
    "case file missing": ({"case": {"file": "nope.yaml"}}, "calibrate.case.file: case file 'nope.yaml' not found"),
    "bad observable": ({"observable": "kink"}, "calibrate.observable"),
}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_calibrate_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, name):
    over, expected = BAD[name]
    path = write_study(tmp_path, cal_study(**over), MODE1)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("pdfail: error: ") and expected in err and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_a_criterion_without_strength_runs_uncalibrated_and_says_so(tmp_path):
    from dataclasses import replace

    from pdfail.study.calibration import calibrate_study
    from pdfail.study.expand import expand_study

    class NoExecutor:  # nothing may run: the only criterion declares no strength
        def start(self, tasks):
            raise AssertionError("no calibration run expected")

    study = expand_study(write_study(tmp_path, cal_study(), MODE1))
    study.calibration = [replace(j, strength=None) for j in study.calibration]
    out = tmp_path / "out"
    out.mkdir()
    cal_st = calibrate_study(study, out, NoExecutor(), False, lambda msg: None)
    cal = pd.read_csv(out / "calibration.csv")
    assert len(cal) == 2 and cal["note"].str.startswith("uncalibrated").all() and not cal["converged"].any()
    assert [r.config_hash for r in cal_st.runs] == [r.config_hash for r in study.runs]  # params unchanged
    assert all(r.extra_manifest["calibration"]["note"].startswith("uncalibrated") for r in cal_st.runs)


def test_list_says_the_calibration_runs_first(tmp_path, capsys):
    path = write_study(tmp_path, cal_study(), MODE1)
    assert main(["study", str(path), "--list"]) == 0
    assert "first 2 calibration fits" in capsys.readouterr().err


def test_initiation_time_calibration_matches_the_first_broken_bond(tmp_path):
    from pdfail.report.outputs import write_outputs
    from pdfail.study.expand import expand_study
    from pdfail.study.runner import execute_study

    data = cal_study(observable="initiation_time", target={"value": 20.0, "unit": "us", "source": "t"},
                     tolerance=0.05)
    data["calibrate"].pop("load")
    data["sweeps"] = []
    st = expand_study(write_study(tmp_path, data, MODE1))
    execute_study(st, tmp_path / "out", executor="local", workers=1, progress=None, report=write_outputs)
    (fit,) = pd.read_csv(tmp_path / "out" / "calibration.csv").itertuples()
    assert fit.converged and abs(fit.achieved / 20.0 - 1) <= 0.05
    runs = sorted((tmp_path / "out" / "calibration" / "cs" / "d4mm_m3").glob("run*"))
    firsts = []
    for run in runs:  # the achieved time is the first step at which a bond broke in one of the runs
        h = pd.read_csv(run / "history.csv")
        broke = h[h["broken_pairs"] > 0]
        firsts.append(broke["time_s"].iloc[0] * 1e6 if len(broke) else math.inf)
    assert min(firsts, key=lambda t: abs(t / 20.0 - 1)) == pytest.approx(fit.achieved)
    assert len(set(firsts)) > 1  # the strength moved the initiation time


STUDIES = __import__("pathlib").Path(__file__).resolve().parents[2] / "studies"


def _assert_cases_have_the_plates_material(st, cal, plate):
    """Every case a calibration entry calibrates has its plate's material (elastic constants, G0, plane)."""
    for case in cal.cases or []:
        mat = st.cases[case].cfg.material
        for key in ("E", "nu", "rho", "G0", "plane"):
            assert getattr(mat, key) == getattr(plate.material, key), (plate.name, case, key)


def _cct_peak(cfg) -> tuple[float, float, float]:
    """P = 2 b t K_Ic / (F(a/b) sqrt(pi a)), F = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l / 2)) (Tada, Paris &
    Irwin), K_Ic = sqrt(E G0), from a centre-cracked plate's case: (P in N, F(a/b), a/b)."""
    (crack,) = cfg.precracks
    a = abs(crack.end[0] - crack.start[0]) / 2
    b = (cfg.body.max[0] - cfg.body.min[0]) / 2
    lam = a / b
    f_ab = (1 - 0.025 * lam**2 + 0.06 * lam**4) * math.sqrt(1 / math.cos(math.pi * lam / 2))
    k_ic = math.sqrt(cfg.material.E * cfg.material.G0)
    return 2 * b * cfg.thickness * k_ic / (f_ab * math.sqrt(math.pi * a)), f_ab, lam


def test_the_pmma_target_follows_from_the_calibration_case_by_the_lefm_formula():
    """The example study's target is the LEFM peak load of its shipped calibration case."""
    from pdfail.config.case_file import read_case_file
    from pdfail.study.expand import expand_study

    P, f_ab, lam = _cct_peak(read_case_file(STUDIES / "cases" / "cct_pmma_mode1.yaml"))
    st = expand_study(STUDIES / "calibrated_scb.yaml")
    assert st.cfg.calibrate is not None and st.cfg.calibrations[0].target_si == pytest.approx(P, rel=1e-3)
    assert f_ab == pytest.approx(1.0724, abs=1e-4) and lam == pytest.approx(1 / 3)
    assert {j.strength for j in st.calibration} == {"s0", "sigma_t"}


@pytest.mark.parametrize("name", ["cct_pmma_mode1", "cct_pmma_nu03_mode1", "cct_concrete_mode1", "cct_steel_mode1",
                                  "cct_glass_mode1", "cct_pmma_a24_mode1", "cct_pmma_nu03_a32_mode1",
                                  "cct_pmma_nu03_a24_mode1", "cct_pmma_secc_a24_mode1", "cct_concrete_a27_mode1",
                                  "cct_steel_a16_mode1"])
def test_each_material_plate_says_its_lefm_peak_load(name):
    """Every shipped mode-I plate states its LEFM peak load in its description, computed from its own material."""
    import re

    from pdfail.config.case_file import read_case_file

    cfg = read_case_file(STUDIES / "cases" / f"{name}.yaml")
    P, _, _ = _cct_peak(cfg)
    stated = float(re.search(r"LEFM peak load ([0-9.]+) kN", cfg.description).group(1)) * 1e3
    assert stated == pytest.approx(P, rel=2e-3)


def test_the_five_criteria_study_calibrates_every_case_on_its_own_material():
    """studies/criteria_calibrated.yaml: each entry's target is its plate's LEFM load, and its plate has the
    material (E, nu, rho, G0, plane) of every case it calibrates."""
    from pdfail.config.case_file import read_case_file
    from pdfail.study.expand import expand_study

    st = expand_study(STUDIES / "criteria_calibrated.yaml")
    names = {j.entry: j.case_name for j in st.calibration}
    assert len(st.cfg.calibrations) == len(names) == 5
    for i, cal in enumerate(st.cfg.calibrations):
        plate = read_case_file(STUDIES / "cases" / f"{names[i]}.yaml")
        assert cal.target_si == pytest.approx(_cct_peak(plate)[0], rel=2e-3)
        _assert_cases_have_the_plates_material(st, cal, plate)
    assert {j.strength for j in st.calibration} == {"s0", "w_c", "sigma_t", "tau_crit", "sigma_crit"}


@pytest.mark.parametrize("study", ["criteria_calibrated", "experiments", "atlas", "atlas_secc", "atlas_solver"])
def test_the_comparison_studies_calibrate_on_a_crack_long_against_the_horizon(study):
    """Every fit of the comparison studies is on a mode-I plate of its cases' material whose half crack is at
    least 8 horizons at the fit's own resolution (a/delta >= 8: out of the size-effect regime,
    docs/calibration.md), its target the LEFM load of the plate at a/b = 0.5 (F = 1.1862)."""
    from pdfail.config.case_file import read_case_file
    from pdfail.study.expand import expand_study

    st = expand_study(STUDIES / f"{study}.yaml")
    assert st.calibration and len({j.entry for j in st.calibration}) == len(st.cfg.calibrations)
    for job in st.calibration:
        cal = st.cfg.calibrations[job.entry]
        plate = read_case_file(STUDIES / "cases" / f"{job.case_name}.yaml")
        P, f_ab, lam = _cct_peak(plate)
        assert cal.target_si == pytest.approx(P, rel=2e-3) and job.target == pytest.approx(P, rel=2e-3)
        assert lam == pytest.approx(0.5) and f_ab == pytest.approx(1.1862, abs=1e-4)
        (crack,) = job.cfg.precracks
        assert job.cfg.discretization.horizon == pytest.approx(job.horizon)
        assert abs(crack.end[0] - crack.start[0]) / 2 / job.horizon >= 8 - 1e-9, (job.case_name, job.horizon)
        _assert_cases_have_the_plates_material(st, cal, plate)


def test_the_fine_fracture_study_fits_glass_and_steel_on_their_own_plates():
    """studies/fracture_fine.yaml: the glass branching plate is fitted on the glass mode-I plate (a / delta = 10, a
    crack long against the horizon) and Kalthoff-Winkler on the steel one, each target its plate's LEFM load."""
    from pdfail.config.case_file import read_case_file
    from pdfail.study.expand import expand_study

    st = expand_study(STUDIES / "fracture_fine.yaml")
    names = {j.entry: j.case_name for j in st.calibration}
    assert sorted(names.values()) == ["cct_glass_mode1", "cct_steel_mode1"]
    for i, cal in enumerate(st.cfg.calibrations):
        plate = read_case_file(STUDIES / "cases" / f"{names[i]}.yaml")
        assert cal.target_si == pytest.approx(_cct_peak(plate)[0], rel=2e-3)
        _assert_cases_have_the_plates_material(st, cal, plate)
    glass = read_case_file(STUDIES / "cases" / "cct_glass_mode1.yaml")
    (crack,) = glass.precracks
    assert abs(crack.end[0] - crack.start[0]) / 2 / glass.discretization.horizon >= 8
    assert {j.strength for j in st.calibration} == {"s0", "sigma_t"}


# ---------------------------------------------------------------- one calibration per material (a list)
def _two_materials(root, calibrate=None):
    """A study of two plates that differ only in E, each calibrated on its own material's mode-I plate."""
    import yaml

    stiff = copy.deepcopy(CASE)
    stiff.update(name="tiny_stiff", material={**CASE["material"], "E": 2 * CASE["material"]["E"]})
    mode1_stiff = copy.deepcopy(MODE1)
    mode1_stiff.update(name="tiny_mode1_stiff", material=stiff["material"])
    root.mkdir(parents=True, exist_ok=True)
    for name, data in {"stiff.yaml": stiff, "mode1.yaml": MODE1, "mode1_stiff.yaml": mode1_stiff}.items():
        (root / name).write_text(yaml.safe_dump(data))
    entry = {k: v for k, v in CALIBRATE.items() if k != "case"}
    if calibrate is None:
        calibrate = [{**entry, "case": {"file": "mode1.yaml"}, "cases": ["tiny_plate"]},
                     {**entry, "case": {"file": "mode1_stiff.yaml"}, "cases": ["tiny_stiff"]}]
    data = study_dict(cases=[{"file": "case.yaml", "reference": False}, {"file": "stiff.yaml", "reference": False}],
                      criteria=[{"name": "critical_stretch", "label": "cs"}], sweeps=[], calibrate=calibrate)
    return write_study(root, data)


def test_each_material_is_calibrated_on_its_own_mode1_case(tmp_path):
    """Peak force ~ E s0 in a brittle linear solid: at the same target load the twice stiffer material's fitted
    critical stretch is about half (quasi-statically; the tiny plate's fast pull makes it 0.55), and each run
    carries the fit of its own material."""
    from pdfail.report.outputs import write_outputs
    from pdfail.study.expand import expand_study
    from pdfail.study.runner import execute_study

    out = tmp_path / "out"
    rows = execute_study(expand_study(_two_materials(tmp_path)), out, executor="local", workers=2, progress=None,
                         report=write_outputs)
    cal = pd.read_csv(out / "calibration.csv").set_index("calibration_case")
    assert set(cal.index) == {"tiny_mode1", "tiny_mode1_stiff"} and cal["converged"].all()
    assert (out / "calibration" / "tiny_mode1_stiff" / "cs" / "d4mm_m3").is_dir()
    ratio = cal.loc["tiny_mode1_stiff", "value"] / cal.loc["tiny_mode1", "value"]
    assert 0.48 < ratio < 0.6
    for run_id, row in rows.items():
        man = read_json(out / "runs" / run_id / "manifest.json")
        own = "tiny_mode1_stiff" if row["case"] == "tiny_stiff" else "tiny_mode1"
        assert man["calibration"]["calibration_case"] == own
        assert man["criterion_resolved"]["s0_resolved"] == pytest.approx(cal.loc[own, "value"])


LIST_BAD = {
    "entry without cases": (lambda e: [{**e[0], "cases": None}, e[1]], "calibrate.0.cases: give the cases"),
    "case in two entries": (lambda e: [e[0], {**e[1], "cases": ["tiny_stiff", "tiny_plate"]}],
                            "calibrate.1.cases: case 'tiny_plate' is already calibrated by calibrate.0"),
    "unknown case": (lambda e: [e[0], {**e[1], "cases": ["tiny_stif"]}],
                     "calibrate.1.cases: 'tiny_stif' is not a case of the study"),
    "case left out": (lambda e: [e[0]], "calibrate: case 'tiny_stiff' has no calibration entry"),
}


@pytest.mark.parametrize("name", list(LIST_BAD))
def test_bad_calibration_list_is_one_line_exit_2(tmp_path, capsys, name):
    edit, expected = LIST_BAD[name]
    entry = {k: v for k, v in CALIBRATE.items() if k != "case"}
    good = [{**entry, "case": {"file": "mode1.yaml"}, "cases": ["tiny_plate"]},
            {**entry, "case": {"file": "mode1_stiff.yaml"}, "cases": ["tiny_stiff"]}]
    cal = [{k: v for k, v in e.items() if v is not None} for e in edit(good)]
    path = _two_materials(tmp_path, cal)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("pdfail: error: ") and expected in err and "\n" not in err
    assert not (tmp_path / "out").exists()
