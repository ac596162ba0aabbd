"""How each run of a study ended: the stop rule (or the end time) and when, as a markdown table.

    python studies/scripts/stop_table.py results/fair_contest [--save docs/data/fair_contest]
    python studies/scripts/stop_table.py docs/data/fair_contest [--cases a,b]

Reads the study's summary.csv and each run's manifest.json (``stop_reason``, ``stop_time``, and the planned end
time from ``resolved_config``); one row per case, one column per criterion label: "rule at t ms (end T ms)".
``--save DIR`` writes DIR/summary.csv with only the columns the table reads, the manifests' stop time and end
time added as ``stop_time_s`` and ``end_time_s``; FOLDER may be such a data folder. docs/calibration.md, "Runs end
when the fracture is over", shows this table for studies/fair_contest.yaml and studies/criteria_calibrated.yaml.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

#: summary.csv columns of a data folder.
COLUMNS = ["case", "label", "run_id", "stop_reason", "stop_time_s", "end_time_s"]


def stops(out: Path) -> pd.DataFrame:
    """One row per run: case, label, run_id, stop_reason, stop_time_s, end_time_s."""
    summary = pd.read_csv(out / "summary.csv")
    if {"stop_time_s", "end_time_s"} <= set(summary.columns):
        return summary[COLUMNS]
    rows = []
    for r in summary.itertuples():
        man = json.loads((out / "runs" / str(r.run_id) / "manifest.json").read_text())
        rows.append([r.case, r.label, r.run_id, man["stop_reason"], man["stop_time"],
                     man["resolved_config"]["time"]["end_time"]])  # fmt: skip
    return pd.DataFrame(rows, columns=COLUMNS)


def stop_table(out: Path, cases: list[str] | None = None) -> str:
    runs = stops(out)
    if cases:
        runs = runs[runs["case"].isin(cases)]
    labels = list(dict.fromkeys(runs["label"]))
    lines = ["| case | " + " | ".join(labels) + " |", "| --- |" + " --- |" * len(labels)]
    for case, rows in runs.groupby("case", sort=False):
        cells = []
        for label in labels:
            hit = rows[rows["label"] == label]
            if hit.empty:
                cells.append("–")
                continue
            r = hit.iloc[0]
            cells.append(f"{r['stop_reason']} at {r['stop_time_s'] * 1e3:.2f} ms (end {r['end_time_s'] * 1e3:g} ms)")
        lines.append(f"| `{case}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("folder", type=Path, help="a study's output folder, or a data folder --save wrote")
    ap.add_argument("--save", type=Path, help="copy the table's inputs to this data folder")
    ap.add_argument("--cases", type=lambda v: v.split(","), help="comma-separated cases: only their rows")
    return ap


def render(argv: list[str] | None = None) -> str:
    """The table, as printed (docs/tables: no --save)."""
    args = _parser().parse_args(argv)
    return stop_table(args.folder, args.cases)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        stops(args.folder).to_csv(args.save / "summary.csv", index=False)
    print(stop_table(args.folder, args.cases))
    return 0


if __name__ == "__main__":
    sys.exit(main())
