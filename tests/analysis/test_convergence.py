"""Path self-convergence (convergence.csv): refinement families, their order, the path change between
successive runs and the converged flag, on synthetic parallel cracks whose distance is known exactly."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from pdfail.analysis.convergence import CONVERGED_DX, convergence_frame

# (run_id, sweep, horizon mm, m, offset of its straight crack in y, mm, kink deg): an m-family at delta = 5 mm
# and a delta-family at m = 4, the base run (5 mm, 4) in both, listed out of order on purpose.
RUNS = [
    ("m5", "m", 5.0, 5.0, 2.2, 10.0),
    ("base", "base;delta;m", 5.0, 4.0, 2.0, 12.0),
    ("m3", "m", 5.0, 3.0, 0.0, 20.0),
    ("m6", "m", 5.0, 6.0, 2.5, 9.0),
    ("d8", "delta", 8.0, 4.0, -3.0, 30.0),
    ("d4", "delta", 4.0, 4.0, 1.0, 11.0),
]


def _summary(status="ok"):
    rows = [dict(case="plate", label="cs", run_id=r, sweep=sw, horizon_mm=h, m=m, dx_mm=h / m, status=status,
                 kink_angle_deg=k) for r, sw, h, m, _, k in RUNS]
    return pd.DataFrame(rows)


def _reader(run_id):
    off = {r: o for r, _, _, _, o, _ in RUNS}[run_id]
    x = np.linspace(0.0, 40.0, 41)
    return [np.c_[x, np.full_like(x, off)]]  # parallel cracks: their symmetric mean distance is |offset change|


def test_families_are_ordered_coarse_to_fine_and_changes_are_path_distances():
    conv = convergence_frame(_summary(), _reader)
    m = conv[conv["family"] == "m"]
    assert list(zip(m["coarse_run"], m["fine_run"], strict=True)) == [("m3", "base"), ("base", "m5"), ("m5", "m6")]
    assert m["path_change_mm"].to_numpy() == pytest.approx([2.0, 0.2, 0.3], abs=1e-9)
    assert m["path_change_hausdorff_mm"].to_numpy() == pytest.approx([2.0, 0.2, 0.3], abs=1e-9)
    assert m["kink_change_deg"].to_numpy() == pytest.approx([8.0, 2.0, 1.0])
    d = conv[conv["family"] == "delta"]  # delta falls: 8 -> 5 -> 4 mm
    assert list(zip(d["coarse_run"], d["fine_run"], strict=True)) == [("d8", "base"), ("base", "d4")]
    assert d["path_change_mm"].to_numpy() == pytest.approx([5.0, 1.0], abs=1e-9)
    assert set(d["fixed"]) == {"m = 4"} and set(m["fixed"]) == {"delta = 5 mm"}


def test_only_the_finest_pair_decides_convergence():
    conv = convergence_frame(_summary(), _reader)
    last = conv[conv["finest_pair"]].set_index("family")
    assert bool(last.loc["m", "converged"]) and last.loc["m", "path_change_mm"] < CONVERGED_DX * 5.0 / 6.0
    assert not bool(last.loc["delta", "converged"])  # 1.0 mm between 5 and 4 mm, dx = 1 mm
    assert not conv[~conv["finest_pair"]]["converged"].any()
    strict = convergence_frame(_summary(), _reader, tol_dx=0.3)
    assert not strict["converged"].any()  # 0.3 mm is not below 0.3 x 5/6 mm = 0.25 mm


def test_unfinished_runs_and_missing_paths_are_left_out_or_nan():
    df = _summary()
    df.loc[df["run_id"] == "m6", "status"] = "failed"
    conv = convergence_frame(df, _reader)
    assert "m6" not in set(conv["fine_run"])
    conv = convergence_frame(_summary(), lambda rid: None if rid == "d4" else _reader(rid))
    row = conv[conv["fine_run"] == "d4"].iloc[0]
    assert np.isnan(row["path_change_mm"]) and not row["converged"]
    assert not len(convergence_frame(_summary().assign(sweep="base"), _reader))  # no sweep, no family

