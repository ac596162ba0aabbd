"""The delta_m refinement family of convergence.csv: delta and m refined together, ordered by dx, the path change
in mm and in grid spacings, the observed order of convergence and the dx-relative converged flag, on synthetic
parallel cracks offset by c dx^p (their path change is known exactly, so the order p must come back)."""
from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd
import pytest

from pdfail.analysis.convergence import CONVERGED_DX, convergence_frame, observed_order
from pdfail.report.markdown import _convergence_lines

# (delta mm, m) of delta_m levels: a constant dx ratio (2 -> 1 -> 0.5 -> 0.25 mm) and a non-constant one
# (2 -> 1.25 -> 0.8 mm, ratios 1.6 and 1.5625)
UNIFORM = [(8.0, 4.0), (6.0, 6.0), (4.0, 8.0), (2.5, 10.0)]
NONUNIFORM = [(6.0, 3.0), (5.0, 4.0), (4.0, 5.0)]


def _rid(h, m):
    return f"d{h:g}_m{m:g}"


def _summary(levels, *, kink=None, initiation=None, sweep="delta_m", status="ok"):
    rows = []
    for k, (h, m) in enumerate(levels):
        rows.append({"case": "plate", "label": "cs", "run_id": _rid(h, m), "sweep": sweep, "horizon_mm": h, "m": m,
                     "dx_mm": h / m, "status": status, "kink_angle_deg": kink[k] if kink else 10.0,
                     "initiation_angle_deg": initiation[k] if initiation else 20.0})
    return pd.DataFrame(rows[::-1])  # listed fine to coarse: the family orders itself by dx


def _reader(levels, offset):
    """Straight cracks along x at y = offset(dx): the symmetric mean distance of two of them is their offset."""
    dx = {_rid(h, m): h / m for h, m in levels}

    def read(run_id):
        x = np.linspace(0.0, 40.0, 81)
        return [np.c_[x, np.full_like(x, offset(dx[run_id]))]]

    return read


def _dm(conv):
    return conv[conv["family"] == "delta_m"].reset_index(drop=True)


@pytest.mark.parametrize("levels", [UNIFORM, NONUNIFORM], ids=["constant ratio", "non-constant ratio"])
@pytest.mark.parametrize("p", [0.5, 1.0, 2.0])
def test_paths_offset_by_c_dx_to_the_p_give_the_order_p_back(levels, p):
    conv = _dm(convergence_frame(_summary(levels), _reader(levels, lambda dx: 3.0 * dx**p)))
    dxs = [h / m for h, m in levels]
    assert list(conv["coarse_dx_mm"]) == pytest.approx(dxs[:-1]) and list(conv["fine_dx_mm"]) == pytest.approx(dxs[1:])
    changes = [3.0 * (a**p - b**p) for a, b in itertools.pairwise(dxs)]
    assert conv["path_change_mm"].to_numpy() == pytest.approx(changes, rel=1e-6)
    assert conv["path_change_dx"].to_numpy() == pytest.approx(np.array(changes) / dxs[1:], rel=1e-6)
    assert math.isnan(conv["observed_order"].iloc[0])  # the coarsest pair has no coarser pair
    assert conv["observed_order"].iloc[1:].to_numpy() == pytest.approx(p, abs=1e-6)
    assert set(conv["fixed"]) == {"none"} and list(conv["finest_pair"]) == [False] * (len(conv) - 1) + [True]


def test_the_constant_ratio_order_is_the_textbook_log_ratio():
    e1, e2 = 0.9, 0.4
    assert observed_order(e1, e2, 4.0, 2.0, 1.0) == pytest.approx(math.log(e1 / e2) / math.log(2.0))
    # non-constant ratio: the naive ln(e1/e2) / ln(dx1/dx2) is off, the generalised root is not
    e1, e2 = 2.0 - 1.25, 1.25 - 0.8  # p = 1 on dx = 2, 1.25, 0.8
    assert observed_order(e1, e2, 2.0, 1.25, 0.8) == pytest.approx(1.0, abs=1e-9)
    assert abs(math.log(e1 / e2) / math.log(1.25 / 0.8) - 1.0) > 0.1


def test_a_growing_change_is_reported_as_a_non_positive_order_and_undefined_cases_are_nan():
    assert observed_order(0.4, 0.4, 4.0, 2.0, 1.0) == pytest.approx(0.0, abs=1e-12)
    assert observed_order(0.2, 0.4, 4.0, 2.0, 1.0) == pytest.approx(-1.0)  # e1 < e2: not asymptotic
    assert observed_order(0.2, 0.4, 2.0, 1.25, 0.8) < 0
    for args in [(0.4, 0.0, 4.0, 2.0, 1.0), (0.0, 0.4, 4.0, 2.0, 1.0), (math.nan, 0.4, 4.0, 2.0, 1.0),
                 (0.4, 0.2, 1.0, 2.0, 4.0)]:
        assert math.isnan(observed_order(*args))
    # a family of two finished levels has no order
    df = _summary(NONUNIFORM)
    df.loc[df["run_id"] == _rid(*NONUNIFORM[0]), "status"] = "failed"
    conv = _dm(convergence_frame(df, _reader(NONUNIFORM, lambda dx: dx)))
    assert len(conv) == 1 and math.isnan(conv["observed_order"].iloc[0])


@pytest.mark.parametrize("fraction, converged", [(0.49, True), (0.51, False)])
def test_converged_flips_at_half_the_finer_dx(fraction, converged):
    """The finest pair's path change is ``fraction`` of the finest dx (0.8 mm): converged below one half."""
    dxs = [h / m for h, m in NONUNIFORM]
    offsets = {dxs[0]: 5.0, dxs[1]: 1.0, dxs[2]: 1.0 + fraction * dxs[2]}
    conv = _dm(convergence_frame(_summary(NONUNIFORM), _reader(NONUNIFORM, offsets.__getitem__)))
    last = conv.iloc[-1]
    assert last["path_change_dx"] == pytest.approx(fraction, rel=1e-6) and CONVERGED_DX == 0.5
    assert bool(last["converged"]) is converged and not conv["converged"].iloc[:-1].any()
    # an absolute 0.5 mm would call both converged (0.39 and 0.41 mm): the threshold follows dx
    assert last["path_change_mm"] < 0.5


def test_initiation_and_kink_changes_are_wrapped_angle_differences():
    conv = _dm(convergence_frame(_summary(NONUNIFORM, kink=[170.0, -175.0, -170.0], initiation=[179.0, -179.0, -178.0]),
                                 _reader(NONUNIFORM, lambda dx: dx)))
    assert conv["initiation_change_deg"].to_numpy() == pytest.approx([2.0, 1.0])
    assert conv["kink_change_deg"].to_numpy() == pytest.approx([15.0, 5.0])


def test_a_summary_without_the_initiation_column_still_has_the_family():
    df = _summary(NONUNIFORM).drop(columns="initiation_angle_deg")
    conv = _dm(convergence_frame(df, _reader(NONUNIFORM, lambda dx: dx)))
    assert len(conv) == 2 and conv["initiation_change_deg"].isna().all()


def test_delta_m_runs_form_their_own_family_apart_from_delta_and_m_sweeps():
    levels = NONUNIFORM
    df = _summary(levels)
    extra = {"case": "plate", "label": "cs", "status": "ok", "kink_angle_deg": 10.0, "initiation_angle_deg": 20.0}
    m6 = {**extra, "run_id": _rid(5, 6), "sweep": "m", "horizon_mm": 5.0, "m": 6.0, "dx_mm": 5 / 6}
    df = pd.concat([df, pd.DataFrame([m6])])
    read = _reader([*levels, (5.0, 6.0)], lambda dx: dx)
    conv = convergence_frame(df, read)
    assert list(_dm(conv)["fine_run"]) == [_rid(5, 4), _rid(4, 5)]
    m = conv[conv["family"] == "m"]  # the m family at delta = 5 mm takes the (5 mm, 4) level, tagged delta_m only
    assert list(zip(m["coarse_run"], m["fine_run"], strict=True)) == [(_rid(5, 4), _rid(5, 6))]


def test_the_report_shows_the_delta_m_table():
    levels = NONUNIFORM
    conv = convergence_frame(_summary(levels), _reader(levels, lambda dx: 3.0 * dx))
    text = "\n".join(_convergence_lines(conv))
    assert "## Convergence" in text and "### delta-m refinement" in text
    assert f"below {CONVERGED_DX:g} x the finer run's dx" in text
    table = text[text.index("### delta-m refinement"):]
    rows = [ln for ln in table.splitlines() if ln.startswith("| plate |")]
    assert len(rows) == 2 and "(6, 3) -> (5, 4)" in rows[0] and "(5, 4) -> (4, 5)" in rows[1]
    assert "observed order" in table and "path change / dx" in table and "2 -> 1.25" in rows[0]
    assert rows[0].endswith("|  |") and rows[1].endswith("| 1 | no |")  # order 1 (c dx), 1.35 mm > 0.4 mm
    m_only = [(5.0, 3.0), (5.0, 4.0), (5.0, 5.0)]
    text = "\n".join(_convergence_lines(convergence_frame(_summary(m_only, sweep="m"), _reader(m_only, lambda dx: dx))))
    assert "## Convergence" in text and "### delta-m refinement" not in text
