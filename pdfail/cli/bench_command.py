"""``pdfail bench [--json] [--criterion NAME]``: the standard plate timed after a warm-up (pdfail.solver.bench)."""
from __future__ import annotations

import argparse
import json


def _cmd_bench(args: argparse.Namespace) -> int:
    from ..solver.bench import run_bench

    params = json.loads(args.params) if args.params else None
    crit = None if args.criterion == "none" else args.criterion
    res = run_bench(nodes=args.nodes, m=args.m, steps=args.steps, warmup=args.warmup, criterion=crit,
                    params=params, threads=args.threads, history_every=args.history_every)
    if args.json:
        print(json.dumps(res))
    else:
        print(f"{res['nodes']} nodes, {res['bonds']} directed bonds, {res['steps']} steps in {res['seconds']:.3f} s "
              f"on {res['threads']} threads ({res['criterion']}): "
              f"{res['bond_updates_per_s'] / 1e6:.1f} M bond-updates/s, {res['bytes_per_bond']:.1f} B/bond"
              + (f"\nhistory every {args.history_every} steps: {res['history_cost_pct']:.2f} % of a step (ledger "
                 f"{res['ledger_overhead_pct']:+.2f} %, median of {res['steps'] // 2} alternate steps each; row "
                 f"{res['row_s'] * 1e3:.1f} ms = {res['row_s'] / res['step_s']:.2f} steps, median of {res['rows']})"
                 if args.history_every else ""))
    return 0


def add_bench_command(subparsers) -> None:
    b = subparsers.add_parser("bench", help="time the standard plate (see pdfail.solver.bench)")
    b.add_argument("--json", action="store_true")
    b.add_argument("--criterion", default="critical_stretch", help="criterion name, or 'none'")
    b.add_argument("--params", help="criterion params as JSON (default: the bench defaults)")
    b.add_argument("--nodes", type=int, default=90_000)
    b.add_argument("--m", type=float, default=4.0)
    b.add_argument("--steps", type=int, default=200)
    b.add_argument("--warmup", type=int, default=20)
    b.add_argument("--threads", type=int, default=None)
    b.add_argument("--history-every", type=int, default=0, metavar="N",
                   help="measure history.csv's cost: blocks of N steps alternately without and with history, "
                        "a row per block (default 0: no history)")
    b.set_defaults(func=_cmd_bench)
