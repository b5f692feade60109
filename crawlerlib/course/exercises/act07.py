"""Act 7, The schedule cliff: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import NOT_YET, Wrong, call, exercise, matching, show, whole_or_none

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


EXERCISES = (cliff,)
