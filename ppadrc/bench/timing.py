"""Wall-clock timing with ``time.perf_counter`` (median and interquartile range).

Timing is measurement, never a test condition: nothing in the suite asserts on these numbers.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np


def timed(fn: Callable[[], Any]) -> tuple[Any, float]:
    """(fn(), elapsed seconds) of one call."""
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def summarize_times(times: list[float]) -> dict[str, Any]:
    """Median, quartiles and IQR (numpy's linear interpolation) of per-call times in seconds."""
    if not times:
        return {"n": 0, "median_s": None, "q1_s": None, "q3_s": None, "iqr_s": None}
    t = np.asarray(times, dtype=np.float64)
    q1, med, q3 = (float(v) for v in np.percentile(t, [25, 50, 75]))
    return {
        "n": int(t.size),
        "median_s": med,
        "q1_s": q1,
        "q3_s": q3,
        "iqr_s": q3 - q1,
        "min_s": float(t.min()),
        "max_s": float(t.max()),
    }


class CallTimeout(BaseException):
    """A timed call ran past its limit (BaseException: library ``except Exception`` handlers
    must not swallow it)."""


@contextmanager
def time_limit(seconds: float | None) -> Iterator[None]:
    """Raise :class:`CallTimeout` in the block after ``seconds`` (SIGALRM; a no-op outside the
    main thread or where SIGALRM does not exist). Compiled code (numba, HiGHS) is interrupted
    when it next returns to the interpreter."""
    usable = (
        seconds is not None
        and hasattr(signal, "setitimer")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def _raise(signum, frame):
        raise CallTimeout(f"call exceeded {seconds} s")

    old = signal.signal(signal.SIGALRM, _raise)
    signal.setitimer(signal.ITIMER_REAL, float(seconds))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def timed_limited(fn: Callable[[], Any], seconds: float | None) -> tuple[Any, float]:
    """:func:`timed` under :func:`time_limit`; CallTimeout propagates."""
    with time_limit(seconds):
        return timed(fn)
