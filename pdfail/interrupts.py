"""Stop signals as an exception at safe points: SIGINT, SIGTERM and SIGHUP raise :class:`pdfail.errors.Interrupted`
in the main thread, so a terminated ``pdfail run`` or ``pdfail study`` cleans up the way Ctrl-C does (manifest
``interrupted``, summary written, workers stopped) and exits with code 130.

:func:`stop_on_signals` installs the handlers (the CLI does, around each command; a library caller keeps its own).
After the first signal, later ones are ignored so that the clean-up runs to its end (it is bounded: workers get a
grace period, then SIGKILL). :func:`deferred` holds a signal back while a block that must not be cut (the final
manifest write) runs, and raises it when the block ends.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from .errors import Interrupted

STOP_SIGNALS = ("SIGINT", "SIGTERM", "SIGHUP")


class _State:
    installed = False
    fired = False  # a signal was raised already: ignore the next ones while the clean-up runs
    deferring = 0
    pending: int | None = None


_state = _State()


def _handler(signum: int, frame: Any) -> None:
    if _state.fired:
        return
    if _state.deferring:
        _state.pending = signum
        return
    _state.fired = True
    raise Interrupted(signum)


@contextmanager
def stop_on_signals() -> Iterator[None]:
    """Raise Interrupted on SIGINT, SIGTERM and SIGHUP inside the block (main thread only; a signal that this
    process ignores, e.g. SIGHUP under nohup, stays ignored). The previous handlers come back afterwards."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old: dict[int, Any] = {}
    for name in STOP_SIGNALS:
        signum = getattr(signal, name, None)
        if signum is None or signal.getsignal(signum) == signal.SIG_IGN:
            continue
        old[signum] = signal.signal(signum, _handler)
    _state.installed, _state.fired, _state.pending = True, False, None
    try:
        yield
    finally:
        for signum, handler in old.items():
            signal.signal(signum, handler)
        _state.installed = False


@contextmanager
def deferred() -> Iterator[None]:
    """Hold a stop signal back until the block has finished, then raise it (a no-op without
    :func:`stop_on_signals`)."""
    _state.deferring += 1
    try:
        yield
    finally:
        _state.deferring -= 1
        if not _state.deferring and _state.pending is not None:
            signum, _state.pending = _state.pending, None
            _state.fired = True
            raise Interrupted(signum)
