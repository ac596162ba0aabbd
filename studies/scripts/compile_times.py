"""List the numba compilations of one run: when each started, how long it took, which kernel.

    python studies/scripts/compile_times.py CASE [--out DIR] [--threads T]

CASE is a catalogue name or a case file, as for ``pdfail run``. Only this process's compilations are listed
(outermost ones: a kernel's inlined or called helpers count in its own time), not those of the compile helper
(``PDFAIL_COMPILE_AHEAD=0`` keeps every compilation in this process). With a warm cache nothing is compiled and
the list is empty; point ``NUMBA_CACHE_DIR`` at an empty folder to measure a first run. Prints one row per
compilation (seconds since the script started, seconds spent, kernel), then the run's wall time and the total.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time

from numba.core import event

T0 = time.perf_counter()


class CompileListener(event.Listener):
    """Collects (start s since T0, duration s, qualified name) of each outermost ``numba:compile`` event."""

    def __init__(self) -> None:
        self.rows: list[tuple[float, float, str]] = []
        self._depth = 0
        self._start = 0.0
        self._name = ""

    def on_start(self, ev: event.Event) -> None:
        self._depth += 1
        if self._depth == 1:
            self._start = time.perf_counter()
            self._name = ev.data["dispatcher"].py_func.__qualname__

    def on_end(self, ev: event.Event) -> None:
        if self._depth == 1:
            self.rows.append((self._start - T0, time.perf_counter() - self._start, self._name))
        self._depth -= 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("--out", help="run folder (default: a temporary one, removed afterwards)")
    ap.add_argument("--threads", type=int)
    args = ap.parse_args(argv)
    import pdfail
    from pdfail.errors import PdfailError

    listener = CompileListener()
    with tempfile.TemporaryDirectory() as tmp, event.install_listener("numba:compile", listener):
        t = time.perf_counter()
        try:
            pdfail.run(args.case, out=args.out or f"{tmp}/run", threads=args.threads)
        except PdfailError as exc:  # a bad case or option: one line, as pdfail run gives it
            print(f"compile_times: error: {exc}", file=sys.stderr)
            return 2
        wall = time.perf_counter() - t
    for start, seconds, name in listener.rows:
        print(f"{start:8.2f} {seconds:7.2f}  {name}")
    total = sum(r[1] for r in listener.rows)
    print(f"run {wall:.1f} s; {len(listener.rows)} compilations, {total:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
