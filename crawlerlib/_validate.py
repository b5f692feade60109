"""Argument checks shared by the public API.

Every public function validates its inputs with these helpers, so a bad argument always
raises ``ValueError`` naming the argument, the value it got, and what is allowed.
"""

from __future__ import annotations

import math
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
    allowed = "a finite number"
    if low is not None or high is not None:
        allowed += f" in {lo_b}{'-inf' if low is None else low}, {'inf' if high is None else high}{hi_b}"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        _fail(name, value, allowed)
    try:
        as_float = float(value)  # a Fraction or a huge int too (np.isfinite takes neither)
    except (OverflowError, ValueError):
        _fail(name, value, allowed)
    if not math.isfinite(as_float):
        _fail(name, value, allowed)
    value = as_float
    if low is not None and (value < low or (low_open and value == low)):
        _fail(name, value, allowed)
    if high is not None and (value > high or (high_open and value == high)):
        _fail(name, value, allowed)
    return value


def flag(name: str, value) -> bool:
    """A true bool (or numpy bool): 0, 1, "yes" and None are refused, so a typo cannot pass as a switch."""
    if not isinstance(value, (bool, np.bool_)):
        _fail(name, value, "True or False")
    return bool(value)


def choice(name: str, value, options) -> str:
    """One of ``options`` (strings), compared exactly."""
    if not isinstance(value, str) or value not in options:
        _fail(name, value, f"one of {sorted(options)}")
    return value


def alpha(value, name: str = "alpha") -> float:
    return real(name, value, low=0.0, high=1.0, low_open=True)


def gamma(value, name: str = "gamma") -> float:
    return real(name, value, low=0.0, high=1.0, high_open=True)


def positive_int(name: str, value) -> int:
    return integer(name, value, low=1)


#: the most runs one call may train (each run is a seed)
MAX_SEEDS = 100_000
#: the largest seed (a kernel's seeds are int64)
MAX_SEED = 2**63 - 1


def seeds(value) -> np.ndarray:
    """Turn ``seeds`` (an int count is *not* accepted; pass ``range(n)``) into an int64 array."""
    allowed = "an iterable of distinct non-negative integer seeds, e.g. range(5) (True and False are not seeds)"
    if isinstance(value, (numbers.Number, str, bytes, dict)) or value is None:
        _fail("seeds", value, allowed)
    if hasattr(value, "__len__"):
        try:
            count = len(value)
        except OverflowError:  # a range longer than the machine's index type
            count = MAX_SEEDS + 1
        if count > MAX_SEEDS:
            _fail("seeds", f"<{value!r}: more than {MAX_SEEDS:,} seeds>", f"at most {MAX_SEEDS:,} seeds in one call")
    try:
        items = list(value)
    except TypeError:
        _fail("seeds", value, allowed)
    if not items:
        _fail("seeds", value, "at least one seed")
    if any(isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Integral) or x < 0 or x > MAX_SEED for x in items):
        _fail("seeds", items, allowed)
    arr = np.array([int(x) for x in items], dtype=np.int64)
    if len(np.unique(arr)) != len(arr):
        _fail("seeds", items, "distinct seeds (a repeated seed repeats the same run)")
    return arr


def generator(name: str, value):
    """A NumPy generator (``numpy.random.default_rng(seed)``, or a legacy ``RandomState``) to draw from."""
    if not isinstance(value, (np.random.Generator, np.random.RandomState)):
        _fail(name, _short(value), "a numpy.random.Generator, e.g. numpy.random.default_rng(0)")
    return value


def widths(name: str, value, *, high: int) -> tuple:
    """A tuple of hidden-layer widths, each an integer in [1, high]; a bare number is refused."""
    if isinstance(value, (numbers.Number, str, bytes, dict)) or value is None:
        _fail(name, value, "a tuple of layer widths, e.g. (64, 64)")
    try:
        items = tuple(value)
    except TypeError:
        _fail(name, value, "a tuple of layer widths, e.g. (64, 64)")
    if not items:
        _fail(name, value, "at least one layer width")
    return tuple(integer(name, h, low=1, high=high) for h in items)


def action(value, n_actions: int = 4, name: str = "action") -> int:
    return integer(name, value, low=0, high=n_actions - 1)


def state(value, n_states: int, name: str = "state") -> int:
    return integer(name, value, low=0, high=n_states - 1)


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def float_array(name: str, value, *, ndim=None, shape=None, finite: bool = True, min_size: int = 0) -> np.ndarray:
    """``value`` as a float64 array, checking its number of dimensions, shape and finiteness.

    ``ndim`` may be an int or a tuple of allowed ints; ``shape`` a tuple (``None`` entries match any size).
    """
    if value is None or isinstance(value, (str, bytes, dict)):
        _fail(name, _short(value), "an array of numbers")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        _fail(name, _short(value), "an array of numbers (of one shape: no ragged rows)")
    allowed_ndim = None if ndim is None else tuple(np.atleast_1d(ndim))
    if allowed_ndim is not None and arr.ndim not in allowed_ndim:
        raise ValueError(f"{name} of shape {arr.shape} is invalid: expected {' or '.join(f'{d}-D' for d in allowed_ndim)}")
    if shape is not None and (arr.ndim != len(shape) or any(w is not None and w != d for w, d in zip(shape, arr.shape))):
        want = "(" + ", ".join("any" if w is None else str(w) for w in shape) + ")"
        raise ValueError(f"{name} of shape {arr.shape} is invalid: expected shape {want}")
    if arr.size < min_size:
        raise ValueError(f"{name} of shape {arr.shape} is invalid: expected at least {min_size} values")
    if finite and not np.isfinite(arr).all():
        raise ValueError(f"{name} is invalid: every value must be a finite number (found NaN or infinity)")
    return arr


def int_array(name: str, value, *, low: int | None = None, high: int | None = None, ndim: int = 1) -> np.ndarray:
    """``value`` as an int64 array of whole numbers in [low, high] (bools and fractions refused)."""
    if value is None or isinstance(value, (str, bytes, dict)):
        _fail(name, _short(value), "an array of integers")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        _fail(name, _short(value), "an array of integers")
    if arr.dtype == np.bool_ or not np.issubdtype(arr.dtype, np.integer):
        _fail(name, _short(value), "an array of integers")
    if arr.ndim != ndim:
        raise ValueError(f"{name} of shape {arr.shape} is invalid: expected {ndim}-D")
    if arr.size and ((low is not None and arr.min() < low) or (high is not None and arr.max() > high)):
        _fail(name, _short(value), "integers" + _range_text(low, high))
    return arr.astype(np.int64)


#: the most memory one call may ask for before it is refused (a ValueError naming the argument),
#: well under what the course's machines hold (24 GiB)
MAX_BYTES = 8 * 2**30


def memory(n_bytes: float, what: str) -> None:
    """Refuse, before allocating, arrays that would not fit: ``what`` names the arguments to blame."""
    if n_bytes > MAX_BYTES:
        raise ValueError(f"{what} is invalid: it needs about {n_bytes / 2**30:.1f} GiB of memory "
                         f"(at most {MAX_BYTES / 2**30:.0f} GiB is allowed)")
