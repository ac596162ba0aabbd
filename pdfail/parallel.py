"""Compiled loops that compile their parallel form only when a run uses it: a *span kernel* is a numba function
``f(lo, hi, *args)`` whose loop is ``for t in nb.prange(lo, hi)``; calling it with the loop's arguments runs
``[0, n)``, ``n = size(*args)``.

It is compiled twice from the same source, each form on first use: serially (``prange`` is ``range``), for a
process on one numba thread and for loops shorter than ``2 * grain`` items; and with ``parallel=True`` for the
rest. A numba parallel kernel compiled about twice as long as the same loop serially, plus about a second of
parallel lowering even for a one-line body (docs/performance.md, Cold start), and on one thread it only adds
the thread pool's overhead; so a study worker, a run on a busy machine (one free core) or the test suite on
one thread compiles and runs only the serial forms. (Splitting the loop into spans on Python threads instead
was measured and not kept: handing spans to threads every step cost about 40 % of the bench's two-thread
throughput on the 2-core VM.)

The thread count is numba's (:func:`numba.get_num_threads` of the calling thread), so ``pdfail run --threads``,
``pdfail.run(threads=...)``, ``NUMBA_NUM_THREADS`` and a Dask worker's task threads (:mod:`pdfail.study.runner`)
set it as before. Each output element must be written by one item only, as for any prange loop; a reduction
(``count += 1``) is returned as numba's prange reduction.

Plugin authors use it like ``numba.njit``::

    @span_kernel(lambda stretch, *_: len(stretch), fastmath=True)
    def mark(lo, hi, stretch, s0, mask):
        for k in nb.prange(lo, hi):
            mask[k] = stretch[k] > s0
"""

from __future__ import annotations

import functools
import types
from collections.abc import Callable
from typing import Any

import numba as nb

#: Items below which a loop over nodes or bonds is not worth a second thread (a node's row is ~10-100 bonds).
GRAIN = 2048
#: The same for loops of a few flops per item (a Verlet half step, a flag per bond).
CHEAP = 1 << 15
#: Multiplies every kernel's grain; 0 makes every loop take the parallel form on more than one thread (tests).
grain_scale = 1.0
#: Options every span kernel gets (``options`` of :func:`span_kernel` add to or override them). numba's error
#: model "numpy" (a division by zero gives inf or nan, as numpy does) is what the parallel form uses anyway;
#: with the default "python" model the division checks kept LLVM from vectorising the serial form.
OPTIONS: dict[str, Any] = {"cache": True, "nogil": True, "error_model": "numpy"}


def parallel_form(n: int, threads: int, grain: int) -> bool:
    """Whether a loop of ``n`` items takes the parallel form on ``threads`` numba threads: two or more threads and
    at least ``2 grain`` items (times :data:`grain_scale`)."""
    return threads > 1 and n >= 2 * max(1, int(grain * grain_scale))


def _renamed(py_func: Callable, suffix: str) -> Callable:
    """A copy of ``py_func`` under another qualified name, so that numba caches its compilations in files of their
    own (numba's cache index is keyed by the function's name and signature, not by the compile flags)."""
    copy = types.FunctionType(
        py_func.__code__, py_func.__globals__, py_func.__name__, py_func.__defaults__, py_func.__closure__
    )
    copy.__qualname__ = py_func.__qualname__ + suffix
    copy.__module__ = py_func.__module__
    copy.__doc__ = py_func.__doc__
    return copy


class SpanKernel:
    """A span kernel: ``serial`` (numba dispatcher) and, compiled on first use, ``parallel``; called with the
    loop's arguments only, it runs ``[0, size(*args))`` with the form :func:`parallel_form` picks."""

    def __init__(self, py_func: Callable, size: Callable[..., int], grain: int, options: dict[str, Any]):
        self.options = {**OPTIONS, **options}
        self.serial = nb.njit(**self.options)(py_func)
        self._parallel: Any = None
        self.py_func = py_func
        self.size = size
        self.grain = grain
        functools.update_wrapper(self, py_func)

    @property
    def parallel(self) -> Any:
        """The ``parallel=True`` dispatcher (created on first use; compiled on its first call)."""
        if self._parallel is None:
            self._parallel = nb.njit(**{**self.options, "parallel": True})(_renamed(self.py_func, "__parallel"))
        return self._parallel

    def __call__(self, *args: Any) -> Any:
        n = int(self.size(*args))
        form = self.parallel if parallel_form(n, int(nb.get_num_threads()), self.grain) else self.serial
        return form(0, n, *args)


def span_kernel(size: Callable[..., int], *, grain: int = GRAIN, **options: Any) -> Callable[[Callable], SpanKernel]:
    """Decorator: ``f(lo, hi, *args)`` with a ``nb.prange(lo, hi)`` loop as a :class:`SpanKernel` over
    ``size(*args)`` items (numba ``njit`` with :data:`OPTIONS` and ``options``). ``grain``: the fewest items
    worth the parallel form is twice this."""

    def wrap(py_func: Callable) -> SpanKernel:
        return SpanKernel(py_func, size, grain, options)

    return wrap
