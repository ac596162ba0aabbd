"""A study's fits as a markdown table: per calibration plate and resolution, each criterion's fitted strength,
its runs and the running-crack dissipation G_eff/G0 (flagged beyond 10 %), from calibration.csv.

    python studies/scripts/calibration_table.py results/criteria_calibrated [--save docs/data/criteria_calibrated]
    python studies/scripts/calibration_table.py docs/data/criteria_calibrated

FOLDER is a study's output folder or a data folder that ``--save`` wrote (calibration.csv with the columns the
table reads). docs/calibration.md shows this table for studies/criteria_calibrated.yaml.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

FLAG = 0.10  # the leaderboard's G_eff flag (pdfail.report.tables)
#: calibration.csv columns the table reads (what --save keeps).
COLUMNS = ["calibration_case", "name", "horizon_mm", "m", "strength", "value", "runs", "converged", "g_eff_ratio"]


def calibration_table(out: Path) -> str:
    cal = pd.read_csv(out / "calibration.csv")
    labels = list(dict.fromkeys(cal["name"]))
    lines = ["| plate, δ, m | " + " | ".join(labels) + " |", "| --- |" + " --- |" * len(labels)]
    for (plate, h, m), rows in cal.groupby(["calibration_case", "horizon_mm", "m"], sort=False):
        cells = []
        for label in labels:
            r = rows[rows["name"] == label].iloc[0]
            g = r["g_eff_ratio"]
            mark = " ⚑" if abs(g - 1.0) > FLAG else ""
            cells.append(f"{r['strength']} = {r['value']:.4g}; {r['runs']} runs; G_eff {g:.2f} G0{mark}")
        lines.append(f"| `{plate}`, {h:g} mm, {m:g} | " + " | ".join(cells) + " |")
    runs = int(cal["runs"].sum())
    lines.append("")
    converged = bool(cal["converged"].all())
    lines.append(
        f"{len(cal)} fits, {runs} runs ({runs / len(cal):.2f} per fit), all converged: {converged}; "
        "⚑: G_eff more than 10 % off G0."
    )
    lines.append("")
    per = []
    for label in labels:
        g = cal.loc[cal["name"] == label, "g_eff_ratio"]
        within = int(((g - 1.0).abs() <= FLAG).sum())
        per.append(f"{label} {within} of {len(g)} ({g.min():.2f}–{g.max():.2f} G0)")
    lines.append("G_eff within 10 % of G0: " + "; ".join(per) + ".")
    return "\n".join(lines)


def save(out: Path, dest: Path) -> None:
    """Copy the columns of OUT/calibration.csv that the table reads to DEST/calibration.csv."""
    dest.mkdir(parents=True, exist_ok=True)
    pd.read_csv(out / "calibration.csv")[COLUMNS].to_csv(dest / "calibration.csv", index=False)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("folder", type=Path, help="a study's output folder, or a data folder --save wrote")
    ap.add_argument("--save", type=Path, help="copy the table's inputs to this data folder")
    return ap


def render(argv: list[str] | None = None) -> str:
    """The table, as printed (docs/tables: no --save)."""
    args = _parser().parse_args(argv)
    return calibration_table(args.folder)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.save is not None:
        save(args.folder, args.save)
    print(calibration_table(args.folder))
    return 0


if __name__ == "__main__":
    sys.exit(main())
