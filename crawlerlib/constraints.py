"""Allowed values declared as data (as scikit-learn's ``_parameter_constraints`` do).

A constraint checks one argument, ``constraint.check(name, value, context)``: it returns the value
as the code uses it, or raises ``ValueError`` naming the argument, its value and what is allowed
(through :mod:`crawlerlib._validate`, so every public function words it the same way).
``constraint.invalid(context)`` lists values it refuses (the contract tests draw from them), and
``constraint.describe()`` says in words what it accepts (the command line's help).

A bound of an :class:`Interval` may name another argument of the call instead of a number:
``Interval(int, 1, "budget")`` is an integer from 1 to the call's budget; a tuple of bounds means the
tightest of them. ``context`` maps those names to the call's (already checked) values.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from . import _validate

#: wrong types every constraint refuses
NOT_NUMBERS = (None, "1", [1], {}, object())
CLOSED = ("both", "left", "right", "neither")


def _resolve(bound, context, tightest):
    if bound is None or isinstance(bound, numbers.Real):
        return bound
    if isinstance(bound, str):
        return context[bound]
    return tightest(_resolve(b, context, tightest) for b in bound)


def references(bound) -> tuple:
    """The names of the other arguments a bound refers to."""
    if bound is None or isinstance(bound, numbers.Real):
        return ()
    if isinstance(bound, str):
        return (bound,)
    return tuple(name for b in bound for name in references(b))


def _show(bound, unbounded: str) -> str:
    if bound is None:
        return unbounded
    return str(bound) if isinstance(bound, (str, numbers.Real)) else f"min({', '.join(map(str, bound))})"


@dataclass(frozen=True)
class Interval:
    """A number of type ``kind`` (``int`` or ``float``) between ``low`` and ``high`` (``None``: unbounded).

    ``closed`` says which ends belong to it: ``"both"``, ``"left"``, ``"right"`` or ``"neither"``
    (integers are always closed). A float is finite; a bool is no number.
    """

    kind: type
    low: float | str | tuple | None = None
    high: float | str | tuple | None = None
    closed: str = "both"

    def __post_init__(self):
        if self.kind not in (int, float) or self.closed not in CLOSED:
            raise ValueError(f"Interval({self.kind!r}, closed={self.closed!r}) is invalid: expected int or float, "
                             f"closed one of {CLOSED}")

    @property
    def low_open(self) -> bool:
        return self.kind is float and self.closed in ("right", "neither")

    @property
    def high_open(self) -> bool:
        return self.kind is float and self.closed in ("left", "neither")

    def bounds(self, context=None) -> tuple:
        context = context or {}
        return _resolve(self.low, context, max), _resolve(self.high, context, min)

    def references(self) -> tuple:
        return references(self.low) + references(self.high)

    def check(self, name, value, context=None):
        low, high = self.bounds(context)
        if self.kind is int:
            return _validate.integer(name, value, low=low, high=high)
        return _validate.real(name, value, low=low, high=high, low_open=self.low_open, high_open=self.high_open)

    def invalid(self, context=None) -> list:
        low, high = self.bounds(context)
        out = [*NOT_NUMBERS, True, math.nan, math.inf, -math.inf]
        if self.kind is int:
            out += [(low or 0) + 0.5]
        if low is not None:
            out += [low - 1] + ([low] if self.low_open else [])
        if high is not None:
            out += [high + 1] + ([high] if self.high_open else [])
        return out

    def describe(self) -> str:
        lo_b, hi_b = ("(" if self.low_open else "["), (")" if self.high_open else "]")
        what = "an integer" if self.kind is int else "a number"
        if self.low is None and self.high is None:
            return what
        if self.high is None:
            return f"{what} {'>' if self.low_open else '≥'} {_show(self.low, '')}"
        if self.low is None:
            return f"{what} {'<' if self.high_open else '≤'} {_show(self.high, '')}"
        return f"{what} in {lo_b}{_show(self.low, '-inf')}, {_show(self.high, 'inf')}{hi_b}"


@dataclass(frozen=True)
class Options:
    """One of ``values`` (strings), compared exactly."""

    values: tuple

    def check(self, name, value, context=None):
        return _validate.choice(name, value, self.values)

    def invalid(self, context=None) -> list:
        return [None, 3, "", self.values[0].upper() + "?", " " + self.values[0]]

    def describe(self) -> str:
        return "one of " + ", ".join(self.values)

    def references(self) -> tuple:
        return ()


@dataclass(frozen=True)
class Flag:
    """True or False (0, 1, "yes" and None are refused: a typo cannot pass as a switch)."""

    def check(self, name, value, context=None):
        return _validate.flag(name, value)

    def invalid(self, context=None) -> list:
        return [None, "yes", 1, 0, 2.0, [True]]

    def describe(self) -> str:
        return "True or False"

    def references(self) -> tuple:
        return ()


@dataclass(frozen=True)
class Widths:
    """A tuple of hidden-layer widths, each an integer in [1, high] (no layer at all if ``empty``)."""

    high: int
    empty: bool = False

    def check(self, name, value, context=None):
        if self.empty and isinstance(value, (tuple, list)) and len(value) == 0:
            return ()
        return _validate.widths(name, value, high=self.high)

    def invalid(self, context=None) -> list:
        return [(0,), (-1,), ("a",), 4, None, (True,), (self.high + 1,), "64"] + ([] if self.empty else [()])

    def describe(self) -> str:
        return f"a tuple of layer widths in [1, {self.high}]"

    def references(self) -> tuple:
        return ()


@dataclass(frozen=True)
class Optional:
    """``None`` (a default the function computes), or a value ``inner`` accepts."""

    inner: object

    def check(self, name, value, context=None):
        return None if value is None else self.inner.check(name, value, context)

    def invalid(self, context=None) -> list:
        return [v for v in self.inner.invalid(context) if v is not None]

    def describe(self) -> str:
        return f"None or {self.inner.describe()}"

    def references(self) -> tuple:
        return self.inner.references()


@dataclass(frozen=True)
class FloatType:
    """A floating-point precision among ``types`` (np.float32, np.float64), returned as the NumPy type."""

    types: tuple = (np.float32, np.float64)

    def check(self, name, value, context=None):
        try:
            precision = np.dtype(value) if not isinstance(value, (bool, int, float)) and value is not None else None
        except TypeError:
            precision = None
        if precision is None or precision.type not in self.types:
            names = " or ".join(f"np.{t.__name__}" for t in self.types)
            raise ValueError(f"{name}={value!r} is invalid: expected {names}")
        return precision.type

    def invalid(self, context=None) -> list:
        return [np.int32, "abc", None, 3, object, "float16", [np.float32]]

    def describe(self) -> str:
        return " or ".join(f"np.{t.__name__}" for t in self.types)

    def references(self) -> tuple:
        return ()
