"""Act 7, The schedule cliff: its exercises, each checker with its title and hint."""

from __future__ import annotations

import math

import numpy as np

from .base import NOT_YET, Wrong, call, exercise, matching, show, whole, whole_or_none

DECAYS = np.array([10_000, 20_000, 30_000, 40_000, 50_000, 60_000, 70_000])
SWEEPS = ((np.array([0.0, 0.0, 0.01, 0.02, 0.31, 0.35, 0.36]), 0.15),
          (np.array([0.0, 0.2, 0.3, 0.3, 0.3, 0.3, 0.3]), 0.15),
          (np.zeros(7), 0.15),                                   # no cliff at all
          (np.array([0.0, 0.05, 0.15, 0.2, 0.1, 0.3, 0.3]), 0.15),  # one decay exactly at the threshold
          (np.array([0.4, 0.4, 0.4, 0.4, 0.4, 0.4, 0.4]), 0.15))   # crawling from the first decay


def _first(velocity, threshold, strict=False):
    above = np.flatnonzero(velocity > threshold if strict else velocity >= threshold)
    return int(DECAYS[above[0]]) if above.size else None


@exercise("7.1", "locating the cliff", signature="first_above(decays, velocity, threshold)",
          answer_in=("stats.first_reaching",),
          forms=("decays[np.argmax(velocity >= threshold)]", "decays[np.flatnonzero(velocity >= threshold)[0]]"),
          hint="Walk along the decays from the shortest. Which is the first one whose velocity is at least the "
               "threshold? And what if there is none?")
def cliff(answer):
    raw = [call(answer, DECAYS.copy(), v.copy(), threshold, allow_none=True) for v, threshold in SWEEPS]  # None: no cliff
    if all(got is None for got in raw):
        raise Wrong(NOT_YET)
    answers = [whole_or_none(got, "a decay (an int) or None") for got in raw]
    truth = [_first(v, threshold) for v, threshold in SWEEPS]
    if answers == truth:
        return True, "the cliff is found on 5 sweeps: one with no cliff, one with a decay exactly at the threshold"

    def index_of(v, threshold):
        above = np.flatnonzero(v >= threshold)
        return int(above[0]) if above.size else None

    def last_below(v, threshold):
        above = np.flatnonzero(v >= threshold)
        return int(DECAYS[above[0] - 1]) if above.size and above[0] > 0 else None

    variants = {"you returned the index of the decay; return the decay itself": [index_of(*c) for c in SWEEPS],
                "that is the last decay *below* the cliff; the cliff is the first one at or above the threshold":
                    [last_below(*c) for c in SWEEPS],
                "a velocity equal to the threshold reaches it (≥, not >)": [_first(*c, strict=True) for c in SWEEPS]}
    likely = matching(answers, variants, lambda a, b: a == b)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    velocity, threshold = SWEEPS[k]
    where = f"velocities {velocity.tolist()}, threshold {threshold}"
    if likely:
        return False, f"{likely} ({where}: expected {truth[k]}, got {answers[k]})"
    if truth[k] is None:
        return False, f"{where}: no decay reaches the threshold, so the answer is None; got {show(answers[k])}"
    return False, f"{where}: expected {truth[k]:,}, got {answers[k]}"


# ---------------------------------------------------------------- 7.2: locating the cliff by bisection, designed

#: (low, high, ratio): a cliff known to lie between decays low and high, to be located within a factor ratio;
#: none on a boundary (the exact count is at least 0.1 from a whole number)
BRACKETS = ((2_000, 150_000, 1.1), (2_000, 150_000, 1.5), (10_000, 20_000, 1.05), (1_000, 400_000, 2.0),
            (5_000, 6_000, 1.5), (1_000, 1_000_000, 1.01), (1, 16, 4.0))  # the last: one probe leaves exactly ×4


def _arithmetic_probes(low: float, high: float, ratio: float) -> int:
    """The count with the arithmetic midpoint, keeping the upper half (the mistake of halving the decays, not their log)."""
    k = 0
    while high / low > ratio:
        low, k = (low + high) / 2, k + 1
    return k


def _probes(low: float, high: float, ratio: float) -> int:
    """The fewest probes at the geometric midpoint, each keeping the half that holds the cliff, until high/low ≤ ratio."""
    k = 0
    while high / low > ratio:
        middle = math.sqrt(low * high)
        low, high = (middle, high) if k % 2 else (low, middle)  # which half is kept does not change the count
        k += 1
    return k


@exercise("7.2", "locating the cliff by bisection", signature="probes_needed(low, high, ratio)",
          forms=("math.ceil(math.log2(math.log(high / low) / math.log(ratio)))",
                 "np.ceil(np.log2(np.log(high / low) / np.log(ratio)))"),
          hint="A probe at the geometric midpoint splits [low, high] into two halves with the same ratio, high to low. "
               "What is that ratio, against the bracket's? Follow it probe by probe until it is at most `ratio`; and "
               "what if the bracket starts that narrow?")
def probes_needed(answer):
    answers = [whole(call(answer, low, high, ratio), "a number of probes (an int)") for low, high, ratio in BRACKETS]
    truth = [_probes(*case) for case in BRACKETS]
    if answers == truth:
        return True, (f"right: each probe halves the bracket's width in log decay, so {truth[0]} probes locate a cliff "
                      "between 2,000 and 150,000 to within 10 %, where a grid needs a decay every 10 %")
    exact = [math.log2(math.log(high / low) / math.log(ratio)) if high / low > ratio else -1.0
             for low, high, ratio in BRACKETS]
    variants = {
        "rounded down: after that many probes the bracket is still wider than the ratio; round up":
            [max(0, math.floor(k)) for k in exact],
        "a bracket already within the ratio needs no probe: 0, not a negative count":
            [math.ceil(math.log2(math.log(high / low) / math.log(ratio))) for low, high, ratio in BRACKETS],
        "that counts the grid points a sweep needs, one per factor of the ratio; a probe halves the bracket, so the "
        "count is the base-2 logarithm of that": [max(0, math.ceil(math.log(high / low) / math.log(ratio)))
                                                  for low, high, ratio in BRACKETS],
        "the arithmetic midpoint (low + high)/2 halves the decays, not the ratio; the geometric one, √(low·high), "
        "splits the bracket into two halves of the same ratio": [_arithmetic_probes(*case) for case in BRACKETS],
    }
    likely = matching(answers, variants, lambda x, y: x == y)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    where = "between {:,} and {:,}, to within ×{}".format(*BRACKETS[k])
    return False, f"{likely} ({where}: expected {truth[k]}, got {answers[k]})" if likely else (
        f"{where}: expected {truth[k]} probe{'' if truth[k] == 1 else 's'}, got {answers[k]}")


EXERCISES = (cliff, probes_needed)
