"""The ``pdfail`` command line: criteria, run, bench (and the study commands).

Bad input never gives a traceback: a one-line ``pdfail: error: ...`` and exit code 2.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

from .errors import PdfailError


def _cmd_criteria(args) -> int:
    from .plugins import load_criteria

    reg = load_criteria()
    if args.json:
        out = [{"name": n, "summary": c.summary, "needs": sorted(c.needs), "params": c.params_schema(),
                "module": c.__module__} for n, c in reg.items()]
        print(json.dumps(out, indent=2))
        return 0
    for name, cls in reg.items():
        props = cls.params_schema().get("properties", {})
        print(f"{name:18s} {cls.summary}")
        if props:
            print(f"{'':18s} params: {', '.join(props)}")
    return 0


def _cmd_run(args) -> int:
    from .config import load_case
    from .run import run_case

    cfg = load_case(args.case)
    outcome = run_case(cfg, args.out, file=args.case)
    m = outcome.manifest
    msg = (f"{cfg.name}: {m['status']} - {m['nodes']} nodes, {m['bonds']} bonds, {m['steps']} steps, "
           f"{m['broken_pairs']} pairs broken, {m['wall_s']:.1f} s -> {args.out}")
    print(msg)
    if outcome.status == "unstable":
        print(f"pdfail: error: {outcome.error}", file=sys.stderr)
        return 3
    if outcome.status == "interrupted":
        return 130
    return 0


def _cmd_bench(args) -> int:
    from .bench import run_bench

    params = json.loads(args.params) if args.params else None
    crit = None if args.criterion == "none" else args.criterion
    res = run_bench(nodes=args.nodes, m=args.m, steps=args.steps, warmup=args.warmup, criterion=crit,
                    params=params, threads=args.threads)
    if args.json:
        print(json.dumps(res))
    else:
        print(f"{res['nodes']} nodes, {res['bonds']} directed bonds, {res['steps']} steps in {res['seconds']:.3f} s "
              f"on {res['threads']} threads ({res['criterion']}): "
              f"{res['bond_updates_per_s'] / 1e6:.1f} M bond-updates/s, {res['bytes_per_bond']:.1f} B/bond")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pdfail", description="2D state-based peridynamics failure-criterion studies")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("criteria", help="list the registered failure criteria")
    c.add_argument("--json", action="store_true", help="print a JSON list with name, summary, params (JSON schema)")
    c.set_defaults(func=_cmd_criteria)
    r = sub.add_parser("run", help="run one simulation from a YAML case file")
    r.add_argument("case")
    r.add_argument("--out", required=True, help="output folder (result.npz, manifest.json)")
    r.set_defaults(func=_cmd_run)
    b = sub.add_parser("bench", help="time the standard plate (see pdfail.bench)")
    b.add_argument("--json", action="store_true")
    b.add_argument("--criterion", default="critical_stretch", help="criterion name, or 'none'")
    b.add_argument("--params", help="criterion params as JSON (default: the bench defaults)")
    b.add_argument("--nodes", type=int, default=90_000)
    b.add_argument("--m", type=float, default=4.0)
    b.add_argument("--steps", type=int, default=200)
    b.add_argument("--warmup", type=int, default=20)
    b.add_argument("--threads", type=int, default=None)
    b.set_defaults(func=_cmd_bench)
    try:
        from .study_cli import add_study_commands
    except ImportError:
        pass
    else:
        add_study_commands(sub)
    from .path_cli import add_path_commands

    add_path_commands(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except PdfailError as exc:
        print(f"pdfail: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("pdfail: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `pdfail study X --list | head`
        sys.stdout = open(os.devnull, "w")
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
