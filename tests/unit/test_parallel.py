"""Span kernels (pdfail.parallel): the loop is split into contiguous spans, one per thread, every span has run
when a call returns (also when one raises), and splitting changes no result."""
import threading

import numba
import numpy as np
import pytest

from pdfail import parallel
from pdfail.parallel import span_kernel, spans

TWO = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs numba's pool of 2 threads")


@span_kernel(lambda x, out, _: len(x), grain=1)
def _square(lo, hi, x, out, _):
    for i in range(lo, hi):
        out[i] = x[i] * x[i]


@span_kernel(lambda x: len(x), grain=1, combine=sum)
def _total(lo, hi, x):
    acc = 0.0
    for i in range(lo, hi):
        acc += x[i]
    return acc


@span_kernel(lambda x: len(x), grain=1)
def _fails_past_half(lo, hi, x):
    if lo > 0:
        raise ValueError("second span")
    for i in range(lo, hi):
        x[i] = 1.0


def test_spans_are_contiguous_cover_the_loop_and_respect_the_grain():
    assert spans(10, 3, 1) == [0, 3, 6, 10]
    assert spans(10, 3, 4) == [0, 5, 10]  # room for two spans of at least 4, not three
    assert spans(8, 2, 4) == [0, 4, 8]
    assert spans(7, 2, 4) == [0, 7]
    assert spans(0, 2, 1) == [0, 0]
    assert spans(5, 8, 1) == [0, 1, 2, 3, 4, 5]


@TWO
def test_a_kernel_runs_on_every_thread_and_gives_the_serial_result():
    x = np.arange(10_000, dtype=float)
    out = np.zeros_like(x)
    numba.set_num_threads(2)
    _square(x, out, 0)
    assert np.array_equal(out, x * x)
    assert _total(x) == pytest.approx(x.sum(), rel=1e-15)


@TWO
def test_a_span_that_raises_is_reported_after_every_span_has_finished():
    numba.set_num_threads(2)
    x = np.zeros(1000)
    with pytest.raises(ValueError, match="second span"):
        _fails_past_half(x)
    assert (x[:500] == 1.0).all()  # the calling thread's span ran to its end


@TWO
def test_the_thread_count_is_the_calling_threads_own():
    """A Dask task thread sets its own numba threads (study.runner); the spans follow the caller's count."""
    numba.set_num_threads(2)
    seen = {}

    def task():
        numba.set_num_threads(1)
        seen["task"] = len(spans(100, numba.get_num_threads(), 1)) - 1

    t = threading.Thread(target=task)
    t.start()
    t.join()
    assert seen["task"] == 1 and numba.get_num_threads() == 2


def test_grain_scale_zero_splits_small_loops(monkeypatch):
    monkeypatch.setattr(parallel, "grain_scale", 0.0)
    assert spans(3, 2, 2048) == [0, 1, 3]
