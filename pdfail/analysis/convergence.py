"""Self-convergence of crack paths under refinement: the path change between successive resolutions.

A study's runs of one case and criterion form *refinement families*: a delta-sweep (at fixed m) and an m-sweep
(at fixed delta), the base run joining the family it shares m, or delta, with; and a delta_m sweep, whose levels
refine delta and m together (dx = delta / m falls), the family that can converge to the local solution. Ordered
from coarse to fine (dx falling), each pair of successive runs gives the *path change*: the symmetric mean
distance (mm) between the two runs' crack paths (every branch of every tip, from path.csv), and their Hausdorff
distance, by :func:`pdfail.analysis.polylines.deviation`; the change of the kink angle and of the initiation
angle; and, from three successive runs, the observed order of convergence of the path (:func:`observed_order`).
A family has *converged* when the path change of its two finest runs is below :data:`CONVERGED_DX` times the
finer run's dx (half a grid spacing, this project's choice: a path cannot be located better than the grid).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pandas as pd

from .paths import branches
from .polylines import deviation, wrap180

#: Path change, a fraction of the finer run's dx, below which the two finest runs of a family count as converged.
CONVERGED_DX = 0.5

#: Refinement families at a fixed parameter: (sweep tag, column that refines, True when a larger value is finer).
FAMILIES = (("delta", "horizon_mm", False), ("m", "m", True))

#: The family whose levels refine delta and m together (ordered by dx).
DELTA_M = "delta_m"

#: Largest |order| :func:`observed_order` looks for (beyond it: NaN).
MAX_ORDER = 50.0

#: Columns of convergence.csv, in order (new columns are appended).
CONVERGENCE_COLUMNS = (
    "case",
    "label",
    "family",
    "fixed",
    "coarse_run",
    "fine_run",
    "coarse_horizon_mm",
    "coarse_m",
    "fine_horizon_mm",
    "fine_m",
    "fine_dx_mm",
    "path_change_mm",
    "path_change_hausdorff_mm",
    "kink_change_deg",
    "finest_pair",
    "converged",
    "coarse_dx_mm",
    "path_change_dx",
    "initiation_change_deg",
    "observed_order",
)

PathReader = Callable[[str], list[np.ndarray] | None]


def _finished(runs: pd.DataFrame) -> pd.DataFrame:
    return runs[runs["status"].isin(["ok", "unstable"])]


def family_runs(sub: pd.DataFrame, tag: str) -> pd.DataFrame:
    """The runs of one case's ``tag`` family (``delta``, ``m`` or ``delta_m``), for ``delta`` and ``m`` the base
    run included when it shares the fixed parameter; only finished runs."""
    tags = sub["sweep"].astype(str).str.split(";")
    own = sub[tags.apply(lambda ts: tag in ts)]
    if not len(own) or tag == DELTA_M:
        return _finished(own)
    fixed = "m" if tag == "delta" else "horizon_mm"
    return _finished(sub[sub[fixed].isin(own[fixed].unique())])


def read_paths(out: Path) -> PathReader:
    """A reader of ``out/runs/<run_id>/path.csv`` as polylines in mm (None when missing or empty)."""

    def read(run_id: str) -> list[np.ndarray] | None:
        f = out / "runs" / run_id / "path.csv"
        if not f.is_file():
            return None
        lines = [b for b in branches(pd.read_csv(f)) if len(b) >= 2]
        return lines or None

    return read


def _log_ratio(p: float, dx0: float, dx1: float, dx2: float) -> float:
    """ln((dx0^p - dx1^p) / (dx1^p - dx2^p)), the log of the ratio of successive changes of c dx^p."""
    a, b = math.log(dx0 / dx1), math.log(dx1 / dx2)
    shape = math.log(a / b) if abs(p) < 1e-12 else math.log(math.expm1(p * a) / math.expm1(p * b))
    return p * b + shape


def observed_order(e1: float, e2: float, dx0: float, dx1: float, dx2: float) -> float:
    """The observed order p of three levels dx0 > dx1 > dx2 whose successive changes are e1 (dx0 to dx1) and e2
    (dx1 to dx2): the root of e1 / e2 = (dx0^p - dx1^p) / (dx1^p - dx2^p), Richardson's estimate generalised
    to a non-constant refinement ratio (Roache 1998; Celik et al. 2008), which at a constant ratio r = dx1 / dx2
    is ln(e1 / e2) / ln r. e1 <= e2 gives p <= 0 (not in the asymptotic range). NaN when a change is NaN or
    zero, the spacings do not fall, or |p| > :data:`MAX_ORDER`."""
    if not (e1 > 0 and e2 > 0 and math.isfinite(e1) and math.isfinite(e2) and dx0 > dx1 > dx2 > 0):
        return math.nan
    target = math.log(e1 / e2)
    if math.isclose(dx0 / dx1, dx1 / dx2, rel_tol=1e-12):
        p = target / math.log(dx1 / dx2)
        return p if abs(p) <= MAX_ORDER else math.nan
    lo, hi = -MAX_ORDER, MAX_ORDER  # the log ratio rises monotonically with p: bisect
    if not _log_ratio(lo, dx0, dx1, dx2) <= target <= _log_ratio(hi, dx0, dx1, dx2):
        return math.nan
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _log_ratio(mid, dx0, dx1, dx2) < target:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12:
            break
    return 0.5 * (lo + hi)


def _angle_change(a, b, column: str) -> float:
    x, y = float(getattr(a, column, math.nan)), float(getattr(b, column, math.nan))
    return abs(wrap180(y - x)) if math.isfinite(x) and math.isfinite(y) else math.nan


def _fixed(tag: str, run) -> str:
    if tag == "delta":
        return f"m = {run.m:g}"
    if tag == "m":
        return f"delta = {run.horizon_mm:g} mm"
    return "none"


def _pair_row(case: str, label: str, tag: str, a, b, read: PathReader) -> dict:
    pa, pb = read(str(a.run_id)), read(str(b.run_id))
    step = 0.25 * float(min(a.dx_mm, b.dx_mm))
    mean, haus = deviation(pa, pb, step) if pa is not None and pb is not None else (math.nan, math.nan)
    return {
        "case": case,
        "label": label,
        "family": tag,
        "fixed": _fixed(tag, a),
        "coarse_run": a.run_id,
        "fine_run": b.run_id,
        "coarse_horizon_mm": a.horizon_mm,
        "coarse_m": a.m,
        "fine_horizon_mm": b.horizon_mm,
        "fine_m": b.m,
        "fine_dx_mm": b.dx_mm,
        "path_change_mm": mean,
        "path_change_hausdorff_mm": haus,
        "kink_change_deg": _angle_change(a, b, "kink_angle_deg"),
        "finest_pair": False,
        "converged": False,
        "coarse_dx_mm": a.dx_mm,
        "path_change_dx": mean / float(b.dx_mm),
        "initiation_change_deg": _angle_change(a, b, "initiation_angle_deg"),
        "observed_order": math.nan,
    }


def _families(sub: pd.DataFrame) -> Iterator[tuple[str, list]]:
    """(tag, runs from coarse to fine) of every refinement family of one case and criterion."""
    for tag, col, finer_up in FAMILIES:
        fam = family_runs(sub, tag)
        for _, grp in fam.groupby("m" if tag == "delta" else "horizon_mm", sort=False):
            yield tag, list(grp.sort_values(col, ascending=finer_up).itertuples())
    fam = family_runs(sub, DELTA_M)
    if len(fam):
        yield DELTA_M, list(fam.sort_values(["dx_mm", "m"], ascending=[False, True]).itertuples())


def convergence_frame(df: pd.DataFrame, read: PathReader, tol_dx: float = CONVERGED_DX) -> pd.DataFrame:
    """convergence.csv: one row per pair of successive runs of every (case, label, family) of a summary; a
    family is converged when its finest pair's path change is below ``tol_dx`` times the finer run's dx."""
    rows: list[dict] = []
    for (case, label), sub in df.groupby(["case", "label"], sort=False):
        for tag, runs in _families(sub):
            pairs = [_pair_row(str(case), str(label), tag, a, b, read) for a, b in itertools.pairwise(runs)]
            for prev, row in itertools.pairwise(pairs):
                row["observed_order"] = observed_order(
                    prev["path_change_mm"],
                    row["path_change_mm"],
                    float(prev["coarse_dx_mm"]),
                    float(prev["fine_dx_mm"]),
                    float(row["fine_dx_mm"]),
                )
            if pairs:
                last = pairs[-1]
                last["finest_pair"] = True
                last["converged"] = bool(last["path_change_dx"] < tol_dx)
            rows += pairs
    return pd.DataFrame(rows, columns=list(CONVERGENCE_COLUMNS))
