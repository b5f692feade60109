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


# ---------------------------------------------------------------- 7.2: how many seeds a decay needs, derived

#: (share of seeds that crawl p, accepted chance of missing): none on a boundary (the exact n is at least
#: 0.2 from a whole number)
MISSES = ((0.5, 0.01), (0.2, 0.05), (0.1, 0.01), (0.9, 0.002), (0.3, 0.1), (0.6, 0.05))


def _seeds(p: float, miss: float) -> int:
    """The fewest seeds n for which all n fail to crawl, chance (1 − p)^n, with at most ``miss``."""
    n, all_fail = 0, 1.0
    while all_fail > miss:
        all_fail *= 1 - p
        n += 1
    return n


@exercise("7.2", "how many seeds a decay needs", signature="seeds_needed(p, miss)",
          forms=("math.ceil(math.log(miss) / math.log(1 - p))", "np.ceil(np.log(miss) / np.log(1 - p))"),
          hint="Seeds are independent. A decay looks stuck when every one of its n seeds fails to crawl: what is the "
               "chance of that, if each crawls with chance p? Find the smallest whole n that brings it down to miss.")
def seeds_needed(answer):
    answers = [whole(call(answer, p, miss), "a number of seeds (an int)") for p, miss in MISSES]
    truth = [_seeds(p, miss) for p, miss in MISSES]
    if answers == truth:
        return True, (f"right: (1 − p)^n ≤ miss; at the cliff's p = 1/2 a 1 % chance of missing needs {truth[0]} "
                      "seeds, and a decay where one seed in ten crawls needs " + f"{truth[2]}")
    exact = [math.log(miss) / math.log(1 - p) for p, miss in MISSES]
    variants = {
        "rounded down: with that many seeds the chance of missing is still above miss; round up":
            [math.floor(n) for n in exact],
        "p^n is the chance that every seed crawls; the decay is missed when every seed fails, (1 − p)^n":
            [math.ceil(math.log(miss) / math.log(p)) for p, miss in MISSES],
        "1/p is the expected number of seeds until the first one crawls, not the number that makes missing "
        "unlikely": [math.ceil(1 / p) for p, _ in MISSES],
        "miss/p seeds? The chances multiply over independent seeds: all n fail with chance (1 − p)^n":
            [math.ceil(miss / p) for p, miss in MISSES],
    }
    likely = matching(answers, variants, lambda x, y: x == y)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    where = f"p = {MISSES[k][0]}, miss = {MISSES[k][1]}"
    return False, f"{likely} ({where}: expected {truth[k]}, got {answers[k]})" if likely else (
        f"{where}: expected {truth[k]} seeds, got {answers[k]}")


EXERCISES = (cliff, seeds_needed)
