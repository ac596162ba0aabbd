"""The band of a study's metrics and the verdict between two criteria (bands.csv, verdicts.csv).

A study's ``band:`` adds, to every (case, criterion), runs that perturb only the discretisation (the specimen
turned inside the lattice, the nodes jittered, another solver: pdfail.study.expand.band_members); summary.csv
marks them with ``band_of`` (the nominal case) and ``band_member``. Per (case, criterion, metric):

- ``value``: the nominal run's value;
- ``band``: max over the members of |member - nominal| (the kink angle compared in the specimen's frame and
  wrapped, docs/metrics.md), NaN when the nominal run or any member has no value (failed, or the metric
  undefined there): the band then is unknown, not zero. The largest deviation rather than half the range: it
  bounds how far one more perturbation of the same kind may move the value, and it is defined with one member.

The verdict between criteria A and B on a case and an error metric (lower magnitude is better) is *better* for
the lower only when the gap between their nominal magnitudes exceeds both bands; else *not discriminated*.
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pandas as pd

from .polylines import wrap180

#: Metrics of bands.csv (summary.csv columns).
METRICS = (
    "mean_deviation_mm",
    "hausdorff_mm",
    "kink_angle_deg",
    "kink_angle_error_deg",
    "initiation_angle_deg",
    "initiation_angle_error_deg",
    "path_length_ratio",
    "crack_length_mm",
    "initiation_time_s",
    "peak_force_N",
    "peak_force_error_pct",
)
#: Metrics of verdicts.csv: errors against the reference, compared in magnitude (lower is better).
VERDICT_METRICS = (
    "mean_deviation_mm",
    "hausdorff_mm",
    "kink_angle_error_deg",
    "initiation_angle_error_deg",
    "peak_force_error_pct",
)
#: The kinds of member (the first word of ``band_member``), each with a band column of its own.
KINDS = ("rotation", "jitter", "solver")

BAND_COLUMNS = ("case", "criterion", "metric", "value", "band", *(f"band_{k}" for k in KINDS), "members", "widest")
VERDICT_COLUMNS = (
    "case",
    "metric",
    "criterion_a",
    "criterion_b",
    "value_a",
    "band_a",
    "value_b",
    "band_b",
    "gap",
    "better",
    "verdict",
)
NOT_DISCRIMINATED = "not discriminated"


def _values(rows: pd.DataFrame, metric: str) -> np.ndarray:
    """The metric of ok runs (NaN for the others); the kink angle in the specimen's frame (minus the rotation)."""
    v = pd.to_numeric(rows[metric], errors="coerce").where(rows["status"] == "ok").to_numpy(float)
    if metric == "kink_angle_deg":
        v = np.array([wrap180(k) for k in v - pd.to_numeric(rows["rotation_deg"], errors="coerce").to_numpy(float)])
    return v


def deviation(metric: str, member: float, nominal: float) -> float:
    """|member - nominal|, an angle's difference wrapped into [0, 180]; NaN when either is."""
    d = member - nominal
    return abs(wrap180(d)) if metric == "kink_angle_deg" and math.isfinite(d) else abs(d)


def _band(metric: str, nominal: float, members: np.ndarray) -> float:
    """max |member - nominal|; NaN when the nominal or a member has no value; 0 without a member."""
    devs = [deviation(metric, float(m), nominal) for m in members]
    return max(devs, default=0.0) if all(math.isfinite(d) for d in devs) and math.isfinite(nominal) else math.nan


def _text(df: pd.DataFrame, column: str) -> pd.Series:
    """A text column with "" for a missing value (read back from a CSV, an empty cell is NaN)."""
    if column not in df:
        return pd.Series("", index=df.index)
    return df[column].astype(object).where(df[column].notna(), "").astype(str)


def band_member_rows(df: pd.DataFrame) -> pd.Series:
    """True for the summary rows of band members (a ``band_of`` case)."""
    return _text(df, "band_of") != ""


def band_frame(df: pd.DataFrame) -> pd.DataFrame:
    """bands.csv from summary rows (:data:`BAND_COLUMNS`): one row per nominal case with members, criterion
    and metric of :data:`METRICS`, in the order of the summary. Empty without a band member."""
    of = _text(df, "band_of")
    if not (of != "").any():
        return pd.DataFrame(columns=list(BAND_COLUMNS))
    what = _text(df, "band_member")
    out: list[dict[str, Any]] = []
    for case in dict.fromkeys(of[of != ""]):
        for label in dict.fromkeys(df.loc[of == case, "label"]):
            members = df[(of == case) & (df["label"] == label)]
            # the nominal run: the case's own, at the members' resolution (its comparison resolution)
            at = (df["horizon_mm"] == members["horizon_mm"].iloc[0]) & (df["m"] == members["m"].iloc[0])
            nominal = df[(df["case"] == case) & (of == "") & (df["label"] == label) & at]
            kinds = what[members.index].str.split(" ").str[0]
            for metric in METRICS:
                nom = float(_values(nominal, metric)[0]) if len(nominal) == 1 else math.nan
                vals = _values(members, metric)
                devs = np.array([deviation(metric, float(m), nom) for m in vals])
                rec: dict[str, Any] = {
                    "case": case,
                    "criterion": label,
                    "metric": metric,
                    "value": nom,
                    "band": _band(metric, nom, vals),
                }
                for kind in KINDS:
                    mine = (kinds == kind).to_numpy()
                    rec[f"band_{kind}"] = _band(metric, nom, vals[mine]) if mine.any() else math.nan
                rec["members"] = len(members)
                finite = np.isfinite(devs)
                rec["widest"] = str(what[members.index[int(np.nanargmax(devs))]]) if finite.any() else ""
                out.append(rec)
    return pd.DataFrame(out, columns=list(BAND_COLUMNS))


def verdict(value_a: float, band_a: float, value_b: float, band_b: float) -> int:
    """1 when A is better (its |value| lower by more than both bands), -1 when B is, 0 when not discriminated
    (the gap within a band, or a value or band unknown)."""
    a, b = abs(value_a), abs(value_b)
    gap = abs(a - b)
    if not all(math.isfinite(v) for v in (a, b, band_a, band_b)) or not (gap > band_a and gap > band_b):
        return 0
    return 1 if a < b else -1


def verdict_frame(bands: pd.DataFrame) -> pd.DataFrame:
    """verdicts.csv (:data:`VERDICT_COLUMNS`): every pair of criteria on every case with a band, on each metric
    of :data:`VERDICT_METRICS` that either has: the better criterion, or :data:`NOT_DISCRIMINATED`."""
    out: list[dict[str, Any]] = []
    rows = bands[bands["metric"].isin(VERDICT_METRICS)]
    for (case, metric), g in rows.groupby(["case", "metric"], sort=False):
        recs = g.to_dict("records")
        for ra, rb in itertools.combinations(recs, 2):
            if not (math.isfinite(ra["value"]) or math.isfinite(rb["value"])):
                continue
            v = verdict(ra["value"], ra["band"], rb["value"], rb["band"])
            better = {1: ra["criterion"], -1: rb["criterion"], 0: ""}[v]
            out.append(
                {
                    "case": case,
                    "metric": metric,
                    "criterion_a": ra["criterion"],
                    "criterion_b": rb["criterion"],
                    "value_a": ra["value"],
                    "band_a": ra["band"],
                    "value_b": rb["value"],
                    "band_b": rb["band"],
                    "gap": abs(abs(ra["value"]) - abs(rb["value"])),
                    "better": better,
                    "verdict": f"{better} better" if better else NOT_DISCRIMINATED,
                }
            )
    return pd.DataFrame(out, columns=list(VERDICT_COLUMNS))


#: Columns of a family verdict (family_frame).
FAMILY_COLUMNS = ("family", "metric", "criterion", "cases", "value", "band", "rank", "verdict")


def family_frame(
    bands: pd.DataFrame, families: dict[str, list[str]], metric: str = "mean_deviation_mm"
) -> pd.DataFrame:
    """The verdict per benchmark family (:data:`FAMILY_COLUMNS`): per criterion, the mean of ``metric``'s
    nominal magnitude over the family's cases and the mean of their bands (a criterion missing a value or a band
    on a case of the family gets NaN). The lowest is the family's best only when :func:`verdict` finds it better
    than every other criterion; else each criterion it does not beat is *not discriminated* from it.

    ``verdict``: "best", "not discriminated" (from the best), or "worse" (the best beats it beyond both bands)."""
    out: list[dict[str, Any]] = []
    rows = bands[bands["metric"] == metric]
    for family, cases in families.items():
        sub = rows[rows["case"].isin(cases)]
        recs = []
        for crit in dict.fromkeys(sub["criterion"]):
            mine = sub[sub["criterion"] == crit]
            have = set(mine["case"]) == set(cases)
            vals = mine["value"].abs().to_numpy(float)
            bnds = mine["band"].to_numpy(float)
            recs.append(
                {
                    "family": family,
                    "metric": metric,
                    "criterion": crit,
                    "cases": len(mine),
                    "value": float(vals.mean()) if have else math.nan,
                    "band": float(bnds.mean()) if have else math.nan,
                }
            )
        finite = [r for r in recs if math.isfinite(r["value"])]
        order = sorted(finite, key=lambda r: r["value"])
        for k, r in enumerate(order):
            r["rank"] = k + 1
        best = order[0] if order else None
        for r in recs:
            r.setdefault("rank", math.nan)
            if best is None or not math.isfinite(r["value"]):
                r["verdict"] = NOT_DISCRIMINATED
            elif r is best:
                others = [o for o in finite if o is not best]
                beats = [verdict(best["value"], best["band"], o["value"], o["band"]) == 1 for o in others]
                r["verdict"] = "best" if others and all(beats) else NOT_DISCRIMINATED
            else:
                r["verdict"] = (
                    "worse" if verdict(best["value"], best["band"], r["value"], r["band"]) == 1 else (NOT_DISCRIMINATED)
                )
        out += recs
    return pd.DataFrame(out, columns=list(FAMILY_COLUMNS))
