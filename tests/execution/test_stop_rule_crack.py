"""The crack stop rules ``crack_quiet`` (the crack grown from a pre-crack has arrested, whatever breaks elsewhere)
and ``every_tip_reaches_boundary`` (the crack of every pre-crack tip has reached the outline or a no_fail zone):
rule behaviour on prescribed damage fields of the tiny plate, then on real runs of it."""
from __future__ import annotations

import numpy as np
import pytest
import shapely

from pdfail.config.case_file import StopCfg, parse_case
from pdfail.execution.build import build_case
from pdfail.execution.run import run_case
from pdfail.execution.stop_rule import StopRule
from pdfail.io.provenance import config_hash
from tests.helpers import assert_bad_case_is_one_line

from .test_stop_rule import case

COLUMNS = ["step", "time_s", "top.fy_N", "broken_pairs"]
TIP_LEFT, TIP_RIGHT = (0.012, 0.016), (0.028, 0.024)  # the tiny plate's pre-crack, 40 x 40 mm, delta 4 mm


class Damage:
    """A stand-in simulation whose damage field is set by the test."""

    def __init__(self, phi):
        self.phi = phi

    def damage(self):
        return self.phi


def built(stop, **over):
    return build_case(parse_case({**case(stop), **over}))


def damage_along(b, *segments, value=0.6, base=None):
    """The damage field with ``value`` on the nodes within half a dx of each (start, end) segment (m)."""
    x = b.disc.x
    phi = np.zeros(len(x)) if base is None else base.copy()
    pts = shapely.points(x[:, 0], x[:, 1])
    for a, z in segments:
        phi[shapely.distance(pts, shapely.linestrings([a, z])) <= 0.5 * b.disc.dx] = value
    return phi


@pytest.fixture(scope="module")
def plate():
    b = built({"crack_quiet": 1.5})
    pre = damage_along(b, (TIP_LEFT, TIP_RIGHT))  # the pre-crack's own damage: inside its horizon band
    grown = damage_along(b, (TIP_RIGHT, (0.036, 0.028)), base=pre)  # 8 mm out of the right tip
    return b, pre, grown


def rows_of(rule, sim_rows):
    """check() over (time s, force N, broken pairs, damage) rows; the first rule fired and its row index."""
    for i, (t, f, broken, phi) in enumerate(sim_rows):
        why = rule.check(Damage(phi), [i, t, f, broken])
        if why:
            return why, i
    return None, None


def test_crack_quiet_fires_once_the_grown_crack_is_still_though_bonds_break_elsewhere(plate):
    b, pre, grown = plate
    patch = damage_along(b, ((0.002, 0.036), (0.006, 0.036)), base=grown)  # away from the crack zone
    more = damage_along(b, ((0.002, 0.036), (0.008, 0.034)), base=grown)
    rule = StopRule(b, b.cfg.time.stop, COLUMNS)
    why, at = rows_of(
        rule,
        [
            (0.0, 0.0, 0, pre),
            (1.0, 10.0, 10, pre),  # the peak
            (2.0, 8.0, 20, grown),  # the crack grows out of the band: the zone's last growth
            (3.0, 9.0, 30, patch),  # bonds break elsewhere only
            (3.4, 7.0, 40, more),  # 1.4 s quiet: not yet
            (3.6, 7.0, 50, more),  # 1.6 s >= 1.5 s, bonds still breaking
        ],
    )
    assert (why, at) == ("crack_quiet", 5)


def test_crack_quiet_waits_for_a_crack_out_of_the_band_and_restarts_its_clock_when_the_zone_grows(plate):
    b, pre, grown = plate
    rule = StopRule(b, b.cfg.time.stop, COLUMNS)
    assert rows_of(rule, [(0.0, 0.0, 0, pre), (1.0, 10.0, 10, pre), (9.0, 1.0, 20, pre)]) == (None, None)
    longer = damage_along(b, (TIP_RIGHT, (0.038, 0.029)), base=pre)
    rule = StopRule(b, b.cfg.time.stop, COLUMNS)
    why, at = rows_of(
        rule,
        [
            (0.0, 0.0, 0, pre),
            (1.0, 10.0, 10, grown),
            (2.0, 5.0, 20, longer),  # grew again at 2 s
            (3.0, 5.0, 20, longer),  # 1.0 s quiet
            (3.6, 5.0, 20, longer),  # 1.6 s quiet
        ],
    )
    assert (why, at) == ("crack_quiet", 4)


def test_a_restarted_crack_quiet_takes_the_last_replayed_break_as_the_zones_last_growth(plate):
    b, _, grown = plate
    rule = StopRule(b, b.cfg.time.stop, COLUMNS)
    for row in ([0, 0.0, 0.0, 0], [1, 1.0, 10.0, 10], [2, 2.5, 5.0, 30], [3, 3.0, 5.0, 30]):
        rule.observe(row)  # the replayed history rows: the peak at 1 s, the last break at 2.5 s
    assert rule.check(Damage(grown), [4, 3.9, 5.0, 30]) is None  # 1.4 s after the break
    assert rule.check(Damage(grown), [5, 4.0, 5.0, 30]) == "crack_quiet"


@pytest.fixture(scope="module")
def two_tips():
    b = built({"every_tip_reaches_boundary": True, "crack_reaches_boundary": True})
    pre = damage_along(b, (TIP_LEFT, TIP_RIGHT))
    right = damage_along(b, (TIP_RIGHT, (0.0400, 0.0300)), base=pre)  # the right tip's crack at the right edge
    both = damage_along(b, (TIP_LEFT, (0.0, 0.010)), base=right)  # and the left tip's at the left edge
    return b, pre, right, both


def test_every_tip_reaches_boundary_waits_for_both_cracks_of_a_central_crack(two_tips):
    b, _, right, both = two_tips
    only = StopCfg(every_tip_reaches_boundary=True)
    first = StopRule(b, StopCfg(crack_reaches_boundary=True), COLUMNS)
    assert first.check(Damage(right), [0, 0.0, 0.0, 0]) == "crack_reaches_boundary"  # the first crack ends it
    rule = StopRule(b, only, COLUMNS)
    assert rule.check(Damage(right), [0, 0.0, 0.0, 0]) is None
    assert rule.check(Damage(both), [1, 1.0, 0.0, 10]) == "every_tip_reaches_boundary"
    # checked only where the broken pairs grew, as crack_reaches_boundary
    rule = StopRule(b, only, COLUMNS)
    assert rule.check(Damage(right), [0, 0.0, 0.0, 5]) is None
    assert rule.check(Damage(both), [1, 1.0, 0.0, 5]) is None


def test_one_tips_two_cracks_do_not_stand_for_the_other_tip(two_tips):
    b, pre, right, _ = two_tips
    # a branch of the right tip's crack to the bottom edge: still nothing from the left tip
    branched = damage_along(b, (TIP_RIGHT, (0.030, 0.0)), base=right)
    rule = StopRule(b, StopCfg(every_tip_reaches_boundary=True), COLUMNS)
    assert rule.check(Damage(branched), [0, 0.0, 0.0, 1]) is None
    # the pre-crack's own band touches no edge: nothing grown, nothing reached
    assert rule.check(Damage(pre), [1, 1.0, 0.0, 2]) is None


def test_a_no_fail_zone_counts_as_the_end_of_a_crack_for_every_tip_reaches_boundary():
    """A crack at a grip (its bonds into the grip cannot break) has reached the end of the breakable body."""
    stop = {"every_tip_reaches_boundary": True}
    near_top = (0.020, 0.038)  # the node row next to the top set's, 2 mm (> dx) from the outline
    grip = built(stop, no_fail=["top"])
    free = built(stop)
    short = (0.020, 0.0353)  # two node rows short of the grip's neighbours: not there yet
    for b, end, expected in ((grip, near_top, "every_tip_reaches_boundary"), (free, near_top, None), (grip, short, None)):
        pre = damage_along(b, (TIP_LEFT, TIP_RIGHT))
        phi = damage_along(b, (TIP_RIGHT, end), (TIP_LEFT, (0.004, end[1])), base=pre)
        rule = StopRule(b, b.cfg.time.stop, COLUMNS)
        assert rule.check(Damage(phi), [0, 0.0, 0.0, 1]) == expected


def test_every_tip_reaches_boundary_never_fires_on_an_edge_notch_cut_through(two_tips):
    """A pre-crack with no end point inside the body has no tip: the rule waits (the other rules still apply)."""
    b = built({"every_tip_reaches_boundary": True}, precracks=[{"start": [-0.001, 0.02], "end": [0.041, 0.02]}])
    phi = damage_along(b, ((0.0, 0.02), (0.04, 0.02)))
    assert StopRule(b, b.cfg.time.stop, COLUMNS).check(Damage(phi), [0, 0.0, 0.0, 1]) is None


@pytest.fixture(scope="module")
def fixed():
    return run_case(parse_case(case()), None, progress="off")


def test_runs_end_by_the_crack_rules_on_the_fixed_runs_trajectory(fixed):
    h = fixed.history
    boundary = run_case(parse_case(case({"crack_reaches_boundary": True})), None, progress="off").manifest
    for stop, reason in (({"every_tip_reaches_boundary": True}, "every_tip_reaches_boundary"),
                         ({"crack_quiet": 5e-6}, "crack_quiet")):
        run = run_case(parse_case(case(stop)), None, progress="off")
        m = run.manifest
        assert m["status"] == "ok" and m["stop_reason"] == reason and m["steps"] < m["steps_planned"]
        k = int(np.flatnonzero(h["step"] == m["steps"])[0])
        assert run.sim.broken_pairs == h["broken_pairs"][k]  # the uninterrupted run's state at that row
        assert m["steps"] >= boundary["steps"]  # both cracks (quiet: the whole crack) after the first arrives


@pytest.mark.parametrize(
    ("data", "where"),
    [
        (case({"crack_quiet": -1e-6}), "time.stop.crack_quiet"),
        (case({"crack_quiet": 0}), "time.stop.crack_quiet"),
        (case({"crack_quiet": True}), "time.stop.crack_quiet"),
        (case({"every_tip_reaches_boundary": 1}), "time.stop.every_tip_reaches_boundary"),
        (case({"every_tip_reaches_boundary": False}), "time.stop:"),
        (case({"crack_quiet": 1e-6, "drop_fraction": 0.3}), "time.stop.drop_fraction"),
        ({**case({"crack_quiet": 1e-6}), "precracks": []}, "time.stop.crack_quiet"),
        ({**case({"crack_quiet": 1e-6}), "boundary_conditions": []}, "time.stop.crack_quiet"),
        ({**case({"every_tip_reaches_boundary": True}), "precracks": []}, "time.stop.every_tip_reaches_boundary"),
    ],
)
def test_bad_crack_rules_are_one_line_errors_naming_the_key(tmp_path, capsys, data, where):
    assert_bad_case_is_one_line(tmp_path, capsys, data, where)


def test_absent_crack_rules_keep_the_config_hash_and_a_dump_parses_again():
    old = parse_case(case({"after_peak_quiet": 5e-6})).model_dump(mode="json")
    assert not {"crack_quiet", "every_tip_reaches_boundary"} & set(old["time"]["stop"])
    off = parse_case(case({"after_peak_quiet": 5e-6, "every_tip_reaches_boundary": False, "crack_quiet": None}))
    assert config_hash(old) == config_hash(off.model_dump(mode="json"))
    for stop in ({"crack_quiet": 5e-4, "every_tip_reaches_boundary": True}, {"crack_quiet": 2e-4}):
        cfg = StopCfg(**stop)
        assert StopCfg(**cfg.model_dump(mode="json")) == cfg
