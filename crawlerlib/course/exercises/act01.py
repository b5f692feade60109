"""Act 1, Cold open: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import planning
from .base import NOT_YET, Wrong, call, exercise, matching, show, whole_or_none


def _first(sums, distance, strict=False):
    hit = np.flatnonzero(sums > distance if strict else sums >= distance)
    return int(hit[0]) + 1 if hit.size else None


def _cases():
    rng = np.random.default_rng(1)
    return ((np.full(100, 0.5), 10.0),            # reached exactly: 20 × 0.5 = 10.0
            (rng.uniform(0, 1, 500), 120.0),
            (np.full(50, 0.1), 100.0),            # never
            (np.array([1.0, -0.5, 1.0, 1.0]), 2.0),  # a backward step
            (np.array([3.0, 0.0, 0.0]), 2.0),     # on the first step
            (np.tile([1.0, -1.0], 10), 5.0))      # never, though the steps' sizes add up to 20


@exercise("1.1", "steps to a distance", signature="steps_to(rewards, distance)", answer_in=("planning.steps_to_distance",),
          hint="The body's position after t steps is the sum of the first t rewards, backward steps included. Count "
               "the steps from 1, and think about what to return when the position never gets that far.")
def steps_to(answer):
    cases = _cases()
    raw = [call(answer, rewards.copy(), distance, allow_none=True) for rewards, distance in cases]  # None: never
    if all(got is None for got in raw):
        raise Wrong(NOT_YET)
    answers = [whole_or_none(got, "a number of steps (an int) or None") for got in raw]
    truth = [planning.steps_to_distance(rewards, distance) for rewards, distance in cases]
    if answers == truth:
        return True, "the steps to a distance are right on 6 traces, 'never', an exact hit and a backward step included"
    variants = {
        "you summed the sizes |Δx| of the steps: a backward step moves the body back, so the position is the plain "
        "sum of the rewards": [_first(np.cumsum(np.abs(r)), d) for r, d in cases],
        "off by one: you returned the index of the step (counting from 0); steps count from 1":
            [None if t is None else t - 1 for t in truth],
        "the body reaches the distance when its position equals it, too (≥, not >)":
            [_first(np.cumsum(r), d, strict=True) for r, d in cases],
    }
    likely = matching(answers, variants, lambda a, b: a == b)
    for (rewards, distance), got, want in zip(cases, answers, truth):
        if got == want:
            continue
        if likely:
            return False, f"{likely} (for example x = {distance}: expected {want}, got {got})"
        if want is None:
            return False, (f"this trace never reaches x = {distance} (its position peaks at "
                           f"{np.cumsum(rewards).max():.2f}): expected None, got {show(got)}")
        if got is None:
            return False, f"the body reaches x = {distance} after step {want}, but you returned None"
        return False, f"expected {want} steps to reach x = {distance}, got {got}"
    return False, "wrong"  # not reached: some case differs


EXERCISES = (steps_to,)
