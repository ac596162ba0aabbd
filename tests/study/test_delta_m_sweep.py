"""The delta_m sweep of a study file: delta and m refined together, validated with one-line errors naming the
field, expanded into one run per level and criterion tagged delta_m, and calibrated at every level."""
from __future__ import annotations

import pytest

from pdfail.cli.main import main
from pdfail.errors import ConfigError
from pdfail.study.expand import expand_study

from .conftest import study_dict, write_study

LEVELS = [[0.005, 2], [0.004, 3], [0.003, 4]]


def _sweep(levels=LEVELS):
    return {"type": "delta_m", "levels": levels}


def test_a_delta_m_sweep_expands_into_one_run_per_level_and_criterion(tmp_path):
    st = expand_study(write_study(tmp_path, study_dict(sweeps=[_sweep()], base_resolution=False)))
    pts = sorted({(round(r.horizon * 1e3, 9), r.m, round(r.dx * 1e3, 9), r.sweep) for r in st.runs})
    assert pts == [(3.0, 4, 0.75, "delta_m"), (4.0, 3, round(4 / 3, 9), "delta_m"), (5.0, 2, 2.5, "delta_m")]
    assert len(st.runs) == 6 and {r.label for r in st.runs} == {"cs", "cs_high"}
    r = next(r for r in st.runs if r.horizon == 0.003)
    assert r.case_data["discretization"]["horizon"] == 0.003 and r.case_data["discretization"]["m"] == 4


def test_a_level_at_the_base_resolution_runs_once_with_both_tags(tmp_path):
    st = expand_study(write_study(tmp_path, study_dict(sweeps=[_sweep([[0.005, 2], [0.004, 3], [0.003, 4]]),
                                                              {"type": "m", "m": [2]}])))
    tags = {(round(r.horizon * 1e3, 9), r.m): r.sweep for r in st.runs}
    assert tags == {(4.0, 3): "base;delta_m", (4.0, 2): "m", (5.0, 2): "delta_m", (3.0, 4): "delta_m"}


def test_every_level_gets_its_own_strength_fit(tmp_path):
    data = study_dict(sweeps=[_sweep()], base_resolution=False, calibrate={
        "case": {"file": "case.yaml"}, "observable": "peak_force", "load": {"set": "top", "component": "y"},
        "target": {"value": 1.0, "unit": "kN", "source": "test"}})
    st = expand_study(write_study(tmp_path, data))
    fits = sorted((j.label, round(j.horizon * 1e3, 9), j.m) for j in st.calibration)
    assert fits == sorted((lab, h * 1e3, m) for lab in ("cs", "cs_high") for h, m in LEVELS)


BAD = {
    "two levels": ([[0.005, 2], [0.004, 3]], r"sweeps\.0\.levels: give at least 3 levels"),
    "delta not falling": ([[0.005, 2], [0.005, 3], [0.003, 4]],
                          r"sweeps\.0\.levels: delta must fall strictly from level to level "
                          r"\(levels\.1: 0\.005 m after"),
    "delta rising": ([[0.004, 2], [0.005, 3], [0.003, 4]], r"sweeps\.0\.levels: delta must fall strictly"),
    "m not rising": ([[0.005, 2], [0.004, 3], [0.003, 3]],
                     r"sweeps\.0\.levels: m must rise strictly from level to level \(levels\.2: 3 after 3\)"),
    "a level of one number": ([[0.005, 2], [0.004, 3], [0.003]], r"sweeps\.0\.levels\.2: too few items"),
    "a negative delta": ([[0.005, 2], [0.004, 3], [-0.003, 4]], r"sweeps\.0\.levels\.2\.0: .*greater than 0"),
    "a quoted m": ([[0.005, 2], [0.004, "3"], [0.003, 4]],
                   r"sweeps\.0\.levels\.1\.1: must be a number, not the string"),
}


@pytest.mark.parametrize("name", list(BAD))
def test_a_bad_delta_m_sweep_is_one_line_naming_the_field(tmp_path, capsys, name):
    levels, expected = BAD[name]
    path = write_study(tmp_path, study_dict(sweeps=[_sweep(levels)]))
    with pytest.raises(ConfigError, match=expected):
        expand_study(path)
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("pdfail: error: ") and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_levels_are_required_and_one_delta_m_sweep_per_case(tmp_path):
    with pytest.raises(ConfigError, match=r"sweeps\.0\.levels: required key missing"):
        expand_study(write_study(tmp_path, study_dict(sweeps=[{"type": "delta_m"}])))
    with pytest.raises(ConfigError, match=r"sweeps\.1: give at most one delta_m sweep per case"):
        expand_study(write_study(tmp_path, study_dict(sweeps=[_sweep(), _sweep([[0.006, 2], [0.005, 3], [0.002, 4]])])))
