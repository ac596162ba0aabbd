"""Time to answer: run shipped studies one after another, each timed whole, and tabulate runs and wall time.

    python studies/scripts/time_to_answer.py quickstart studies/fair_contest.yaml --out results/time_to_answer

Each study runs as ``pdfail study STUDY --out OUT/<name>`` in a fresh process (what a user waits for, with its
calibration, reporting and worker start-up). For each study the script writes a row to
``OUT/time_to_answer.csv``: wall time, the study's runs (summary.csv rows), its calibration fits and their runs
(calibration.csv), the runs that ended by a stop rule, and the 1-minute load average before and after; then it
prints the table as markdown (docs/performance.md, "Time to answer"). ``--table`` only prints the table of an
existing CSV (``--only NAME,...`` its rows of those studies); ``--save DIR`` also copies the CSV to DIR, a data
folder that ``--table --out DIR`` reads in turn (docs/calibration.md shows the fair_contest row of
docs/data/time_to_answer). Run it on a quiet machine: the load average says whether it was.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

COLUMNS = ["study", "runs", "fits", "calibration_runs", "stopped_by_rule", "wall_s", "load_before", "load_after"]


def _study_name(study: str) -> str:
    return Path(study).stem if study.endswith((".yaml", ".yml")) else study


def _count(out: Path) -> dict[str, float]:
    summary = pd.read_csv(out / "summary.csv")
    row: dict[str, float] = {"runs": len(summary), "fits": 0, "calibration_runs": 0}
    row["stopped_by_rule"] = int(summary["stop_reason"].fillna("").isin(["", "end_time"]).eq(False).sum())
    cal = out / "calibration.csv"
    if cal.is_file():
        fits = pd.read_csv(cal)
        fits = fits[fits["runs"] > 0]
        row["fits"], row["calibration_runs"] = len(fits), int(fits["runs"].sum())
    return row


def run_studies(studies: list[str], out: Path) -> pd.DataFrame:
    """Run each study whole, timed, and return the table (also written to OUT/time_to_answer.csv)."""
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for study in studies:
        folder = out / _study_name(study)
        before = os.getloadavg()[0]
        t0 = time.perf_counter()
        subprocess.run(["pdfail", "study", study, "--out", str(folder)], check=True)
        wall = time.perf_counter() - t0
        rows.append(
            {
                "study": _study_name(study),
                **_count(folder),
                "wall_s": round(wall, 1),
                "load_before": round(before, 2),
                "load_after": round(os.getloadavg()[0], 2),
            }
        )
        table = pd.DataFrame(rows, columns=COLUMNS)
        table.to_csv(out / "time_to_answer.csv", index=False)
    return pd.DataFrame(rows, columns=COLUMNS)


def markdown(table: pd.DataFrame) -> str:
    lines = [
        "| study | runs | fits (runs) | ended by the stop rule | wall time | load average before → after |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for r in table.itertuples():
        fits = f"{r.fits} ({r.calibration_runs})" if r.fits else "–"
        minutes = f"{r.wall_s / 60:.1f} min" if r.wall_s >= 120 else f"{r.wall_s:.0f} s"
        lines.append(
            f"| `{r.study}` | {r.runs} | {fits} | {r.stopped_by_rule} of {r.runs} | {minutes} | "
            f"{r.load_before:.1f} → {r.load_after:.1f} |"
        )
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("studies", nargs="*", help="study names or files, run in this order")
    ap.add_argument("--out", type=Path, required=True, help="folder for the studies' outputs and the CSV")
    ap.add_argument("--table", action="store_true", help="only print the table of OUT/time_to_answer.csv")
    ap.add_argument("--only", help="with --table: NAME,... the studies whose rows to print")
    ap.add_argument("--save", type=Path, help="also copy OUT/time_to_answer.csv to this data folder")
    return ap


def _table(args: argparse.Namespace) -> pd.DataFrame:
    table = pd.read_csv(args.out / "time_to_answer.csv")
    return table[table["study"].isin(args.only.split(","))] if args.only else table


def render(argv: list[str] | None = None) -> str:
    """The table of ``--table --out DIR`` (docs/tables), as printed."""
    args = _parser().parse_args(argv)
    if not args.table:
        raise SystemExit("render needs --table")
    return markdown(_table(args))


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    table = _table(args) if args.table else run_studies(args.studies, args.out)
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(args.out / "time_to_answer.csv", args.save / "time_to_answer.csv")
    print(markdown(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
