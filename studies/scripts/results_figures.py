"""Copy the figures of docs/results.md from two finished study folders into docs/figures/.

    pdfail study studies/paper.yaml --out results/paper
    pdfail study studies/criteria_calibrated.yaml --out results/criteria_calibrated
    python studies/scripts/results_figures.py results/paper results/criteria_calibrated [--dest docs/figures]

Each figure is the study's own PNG (report/ draws them; this script only copies), renamed
``<study>__<case>__<figure>.png``. A missing figure or one of 300 kB or more is an error (exit 2) and nothing is
copied. Run from the repository root.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

#: Largest committed figure, bytes.
MAX_BYTES = 300_000

#: (study, case, figure) of every figure in docs/results.md.
FIGURES = [
    *[("criteria_calibrated", c, "overlay") for c in (
        "dlsp_a30", "dlsp_a45", "dlsp_a62p5", "scb_pmma_b30", "pmma_beam_e01", "concrete_beam_offset",
        "kalthoff_winkler")],
    ("criteria_calibrated", "scb_pmma_b30", "load_displacement"),
    ("criteria_calibrated", "concrete_beam_offset", "load_displacement"),
    *[("paper", c, f) for c in ("dlsp_a30", "dlsp_a45", "dlsp_a62p5", "pmma_beam_e01")
      for f in ("overlay", "path_convergence")],
]


def target_name(study: str, case: str, figure: str) -> str:
    return f"{study}__{case}__{figure}.png"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paper", type=Path, help="output folder of studies/paper.yaml")
    ap.add_argument("criteria", type=Path, help="output folder of studies/criteria_calibrated.yaml")
    ap.add_argument("--dest", type=Path, default=Path("docs/figures"))
    args = ap.parse_args(argv)
    roots = {"paper": args.paper, "criteria_calibrated": args.criteria}
    todo = []
    for study, case, fig in FIGURES:
        src = roots[study] / case / f"{fig}.png"
        if not src.is_file():
            print(f"results_figures: error: {src}: missing (run the study first)", file=sys.stderr)
            return 2
        if src.stat().st_size >= MAX_BYTES:
            print(f"results_figures: error: {src}: {src.stat().st_size} bytes, limit {MAX_BYTES}", file=sys.stderr)
            return 2
        todo.append((src, args.dest / target_name(study, case, fig)))
    args.dest.mkdir(parents=True, exist_ok=True)
    for src, dst in todo:
        shutil.copyfile(src, dst)
        print(f"{dst}  {dst.stat().st_size // 1000} kB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
