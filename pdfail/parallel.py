"""Compiled loops split across threads: a *span kernel* is a serial, GIL-free numba function ``f(lo, hi, *args)``
over the items ``lo <= t < hi`` of a loop, and calling it runs ``[0, n)`` as contiguous spans, one per thread.

Why not numba's ``parallel=True``: every parallel region costs its own compilation of the outlined loop body
and the parallel lowering (measured in docs/performance.md: about 1.2 s per kernel even for a one-line body, and
a parallel kernel compiled about twice as long as the same loop serial), and its threads spin at barriers on a
busy machine. Here the loop is compiled once, serially, and threads are plain Python threads that call the
compiled span with the GIL released (``nogil=True``); one thread runs the whole loop in the calling thread, with
no pool at all.

The thread count is numba's (:func:`numba.get_num_threads` of the calling thread), so ``pdfail run --threads``,
``pdfail.run(threads=...)``, ``NUMBA_NUM_THREADS`` and a Dask worker's task threads (:mod:`pdfail.study.runner`)
set it as before. A loop of fewer than ``2 * grain`` items stays on the calling thread: handing a span to another
thread costs tens of microseconds. Each output element must be written by one item only (no two items write
the same element), as for a prange loop; a kernel that returns a value per span gives ``combine`` the spans'
values in order (e.g. :func:`sum` for counts), so a reduction is the same for a given thread count.

Plugin authors use it like ``numba.njit``::

    @span_kernel(lambda stretch, *_: len(stretch), fastmath=True)
    def mark(lo, hi, stretch, s0, mask):
        for k in range(lo, hi):
            mask[k] = stretch[k] > s0
"""

from __future__ import annotations

import contextlib
import functools
import os
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numba as nb

#: Items per span below which a loop over nodes or bonds stays on one thread (a node's row is ~10-100 bonds).
GRAIN = 2048
#: The same for loops of a few flops per item (a Verlet half step, a flag per bond).
CHEAP = 1 << 15
#: Multiplies every kernel's grain; 0 splits every loop as far as the threads allow (tests of the splitting).
grain_scale = 1.0
#: Options every span kernel gets (``options`` of :func:`span_kernel` add to or override them).
OPTIONS: dict[str, Any] = {"cache": True, "nogil": True}

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def _reset_after_fork() -> None:  # a forked child has none of the parent's threads
    global _pool, _pool_lock
    _pool = None
    _pool_lock = threading.Lock()


os.register_at_fork(after_in_child=_reset_after_fork)


def _executor() -> ThreadPoolExecutor:
    """The process's span threads, created on first use (at most numba's pool size less the caller)."""
    global _pool
    with _pool_lock:
        if _pool is None:
            size = max(1, int(nb.config.NUMBA_NUM_THREADS) - 1)  # type: ignore[attr-defined]
            _pool = ThreadPoolExecutor(max_workers=size, thread_name_prefix="pdfail-span")
        return _pool


def spans(n: int, threads: int, grain: int) -> list[int]:
    """Bounds [0, b1, ..., n] of at most ``threads`` contiguous spans of at least ``grain`` items (times
    :data:`grain_scale`; one span when n < 2 grain)."""
    k = max(1, min(threads, n // max(1, int(grain * grain_scale))))
    return [n * s // k for s in range(k + 1)]


def run_spans(kernel: Callable[..., Any], n: int, args: tuple, grain: int = GRAIN) -> list[Any]:
    """kernel(lo, hi, *args) over the spans of [0, n) on numba's thread count; the spans' return values in order.

    The calling thread runs the first span; it returns only when every span has finished, also when one raises
    (or a signal interrupts the wait), so no thread is still writing when the caller goes on."""
    b = spans(n, int(nb.get_num_threads()), grain)
    if len(b) == 2:
        return [kernel(0, n, *args)]
    pool = _executor()
    futures: list[Future] = [pool.submit(kernel, b[s], b[s + 1], *args) for s in range(1, len(b) - 1)]
    try:
        first = kernel(b[0], b[1], *args)
    finally:
        for f in futures:
            with contextlib.suppress(BaseException):  # re-raised below, once every span has stopped
                f.result()
    return [first] + [f.result() for f in futures]


class SpanKernel:
    """A compiled span kernel (``dispatcher``, numba) called with the loop's arguments only: the loop length is
    ``size(*args)`` and the spans are run by :func:`run_spans`; ``combine`` folds the spans' return values."""

    def __init__(self, py_func: Callable, size: Callable[..., int], grain: int, combine, options: dict[str, Any]):
        self.dispatcher = nb.njit(**{**OPTIONS, **options})(py_func)
        self.py_func = py_func
        self.size = size
        self.grain = grain
        self.combine = combine
        functools.update_wrapper(self, py_func)

    def __call__(self, *args: Any) -> Any:
        values = run_spans(self.dispatcher, int(self.size(*args)), args, self.grain)
        return self.combine(values) if self.combine is not None else None


def span_kernel(
    size: Callable[..., int], *, grain: int = GRAIN, combine: Callable[[list], Any] | None = None, **options: Any
) -> Callable[[Callable], SpanKernel]:
    """Decorator: compile ``f(lo, hi, *args)`` (numba ``njit`` with :data:`OPTIONS` and ``options``) as a
    :class:`SpanKernel` over ``size(*args)`` items. ``grain``: fewest items worth a thread of their own."""

    def wrap(py_func: Callable) -> SpanKernel:
        return SpanKernel(py_func, size, grain, combine, options)

    return wrap
