"""Span kernels (pdfail.parallel): the serial form for one thread and short loops, the parallel form (compiled
only when first used, cached under a name of its own) otherwise, and both give the same result."""
import threading

import numba
import numpy as np
import pytest

from pdfail.parallel import parallel_form, span_kernel

TWO = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs numba's pool of 2 threads")


def _square_kernel():
    @span_kernel(lambda x, out: len(x), grain=100, cache=False)
    def square(lo, hi, x, out):
        for i in numba.prange(lo, hi):
            out[i] = x[i] * x[i]

    return square


@span_kernel(lambda x: len(x), grain=100, cache=False)
def _count_positive(lo, hi, x):
    count = 0
    for i in numba.prange(lo, hi):
        if x[i] > 0.0:
            count += 1
    return count


@pytest.fixture
def threads():
    before = numba.get_num_threads()
    yield numba.set_num_threads
    numba.set_num_threads(before)


def test_the_parallel_form_needs_two_threads_and_two_grains():
    assert not parallel_form(10_000, 1, 100)
    assert not parallel_form(199, 2, 100)
    assert parallel_form(200, 2, 100)


def test_one_thread_never_compiles_the_parallel_form(threads):
    threads(1)
    square = _square_kernel()
    x = np.arange(1000.0)
    out = np.zeros_like(x)
    square(x, out)
    assert np.array_equal(out, x * x) and square._parallel is None


@TWO
def test_two_threads_take_the_parallel_form_and_give_the_serial_result(threads):
    threads(2)
    square = _square_kernel()
    x = np.random.default_rng(1).standard_normal(5000)
    out = np.zeros_like(x)
    square(x, out)
    assert square._parallel is not None and len(square.parallel.signatures) == 1
    assert np.array_equal(out, x * x)
    assert square.parallel.py_func.__qualname__.endswith("__parallel")  # cached in files of its own
    assert _count_positive(x) == _count_positive.serial(0, len(x), x) == int((x > 0).sum())


@TWO
def test_short_loops_stay_serial_on_two_threads(threads):
    threads(2)
    square = _square_kernel()
    x = np.arange(150.0)
    square(x, np.zeros_like(x))
    assert square._parallel is None


@TWO
def test_the_thread_count_is_the_calling_threads_own(threads):
    """A Dask task thread sets its own numba threads (study.runner); the form follows the caller's count."""
    threads(2)
    square = _square_kernel()
    x = np.arange(5000.0)

    def task():
        numba.set_num_threads(1)
        square(x, np.zeros_like(x))

    t = threading.Thread(target=task)
    t.start()
    t.join()
    assert square._parallel is None and numba.get_num_threads() == 2
