"""The ``after_peak_drop`` stop rule: a run ends at the first history row after its peak force at which the force
has fallen below drop_fraction x the peak with more pairs broken than at the peak, with the whole run's peak."""
from __future__ import annotations

import numpy as np
import pytest

from pdfail.config.case_file import parse_case
from pdfail.execution.run import run_case
from pdfail.io.provenance import config_hash
from tests.helpers import assert_bad_case_is_one_line

from .test_stop_rule import case


@pytest.fixture(scope="module")
def fixed():
    return run_case(parse_case(case()), None, progress="off")


def test_after_peak_drop_ends_at_the_first_row_below_the_fraction_with_the_whole_runs_peak(fixed):
    run = run_case(parse_case(case({"after_peak_drop": True})), None, progress="off")
    m = run.manifest
    assert m["status"] == "ok" and m["stop_reason"] == "after_peak_drop" and m["steps"] < fixed.manifest["steps"]
    f, broken = np.abs(np.asarray(fixed.history["top.fy_N"])), np.asarray(fixed.history["broken_pairs"])
    k = len(run.history["step"]) - 1  # the rows agree with the whole run's up to the stop row
    assert np.array_equal(np.asarray(run.history["top.fy_N"]), np.asarray(fixed.history["top.fy_N"])[: k + 1])
    peak = int(np.argmax(f[: k + 1]))
    assert f[: k + 1].max() == f.max()  # nothing after the stop passes the peak
    after = np.flatnonzero((np.arange(len(f)) > peak) & (f < 0.5 * f[peak]) & (broken > broken[peak]))
    assert k == after[0]  # the first row that meets the rule
    quiet = run_case(parse_case(case({"after_peak_quiet": 5e-6})), None, progress="off")
    assert m["steps"] <= quiet.manifest["steps"]


def test_drop_fraction_goes_with_after_peak_drop_and_an_absent_rule_keeps_the_config_hash():
    cfg = parse_case(case({"after_peak_drop": True, "drop_fraction": 0.8}))
    assert cfg.time.stop.drop_fraction == 0.8
    old = parse_case(case({"after_peak_quiet": 5e-6})).model_dump(mode="json")
    assert "after_peak_drop" not in old["time"]["stop"]  # a stop block written before the rule hashes as it did
    assert config_hash(old) == config_hash(parse_case(case({"after_peak_quiet": 5e-6, "after_peak_drop": False}))
                                           .model_dump(mode="json"))


@pytest.mark.parametrize(
    ("data", "where"),
    [
        ({**case({"after_peak_drop": True}), "boundary_conditions": []}, "time.stop.after_peak_drop"),
        (case({"after_peak_drop": 1}), "time.stop.after_peak_drop"),
        (case({"after_peak_drop": False}), "time.stop:"),
    ],
)
def test_bad_after_peak_drop_is_one_line_naming_the_key(tmp_path, capsys, data, where):
    assert_bad_case_is_one_line(tmp_path, capsys, data, where)
