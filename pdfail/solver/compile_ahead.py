"""Compile a run's kernels before the first step, on two cores when a first run has them.

A run's kernels are compiled the first time they are called and kept in numba's cache, so on a fresh install
a first run waits for every compilation in turn, on one core. On such a run (no cache index for the
fast-path force kernel yet) with another core free, :func:`helper_ahead` starts a helper process
(``python -m pdfail.solver.compile_ahead``) while the model is set up; it imports numba and the kernels and
waits. :func:`prepare` then takes the calls of one step (the force pass, the integration and the damage
field: :meth:`pdfail.solver.simulation.Simulation.kernel_calls`), reads their argument types off the
simulation's own arrays, hands the helper the largest compilations and a few more (:data:`HELPER_KERNELS`)
and compiles the rest itself; the helper writes into numba's cache, which this process then loads.
Whatever the helper did not deliver (it failed, was killed, or took longer than :data:`HELPER_TIMEOUT_S`) is
compiled here as before, so the helper can only save time, never change a result.

The helper gets its work as a pickle on stdin and exits when stdin closes, so it does not outlive this
process; ``PDFAIL_COMPILE_AHEAD=0`` turns it off.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from typing import Any

#: Kernels the helper compiles (module, name): the fast path's force kernels and full-family dilatation
#: (with stress), the largest compilations, and the integration and damage kernels; this process compiles
#: the rest of the force pass in about the same time (measured on the quickstart case).
HELPER_KERNELS = frozenset(
    {
        ("pdfail.solver.kernels.grid", "force_pairs"),
        ("pdfail.solver.kernels.grid", "force_runs"),
        ("pdfail.solver.kernels.grid", "dilatation_runs"),
        ("pdfail.solver.kernels.integrate", "verlet_drift"),
        ("pdfail.solver.kernels.integrate", "verlet_kick"),
        ("pdfail.solver.kernels.bonds", "damage"),
    }
)
#: Longest wait for the helper (s); after it the helper is stopped and this process compiles its share.
HELPER_TIMEOUT_S = 300.0
ENV_SWITCH = "PDFAIL_COMPILE_AHEAD"


def kernel_signatures(calls: list[tuple[Any, tuple]]) -> list[tuple[Any, tuple]]:
    """The distinct (numba dispatcher, argument types) of ``calls`` in call order; plain functions (and every
    call under ``NUMBA_DISABLE_JIT``) are left out."""
    import numba
    from numba.core.dispatcher import Dispatcher

    seen: set[tuple[int, tuple]] = set()
    out = []
    for fn, args in calls:
        if not isinstance(fn, Dispatcher):
            continue
        sig = tuple(numba.typeof(a) for a in args)
        if (id(fn), sig) not in seen:
            seen.add((id(fn), sig))
            out.append((fn, sig))
    return out


def _key(fn: Any) -> tuple[str, str]:
    return fn.py_func.__module__, fn.py_func.__name__


def _cached(fn: Any, sig: tuple) -> bool:
    """Whether numba's cache holds ``fn`` for ``sig`` (False when it cannot be read)."""
    try:
        return fn._cache.load_overload(sig, fn.targetctx) is not None
    except Exception:  # noqa: BLE001 - private numba API: any failure only means "compile it here"
        return False


def _can_cache(fn: Any) -> bool:
    from numba.core.caching import NullCache

    return not isinstance(getattr(fn, "_cache", None), NullCache) and getattr(fn, "_cache", None) is not None


def split(sigs: list[tuple[Any, tuple]]) -> tuple[list[tuple[Any, tuple]], list[tuple[Any, tuple]]]:
    """(helper's share, this process's share) of ``sigs``: the helper takes :data:`HELPER_KERNELS`."""
    helper = [(fn, sig) for fn, sig in sigs if _key(fn) in HELPER_KERNELS]
    here = [(fn, sig) for fn, sig in sigs if _key(fn) not in HELPER_KERNELS]
    return helper, here


def _wanted() -> bool:
    if os.environ.get(ENV_SWITCH, "1").strip() == "0":
        return False
    from .threads import free_cores

    return free_cores() >= 2


def _looks_cold() -> bool:
    """Whether numba has no cache index for the fast-path force kernel yet (a first run; any doubt: False)."""
    try:
        from .kernels import grid

        cache = grid.force_pairs._cache
        return _can_cache(grid.force_pairs) and not os.path.exists(cache._cache_file._index_path)
    except Exception:  # noqa: BLE001 - private numba API: without it the helper is not started
        return False


_pending: list[subprocess.Popen] = []  # the helper started by helper_ahead(), until prepare() hands it work


def start_helper() -> subprocess.Popen:
    """Start the helper process: it imports numba and the kernels, then waits for its work on stdin."""
    env = dict(os.environ, NUMBA_NUM_THREADS="1")
    return subprocess.Popen(
        [sys.executable, "-m", "pdfail.solver.compile_ahead"],
        stdin=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
    )


def send_work(proc: subprocess.Popen, work: list[tuple[Any, tuple]]) -> None:
    """Hand the helper its (dispatcher, types) pairs (none: it exits); stdin stays open for its lifetime."""
    payload = pickle.dumps([(*_key(fn), sig) for fn, sig in work]) if work else b""
    assert proc.stdin is not None
    try:
        proc.stdin.write(len(payload).to_bytes(8, "little") + payload)
        proc.stdin.flush()
    except OSError:  # the helper has died: this process compiles everything
        pass


def stop_helper(proc: subprocess.Popen, timeout: float) -> int | None:
    """Wait up to ``timeout`` s for the helper, then stop it; its exit code (None if it had to be killed)."""
    try:
        return proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stdin is not None:
            with contextlib.suppress(OSError):
                proc.stdin.close()


@contextlib.contextmanager
def helper_ahead(enabled: bool = True) -> Iterator[None]:
    """Around building and running a case: on a first run (no cache index yet) with a free core, start the
    helper at once, so that its start-up overlaps the model's set-up; :func:`prepare` hands it its work. A
    helper that is still there when the block ends (the case failed to build, a stop signal) is stopped."""
    proc = start_helper() if enabled and _looks_cold() and _wanted() else None
    if proc is not None:
        _pending.append(proc)
    try:
        yield
    finally:
        if proc is not None:
            if proc in _pending:
                _pending.remove(proc)
            stop_helper(proc, 0.0)


def prepare(calls: list[tuple[Any, tuple]], *, helper: bool | None = None) -> dict[str, Any]:
    """Compile (or load) every kernel of ``calls`` now. ``helper``: None uses the helper that
    :func:`helper_ahead` started, if any; True starts one whenever its share is not empty (tests); False
    never. Returns what happened: the number of kernels, whether a helper compiled its share, its exit code
    and how long this process then waited for it (s)."""
    sigs = kernel_signatures(calls)
    theirs, mine = split(sigs)
    proc = _pending.pop() if _pending else None
    if helper is True and proc is None:
        proc = start_helper()
    idle = helper is False or not theirs or (helper is None and all(_cached(fn, sig) for fn, sig in theirs))
    if proc is not None and idle:
        send_work(proc, [])
        stop_helper(proc, HELPER_TIMEOUT_S)
        proc = None
    report: dict[str, Any] = {"kernels": len(sigs), "helper": proc is not None, "helper_exit": None}
    if proc is not None:
        send_work(proc, theirs)
    try:
        for fn, sig in mine:
            fn.compile(sig)
    except BaseException:  # a stop signal or a failure here: the helper's work is no longer wanted
        if proc is not None:
            stop_helper(proc, 0.0)
        raise
    t1 = time.perf_counter()
    if proc is not None:
        report["helper_exit"] = stop_helper(proc, HELPER_TIMEOUT_S)  # a stop signal in the wait kills it too
    report["wait_s"] = round(time.perf_counter() - t1, 3)  # for the helper, after this process's share
    for fn, sig in theirs:  # loads what the helper cached; compiles what it did not deliver
        fn.compile(sig)
    return report


def _watch_stdin() -> None:
    """Exit as soon as the parent closes (or loses) the pipe: the helper never outlives the run."""
    try:
        while sys.stdin.buffer.read(65536):
            pass
    finally:
        os._exit(3)


def _helper_main() -> int:
    """The helper: read [(module, name, types)] from stdin, compile each into numba's cache."""
    import importlib
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the parent, which stops the helper
    importlib.import_module("pdfail.solver.kernels.grid")  # numba and the kernels, while the parent sets up
    raw = sys.stdin.buffer.read(8)
    size = int.from_bytes(raw, "little") if len(raw) == 8 else 0
    work = pickle.loads(sys.stdin.buffer.read(size)) if size else []
    threading.Thread(target=_watch_stdin, daemon=True).start()
    for module, name, sig in work:
        getattr(importlib.import_module(module), name).compile(sig)
    return 0


if __name__ == "__main__":
    code = _helper_main()
    sys.stdout.flush()
    os._exit(code)  # not sys.exit: the stdin watcher blocks in a read that interpreter shutdown would wait for
