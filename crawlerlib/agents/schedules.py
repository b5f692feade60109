"""Schedules for ε, τ and α: one abstraction, evaluated inside the jitted loops.

A schedule goes from ``start`` to ``end`` over ``length`` steps and stays at ``end`` afterwards:

* ``linear``:       v(t) = start + (end − start) · min(t / length, 1)
* ``exponential``:  v(t) = start · (end / start) ^ min(t / length, 1)   (geometric interpolation)
* ``constant``:     v(t) = start

Inside numba a schedule travels as a small float array ``[kind, start, end, length]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._numba import jit, jit_inline
from ..elementary import power

KINDS = {"constant": 0, "linear": 1, "exponential": 2}


@dataclass(frozen=True)
class Schedule:
    """A value that changes with the step count ``t`` (see the module docstring)."""

    kind: str
    start: float
    end: float
    length: int = 1

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"kind={self.kind!r} is invalid: expected one of {sorted(KINDS)}")
        object.__setattr__(self, "start", _validate.real("start", self.start))
        object.__setattr__(self, "end", _validate.real("end", self.end))
        object.__setattr__(self, "length", _validate.positive_int("length", self.length))
        if self.kind == "exponential" and (self.start <= 0 or self.end <= 0):
            raise ValueError(
                f"start={self.start!r}, end={self.end!r} are invalid for an exponential schedule: both must be > 0"
            )

    def as_array(self) -> np.ndarray:
        """The ``[kind, start, end, length]`` encoding read by :func:`schedule_value`."""
        return np.array([KINDS[self.kind], self.start, self.end, self.length], dtype=np.float64)

    def __call__(self, t):
        """Value at step(s) ``t``: a step count ≥ 0, or an array of them (whole numbers: 2.5 is no step)."""
        t = _steps(t)
        out = _schedule_values(self.as_array(), t.ravel()).reshape(t.shape)
        return out[()] if out.ndim == 0 else out

    def check_range(self, name: str, low: float, high: float, *, low_open=False) -> Schedule:
        """Raise ``ValueError`` unless both ends lie in [low, high] (or (low, high])."""
        for end_name, v in (("start", self.start), ("end", self.end)):
            if v > high or v < low or (low_open and v == low):
                lb = "(" if low_open else "["
                raise ValueError(f"{name} {end_name}={v!r} is invalid: expected a value in {lb}{low}, {high}]")
        return self


def _steps(t) -> np.ndarray:
    """``t`` as an int64 array of step counts ≥ 0, refusing bools, fractions and negative steps."""
    if t is None or isinstance(t, (str, bytes, dict)):
        raise ValueError(f"t={t!r} is invalid: expected a step count >= 0 or an array of them")
    try:
        arr = np.asarray(t)
    except (TypeError, ValueError):
        raise ValueError(f"t={t!r} is invalid: expected a step count >= 0 or an array of them") from None
    if arr.dtype == np.bool_ or not (np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)):
        raise ValueError(f"t of dtype {arr.dtype} is invalid: expected step counts (integers >= 0)")
    if arr.size and (not np.isfinite(arr).all() or (arr < 0).any() or (arr != np.floor(arr)).any() or arr.max() >= 2**63):
        raise ValueError(f"t={t!r} is invalid: expected step counts, whole numbers >= 0" if arr.size < 10 else
                         "t is invalid: expected step counts, whole numbers >= 0 (found a negative, fractional or "
                         "non-finite value)")
    return arr.astype(np.int64)


def linear(start: float, end: float, length: int) -> Schedule:
    """Linear interpolation from ``start`` to ``end`` over ``length`` steps, then constant."""
    return Schedule("linear", start, end, length)


def exponential(start: float, end: float, length: int) -> Schedule:
    """Geometric interpolation from ``start`` to ``end`` over ``length`` steps, then constant."""
    return Schedule("exponential", start, end, length)


def constant(value: float) -> Schedule:
    """The same value at every step."""
    return Schedule("constant", value, value, 1)


def make(value, name: str, **bounds) -> Schedule:
    """A number becomes a constant schedule; a Schedule passes through; anything else is an error.

    ``bounds`` (``low``, ``high``, ``low_open``, ``high_open``) are the range a number must lie in, named in
    the error; a Schedule's ends are checked by the caller (:meth:`Schedule.check_range`).
    """
    if isinstance(value, Schedule):
        return value
    return constant(_validate.real(name, value, **bounds))


@jit_inline
def schedule_value(params, t):
    """Value of the encoded schedule ``params`` at step ``t``."""
    kind, start, end, length = params[0], params[1], params[2], params[3]
    if kind == 0:
        return start
    progress = min(t / length, 1.0)
    if kind == 1:
        return start + (end - start) * progress
    return start * power(end / start, progress)  # the course's own power: the same bits on every CPU


@jit
def _schedule_values(params, steps):
    """:func:`schedule_value` at every step of ``steps``, the same arithmetic in one loop."""
    out = np.empty(steps.shape[0])
    for i in range(steps.shape[0]):
        out[i] = schedule_value(params, steps[i])
    return out
