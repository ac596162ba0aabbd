"""Time-to-answer ratios, measured side by side in one sitting, and their table.

    python studies/scripts/ratios.py --out results/ratios [--repeat 3] [--save docs/data/ratios]
    python studies/scripts/ratios.py --table --out docs/data/ratios

One sitting, from the repository root, one command at a time:

- ``bench``: ``pdfail bench --json --criterion C`` for MNSC, critical stretch and energy in turn, ``--repeat``
  times (the default threads: the free cores); the value is ``bond_updates_per_s``.
- ``solver``: ``pdfail run studies/cases/CASE.yaml --threads 1`` and the same case's ``CASE_adr.yaml`` in turn,
  ``--repeat`` times, for the SCB β = 30° and DLSP α = 30° cases; the value is the command's wall time.
- ``cold``: ``pdfail study quickstart`` with ``NUMBA_CACHE_DIR`` an empty folder (a first run after install),
  then ``--repeat`` times again on that cache (warm); the value is the command's wall time.

Every command's value goes to a row of ``OUT/ratios.csv`` with the 1-minute load average before and after it;
the table gives each ratio from the means of its two sides, with every value. ``--sections`` runs only some of
the three; ``--table`` prints the table of an existing CSV and ``--save DIR`` copies the CSV to a data folder
(docs/performance.md's "Side by side" table reads docs/data/ratios).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

COLUMNS = ["section", "label", "repeat", "value", "unit", "load_before", "load_after", "command"]
SOLVER_CASES = ("scb_pmma_b30", "dlsp_a30")
#: (section, numerator label, denominator label, what, the target ratio, whether the ratio must stay below it)
RATIOS = [
    ("bench", "energy", "critical_stretch", "energy / critical stretch throughput", 0.8, False),
    ("bench", "mnsc", "critical_stretch", "MNSC / critical stretch throughput", None, False),
    *[("solver", f"{case}_adr", case, f"adr / explicit wall time, `{case}`", 3.0, True) for case in SOLVER_CASES],
    ("cold", "cold", "warm", "cold / warm `pdfail study quickstart`", 1.5, True),
]


def _timed(cmd: list[str], env: dict[str, str] | None = None) -> tuple[float, str, float, float]:
    """(wall s, stdout, load before, load after) of one command, which must succeed."""
    before = os.getloadavg()[0]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
    return time.perf_counter() - t0, out.stdout, before, os.getloadavg()[0]


def _row(section: str, label: str, i: int, value: float, unit: str, t: tuple, cmd: list[str]) -> dict:
    print(f"{section} {label} #{i}: {value:.4g} {unit} (load {t[2]:.2f} -> {t[3]:.2f})", file=sys.stderr)
    return {
        "section": section,
        "label": label,
        "repeat": i,
        "value": value,
        "unit": unit,
        "load_before": round(t[2], 2),
        "load_after": round(t[3], 2),
        "command": " ".join(cmd),
    }


def sit(out: Path, repeat: int, sections: list[str]) -> pd.DataFrame:
    """Run the sections' commands in turn and return (and write) the rows."""
    out.mkdir(parents=True, exist_ok=True)
    rows: list[dict] = []

    def keep(row: dict) -> None:
        rows.append(row)
        pd.DataFrame(rows, columns=COLUMNS).to_csv(out / "ratios.csv", index=False)

    if "bench" in sections:
        for i in range(1, repeat + 1):
            for crit in ("mnsc", "critical_stretch", "energy"):
                cmd = ["pdfail", "bench", "--json", "--criterion", crit]
                t = _timed(cmd)
                value = json.loads(t[1].strip().splitlines()[-1])["bond_updates_per_s"] / 1e6
                keep(_row("bench", crit, i, value, "M bond-updates/s", t, cmd))
    if "solver" in sections:
        for case in SOLVER_CASES:
            for i in range(1, repeat + 1):
                for name in (case, f"{case}_adr"):
                    cmd = ["pdfail", "run", f"studies/cases/{name}.yaml", "--threads", "1", "--out"]
                    t = _timed([*cmd, str(out / "runs" / f"{name}_{i}")])
                    keep(_row("solver", name, i, t[0], "s", t, [*cmd, "DIR"]))
    if "cold" in sections:
        cache = out / "numba_cache"
        shutil.rmtree(cache, ignore_errors=True)
        cache.mkdir(parents=True)
        env = {**os.environ, "NUMBA_CACHE_DIR": str(cache.resolve())}
        cmd = ["pdfail", "study", "quickstart", "--out"]
        for i in range(0, repeat + 1):
            label = "cold" if i == 0 else "warm"
            t = _timed([*cmd, str(out / "quickstart" / f"{label}_{i}")], env)
            keep(_row("cold", label, max(i, 1), t[0], "s", t, ["NUMBA_CACHE_DIR=CACHE", *cmd, "DIR"]))
    return pd.DataFrame(rows, columns=COLUMNS)


def _values(rows: pd.DataFrame, unit: str) -> str:
    fmt = "{:.0f}" if unit != "s" else "{:.1f}"
    return ", ".join(fmt.format(v) for v in rows["value"])


def markdown(table: pd.DataFrame) -> str:
    lines = [
        "| ratio | target | numerator, each run | denominator, each run | ratio of means | holds | load average |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for section, num, den, what, target, below in RATIOS:
        a = table[(table["section"] == section) & (table["label"] == num)]
        b = table[(table["section"] == section) & (table["label"] == den)]
        if a.empty or b.empty:
            continue
        unit = str(a["unit"].iloc[0])
        ratio = a["value"].mean() / b["value"].mean()
        goal = "–" if target is None else (f"≤ {target:g}" if below else f"≥ {target:g}")
        holds = (
            "–"
            if target is None
            else ("yes" if (round(ratio, 2) <= target if below else round(ratio, 2) >= target) else "no")
        )
        both = pd.concat([a, b])
        load = f"{both['load_before'].min():.1f}–{both['load_after'].max():.1f}"
        lines.append(
            f"| {what} | {goal} | {_values(a, unit)} {'s' if unit == 's' else 'M/s'} "
            f"| {_values(b, unit)} {'s' if unit == 's' else 'M/s'} | {ratio:.2f} | {holds} | {load} |"
        )
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="folder for the runs and OUT/ratios.csv")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each side (default 3)")
    ap.add_argument("--sections", default="bench,solver,cold", help="which of bench,solver,cold (default: all)")
    ap.add_argument("--table", action="store_true", help="only print the table of OUT/ratios.csv")
    ap.add_argument("--save", type=Path, help="also copy OUT/ratios.csv to this data folder")
    return ap


def render(argv: list[str] | None = None) -> str:
    """The table of ``--table --out DIR`` (docs/tables), as printed."""
    args = _parser().parse_args(argv)
    if not args.table:
        raise SystemExit("render needs --table")
    return markdown(pd.read_csv(args.out / "ratios.csv"))


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    sections = args.sections.split(",")
    unknown = sorted(set(sections) - {"bench", "solver", "cold"})
    if unknown or args.repeat < 1:
        print(
            f"ratios: error: --sections: unknown {unknown}" if unknown else "ratios: error: --repeat: at least 1",
            file=sys.stderr,
        )
        return 2
    table = pd.read_csv(args.out / "ratios.csv") if args.table else sit(args.out, args.repeat, sections)
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(args.out / "ratios.csv", args.save / "ratios.csv")
    print(markdown(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
