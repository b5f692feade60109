"""Argument checks shared by the public API.

Every public function validates its inputs with these helpers, so a bad argument always
raises ``ValueError`` naming the argument, the value it got, and what is allowed.
"""

from __future__ import annotations

import numbers

import numpy as np


def _fail(name: str, value, allowed: str):
    raise ValueError(f"{name}={value!r} is invalid: expected {allowed}")


def integer(name: str, value, *, low: int | None = None, high: int | None = None) -> int:
    """Return ``value`` as an int, checking ``low <= value <= high`` (either bound optional)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        _fail(name, value, "an integer" + _range_text(low, high))
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        _fail(name, value, "an integer" + _range_text(low, high))
    return value


def _range_text(low, high) -> str:
    if low is not None and high is not None:
        return f" in [{low}, {high}]"
    if low is not None:
        return f" >= {low}"
    if high is not None:
        return f" <= {high}"
    return ""


def real(name: str, value, *, low=None, high=None, low_open=False, high_open=False) -> float:
    """Return ``value`` as a finite float inside the given (half-)open or closed interval."""
    lo_b, hi_b = ("(" if low_open else "["), (")" if high_open else "]")
    allowed = f"a finite number in {lo_b}{'-inf' if low is None else low}, {'inf' if high is None else high}{hi_b}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not np.isfinite(value):
        _fail(name, value, allowed)
    value = float(value)
    if low is not None and (value < low or (low_open and value == low)):
        _fail(name, value, allowed)
    if high is not None and (value > high or (high_open and value == high)):
        _fail(name, value, allowed)
    return value


def alpha(value, name: str = "alpha") -> float:
    return real(name, value, low=0.0, high=1.0, low_open=True)


def gamma(value, name: str = "gamma") -> float:
    return real(name, value, low=0.0, high=1.0, high_open=True)


def positive_int(name: str, value) -> int:
    return integer(name, value, low=1)


def seeds(value) -> np.ndarray:
    """Turn ``seeds`` (an int count is *not* accepted; pass ``range(n)``) into an int64 array."""
    if isinstance(value, numbers.Integral) and not isinstance(value, bool):
        _fail("seeds", value, "an iterable of non-negative integer seeds, e.g. range(5)")
    try:
        arr = np.asarray(list(value))
    except TypeError:
        _fail("seeds", value, "an iterable of non-negative integer seeds, e.g. range(5)")
    if arr.size == 0:
        _fail("seeds", list(value) if not isinstance(value, range) else value, "at least one seed")
    if arr.ndim != 1 or not np.issubdtype(arr.dtype, np.integer) or (arr < 0).any():
        _fail("seeds", value, "a flat iterable of non-negative integers")
    if len(np.unique(arr)) != len(arr):
        _fail("seeds", value, "distinct seeds (a repeated seed repeats the same run)")
    return arr.astype(np.int64)


def action(value, n_actions: int = 4, name: str = "action") -> int:
    return integer(name, value, low=0, high=n_actions - 1)


def state(value, n_states: int, name: str = "state") -> int:
    return integer(name, value, low=0, high=n_states - 1)
