"""The verdict rule: a claim's measurable parts, each with its band, and the verdict they give.

A notebook measures each part of a claim, with its uncertainty (a bootstrap interval over
seeds, or an exact number), and states the *band* of values that agree with the claim: "within
±20 % of the reported 0.38", "at most 0", "at least 0.9 · v*". The verdict then follows from one
rule, the same for every row of the course (:data:`RULE` states it, :data:`VERDICTS` defines each
verdict).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ... import _validate
from ...stats import measurement
from ..acts import ACT_NUMBERS

HOLDS = "holds"
PARTLY = "partly holds"
FAILS = "does not hold"
INCONCLUSIVE = "inconclusive"
BY_CONSTRUCTION = "by construction"
SETTLED = "settled in act "

#: the vocabulary, each verdict with its definition (shown on the site's claims page)
VERDICTS = {
    HOLDS: "the measurement's whole uncertainty interval lies inside the row's tolerance band, clear of its "
           "edges by a quarter of the interval's width, so the study's number (or its conclusion) is reproduced",
    PARTLY: "the claim has parts; at least one holds and at least one does not, and the note names them",
    FAILS: "the whole interval lies outside the band, clear of it by a quarter width: the number is not "
           "reproduced, or the course's evidence refutes the conclusion",
    INCONCLUSIVE: "the interval reaches both inside and outside the band, or lies within a quarter width of its "
                  "edge: the data cannot decide, and the row says what would",
    BY_CONSTRUCTION: "true by definition of the model (a count, the determinism of a deterministic "
                     "table); shown for completeness, not counted as evidence",
    SETTLED + "N": "a claim this act cannot test yet; the act named settles it",
}

#: how far, in widths of its own interval, a part's interval must clear the nearest edge of its band for the
#: part to decide: a quarter width. An interval that lies inside the band (or outside it) by less is too close
#: to call: the seeds that drew it could as well have drawn an interval across the edge (moving a 90 % bootstrap
#: interval by a quarter of its width is well within what another set of seeds does; measured on the course's
#: rows, the audit of issue 27 found verdicts a quarter-width shift flips, and verdicts a new seed set flipped).
MARGIN = 0.25

#: a number of samples no course could draw: :meth:`Part.samples_to_decide` says None beyond it
BEYOND_ANY_BUDGET = 10**12

#: how the verdicts of a claim's parts combine into the claim's (what :func:`combine` computes)
RULE = ("A part holds if its whole interval lies inside its band, and does not hold if its whole interval lies "
        f"outside, in each case by at least {MARGIN:g} of the interval's width from the band's nearest edge; otherwise "
        "it is inconclusive. A claim of several parts holds if every part holds, partly holds if some hold and some "
        "do not (its note names which), does not hold if none holds and one fails, and is inconclusive otherwise.")


def within(measured: float, reported: float, rel: float) -> bool:
    """Whether ``measured`` is within a relative tolerance ``rel`` of ``reported`` (for prose, not verdicts)."""
    return math.isclose(measured, reported, rel_tol=rel)


def settled_in(act: int) -> str:
    """The verdict ``settled in act N``."""
    return SETTLED + str(_validate.integer("act", act, low=ACT_NUMBERS[0], high=ACT_NUMBERS[-1]))


def is_verdict(text: str) -> bool:
    return text in VERDICTS or (isinstance(text, str) and text.startswith(SETTLED) and text[len(SETTLED):].isdigit())


def is_decided(verdict: str) -> bool:
    """Whether a verdict was computed from a measurement (not ``by construction``, not ``settled in act N``)."""
    return verdict != BY_CONSTRUCTION and not verdict.startswith(SETTLED)


@dataclass(frozen=True)
class Part:
    """One measurable part of a claim: an estimate, its interval, and the band that agrees with the claim."""

    label: str
    estimate: float
    low: float
    high: float
    band_low: float
    band_high: float
    criterion: str

    @property
    def edges(self) -> list:
        """The band's finite edges."""
        return [e for e in (self.band_low, self.band_high) if math.isfinite(e)]

    @property
    def nearest_edge(self) -> float | None:
        """The finite band edge nearest the estimate (None for a band with none): what a settle text names."""
        return min(self.edges, key=lambda e: abs(self.estimate - e), default=None)

    @property
    def margin(self) -> float:
        """How far the interval lies from the band's nearest finite edge, in widths of the interval: positive when
        it lies wholly on one side of every edge (inside the band or outside it), negative when it straddles one.
        An exact number (no interval) is decided wherever it lies: ∞, as is a band with no finite edge."""
        edges = self.edges
        width = self.high - self.low
        if not edges or width == 0:
            return math.inf
        return min(max(self.low - e, e - self.high) for e in edges) / width

    @property
    def verdict(self) -> str:
        inside = self.band_low <= self.low and self.high <= self.band_high
        outside = self.high < self.band_low or self.low > self.band_high
        if (inside or outside) and self.margin >= MARGIN:
            return HOLDS if inside else FAILS
        return INCONCLUSIVE

    @property
    def too_close(self) -> bool:
        """Whether the interval lies on one side of the band's edges but within :data:`MARGIN` of one."""
        inside = self.band_low <= self.low and self.high <= self.band_high
        outside = self.high < self.band_low or self.low > self.band_high
        return (inside or outside) and self.margin < MARGIN

    def samples_to_decide(self, n: int) -> int | None:
        """About how many samples (seeds, runs) in place of ``n`` would let this part decide, if its estimate stayed
        where it is and its interval narrowed as 1/√n, keeping its shape: ``n`` itself when it decides already,
        None when the estimate lies on an edge (no number of samples then decides) or so near one that it would take
        more than :data:`BEYOND_ANY_BUDGET`. For a settle text's "what it
        would take"; an estimate moves with more samples, so it is a guide, not a promise."""
        n = _validate.integer("n", n, low=1)
        if self.margin >= MARGIN:
            return n
        width = self.high - self.low
        needed = []
        for edge in self.edges:
            distance = abs(self.estimate - edge)
            if distance == 0:
                return None
            # the share of the interval on the edge's side of the estimate keeps its size relative to the width
            facing = (self.estimate - self.low if edge < self.estimate else self.high - self.estimate) / width
            needed.append(distance / (facing + MARGIN))  # the widest interval that clears this edge by MARGIN
        narrowing = width / min(needed)  # how many times narrower the interval must be
        if narrowing > math.sqrt(BEYOND_ANY_BUDGET / n):
            return None
        return max(n, math.ceil(n * narrowing**2))

    def measured(self) -> str:
        """The estimate, with its interval unless it is exact."""
        return f"{fmt(self.estimate)}" + ("" if self.low == self.high else f" [{fmt(self.low)}, {fmt(self.high)}]")

    def margin_text(self) -> str:
        """The margin as the tables print it: widths of the interval, or 'exact'."""
        if self.low == self.high:
            return "exact"
        return "∞" if self.margin == math.inf else f"{self.margin:.2f} w"

    def describe(self) -> str:
        close = f" (within {MARGIN:g} of an edge: too close to call)" if self.too_close else ""
        return f"{self.label}: {self.measured()}, needs {self.criterion}, margin {self.margin_text()} → {self.verdict}{close}"


def fmt(x: float) -> str:
    """A number as the claim tables print it."""
    if x == math.inf or x == -math.inf:
        return "∞" if x > 0 else "−∞"
    if x != 0 and (abs(x) >= 1e4 or abs(x) < 1e-3):
        return f"{x:,.0f}" if abs(x) >= 1e4 else f"{x:.2e}"
    return f"{x:.3g}"


def _bound(name: str, value) -> float:
    """A band edge: any real number, ±inf allowed, NaN refused."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name}={value!r} is invalid: expected a real number (±inf allowed)")
    try:
        value = float(value)
    except OverflowError:  # an int beyond any float
        raise ValueError(f"{name}={value!r} is invalid: expected a real number (±inf allowed)") from None
    if math.isnan(value):
        raise ValueError(f"{name}={value!r} is invalid: expected a real number (±inf allowed)")
    return value


def between(label: str, measured, low: float, high: float, criterion: str | None = None) -> Part:
    """The claim holds for values in ``[low, high]``.

    ``measured`` is an exact number, per-seed values (their median, with a bootstrap interval)
    or an ``(estimate, low, high)`` triple computed elsewhere.
    """
    if not isinstance(label, str) or not label:
        raise ValueError(f"label={label!r} is invalid: expected a non-empty string naming what is measured")
    low, high = _bound("low", low), _bound("high", high)
    if low > high:
        raise ValueError(f"low={low} is invalid: it must not exceed high={high}")
    if low == math.inf or high == -math.inf:  # no finite measurement could hold
        raise ValueError(f"low={low}, high={high} is invalid: a band needs a finite edge on its side "
                         "(low < inf and high > -inf)")
    if low == -math.inf and high == math.inf:  # no measurement could fail: not a test
        raise ValueError("low=-inf, high=inf is invalid: a band with no finite edge cannot refute the claim")
    if criterion is not None and (not isinstance(criterion, str) or not criterion):
        raise ValueError(f"criterion={criterion!r} is invalid: expected a non-empty string, or None")
    est, lo, hi = measurement("measured", measured)
    return Part(label, est, lo, hi, low, high, criterion or f"a value in [{fmt(low)}, {fmt(high)}]")


def near(label: str, measured, reported: float, *, rel: float | None = None, tol: float | None = None) -> Part:
    """The claim holds within a relative (``rel``) or absolute (``tol``) tolerance of ``reported``."""
    reported = _validate.real("reported", reported)
    if (rel is None) == (tol is None):
        raise ValueError(f"rel={rel!r}, tol={tol!r} is invalid: give exactly one of rel and tol")
    if rel is not None:
        width = abs(reported) * _validate.real("rel", rel, low=0.0, low_open=True)
        text = f"within ±{rel * 100:g} % of {fmt(reported)}"
    else:
        width = _validate.real("tol", tol, low=0.0)
        text = f"within ±{fmt(width)} of {fmt(reported)}"
    return between(label, measured, reported - width, reported + width, text)


def at_least(label: str, measured, threshold: float, criterion: str | None = None) -> Part:
    """The claim holds for values ≥ ``threshold`` (a finite number)."""
    threshold = _threshold(threshold)
    return between(label, measured, threshold, math.inf, f"≥ {fmt(threshold)}" if criterion is None else criterion)


def at_most(label: str, measured, threshold: float, criterion: str | None = None) -> Part:
    """The claim holds for values ≤ ``threshold`` (a finite number)."""
    threshold = _threshold(threshold)
    return between(label, measured, -math.inf, threshold, f"≤ {fmt(threshold)}" if criterion is None else criterion)


def _threshold(value) -> float:
    return _validate.real("threshold", value)


def combine(parts) -> str:
    """The verdict of a claim made of ``parts`` (see :data:`RULE`)."""
    verdicts = [p.verdict for p in parts]
    if not verdicts:
        raise ValueError("parts=[] is invalid: a measured claim needs at least one part")
    if all(v == HOLDS for v in verdicts):
        return HOLDS
    if HOLDS in verdicts and FAILS in verdicts:
        return PARTLY
    if FAILS in verdicts and HOLDS not in verdicts:
        return FAILS
    return INCONCLUSIVE
