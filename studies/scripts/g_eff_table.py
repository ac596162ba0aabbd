"""The running-crack dissipation table: G_eff/G0 of the DCB (pdfail.execution.dcb) per criterion, plane and nu.

    python studies/scripts/g_eff_table.py [--criteria critical_stretch,energy] [--nu 0.15,0.2,...]
        [--planes stress,strain] [--m 3] [--rows 20] [--influence one] [--param formula=lps ...]
        [--save DIR [--append]]
    python studies/scripts/g_eff_table.py --table DIR [--pivot]

The material is PMMA-like (E 2.94 GPa, rho 1190 kg/m^3, G0 300 J/m^2, sigma_t 5 MPa) at the given nu, the
horizon 3 mm x m/3 (dx = 1 mm), thickness 5 mm; each criterion takes its default strength from G0 unless
``--param`` sets one (``--param formula=lps`` gives critical stretch the rigid-split s0; a parameter a criterion
does not have is left out for it). One thread. Prints a Markdown table: g_eff (the broken pairs' work per new
crack area / G0), g_ledger (the energy ledger's broken-bond energy against the tip position / G0), the measured
growth in horizons, and the run's seconds. ``--save DIR`` also writes the rows to DIR/g_eff.csv (``--append``
adds them to an existing one); ``--table DIR`` prints the table of DIR/g_eff.csv without running anything, and
``--pivot`` prints g_eff alone, one row per criterion (with its ``--param``s), plane and m, one column per nu.
docs/calibration.md, "Running-crack dissipation", shows the pivot of docs/data/g_eff.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import pandas as pd

NUS = "0.15,0.2,0.22,0.25,0.3,0.35,0.38,0.4"
COLUMNS = ["criterion", "params", "plane", "nu", "m", "influence", "g_eff", "g_ledger", "growth_over_delta", "seconds",
           "note"]  # fmt: skip
HEADER = [
    "| criterion | plane | nu | g_eff | g_ledger | growth/delta | s |",
    "| --- | --- | --- | --- | --- | --- | --- |",
]


def row_line(r: dict) -> str:
    """One row of the full table."""
    note = r["note"] if isinstance(r["note"], str) and r["note"] else ""
    return (
        f"| {r['criterion']} | {r['plane']} | {r['nu']:g} | {r['g_eff']:.3f} | {r['g_ledger']:.3f} "
        f"| {r['growth_over_delta']:.1f} | {r['seconds']:.1f} |{' ' + note if note else ''}"
    )


def pivot(table: pd.DataFrame) -> str:
    """g_eff alone: one row per criterion (and its parameters), plane and m; one column per nu."""
    nus = sorted(set(table["nu"]))
    lines = ["| criterion | plane | m | " + " | ".join(f"ν {nu:g}" for nu in nus) + " |",
             "| --- | --- | --- |" + " --- |" * len(nus)]  # fmt: skip
    keys = ["criterion", "params", "plane", "m"]
    for (name, params, plane, m), rows in table.fillna({"params": ""}).groupby(keys, sort=False):
        label = f"{name} ({params})" if params else name
        by_nu = dict(zip(rows["nu"], rows["g_eff"], strict=True))
        cells = [f"{by_nu[nu]:.3f}" if nu in by_nu else "–" for nu in nus]
        lines.append(f"| {label} | {plane} | {m:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table_text(table: pd.DataFrame, as_pivot: bool = False) -> str:
    if as_pivot:
        return pivot(table)
    return "\n".join([*HEADER, *(row_line(r) for r in table.to_dict("records"))])


def measure(args: argparse.Namespace) -> pd.DataFrame:
    """Run the DCB for every criterion, plane and nu, printing each row as it comes."""
    # lazy: the table modes (--table, docs/tables) render without loading the solver
    import numba

    from pdfail.criteria.registry import get_criterion
    from pdfail.execution.dcb import dcb_dissipation
    from pdfail.model.materials import Material

    numba.set_num_threads(1)
    raw = dict(p.split("=", 1) for p in args.param)
    print("\n".join(HEADER), flush=True)
    rows = []
    for name in args.criteria.split(","):
        cls = get_criterion(name)
        params = {k: v for k, v in raw.items() if k in cls.Params.model_fields}
        for plane in args.planes.split(","):
            for nu in (float(v) for v in args.nu.split(",")):
                t0 = time.perf_counter()
                r = dcb_dissipation(
                    cls(cls.parse_params(params)),
                    Material(2.94e9, nu, 1190.0, plane, 300.0, 5e6),
                    horizon=1e-3 * args.m,
                    m=args.m,
                    thickness=5e-3,
                    influence=args.influence,
                    rows=args.rows,
                )
                row = {
                    "criterion": name,
                    "params": ",".join(f"{k}={v}" for k, v in params.items()),
                    "plane": plane,
                    "nu": nu,
                    "m": args.m,
                    "influence": args.influence,
                    "g_eff": r.g_eff,
                    "g_ledger": r.g_ledger,
                    "growth_over_delta": r.growth / r.horizon,
                    "seconds": time.perf_counter() - t0,
                    "note": r.note or "",
                }
                rows.append(row)
                print(row_line(row), flush=True)
    return pd.DataFrame(rows, columns=COLUMNS)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--criteria", default="critical_stretch,energy")
    ap.add_argument("--nu", default=NUS)
    ap.add_argument("--planes", default="stress,strain")
    ap.add_argument("--m", type=float, default=3.0)
    ap.add_argument("--rows", type=int, default=None, help="node rows of the strip (default 20 m/3)")
    ap.add_argument("--influence", default="one", choices=("one", "inverse_length"))
    ap.add_argument("--param", action="append", default=[], help="KEY=VALUE, a criterion parameter")
    ap.add_argument("--save", type=Path, help="also write the rows to SAVE/g_eff.csv")
    ap.add_argument("--append", action="store_true", help="with --save: add the rows to an existing g_eff.csv")
    ap.add_argument("--table", type=Path, help="only print the table of TABLE/g_eff.csv")
    ap.add_argument("--pivot", action="store_true", help="g_eff alone, one column per nu")
    return ap


def render(argv: list[str] | None = None) -> str:
    """The table of ``--table DIR`` (docs/tables), as printed."""
    args = _parser().parse_args(argv)
    if args.table is None:
        raise SystemExit("render needs --table DIR")
    return table_text(pd.read_csv(args.table / "g_eff.csv"), args.pivot)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.table is not None:
        print(render(argv))
        return 0
    table = measure(args)
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        path = args.save / "g_eff.csv"
        if args.append and path.is_file():
            table = pd.concat([pd.read_csv(path, keep_default_na=False, na_values=[""]), table], ignore_index=True)
        table.to_csv(path, index=False)
    if args.pivot:
        print(pivot(table))
    return 0


if __name__ == "__main__":
    sys.exit(main())
