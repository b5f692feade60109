"""Act 7, The schedule cliff: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import NOT_YET, Wrong, call, exercise


@exercise("7.1", "locating the cliff",
          hint="The first decay, in increasing order, whose velocity reaches the threshold; None if none does.")
def cliff(answer):
    decays = np.array([10_000, 20_000, 30_000, 40_000, 50_000, 60_000, 70_000])
    cases = ((np.array([0.0, 0.0, 0.01, 0.02, 0.31, 0.35, 0.36]), 0.15), (np.array([0.0, 0.2, 0.3, 0.3, 0.3, 0.3, 0.3]), 0.15),
             (np.zeros(7), 0.15))
    answers = [call(answer, decays.copy(), v.copy(), threshold, allow_none=True) for v, threshold in cases]  # None: no cliff
    if all(got is None for got in answers):
        raise Wrong(NOT_YET)
    for (velocity, threshold), got in zip(cases, answers):
        above = np.flatnonzero(velocity >= threshold)
        truth = int(decays[above[0]]) if above.size else None
        if got == truth:
            continue
        if truth is not None and got == above[0]:
            return False, f"you returned the index {got}; return the decay, {truth:,}"
        if truth is not None and above[0] > 0 and got == int(decays[above[0] - 1]):
            return False, f"that is the last decay *below* the cliff; the cliff is the first one at or above it, {truth:,}"
        return False, f"expected {truth}, got {got}"
    return True, "the cliff is found on 3 sweeps, one with no cliff at all"


EXERCISES = (cliff,)
