"""Act 1, Cold open: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import planning
from .base import NOT_YET, Wrong, call, exercise


@exercise("1.1", "steps to a distance",
          hint="Keep a running sum of the rewards (np.cumsum) and return the first step, counting from 1, where it "
               "reaches the distance; None if it never does.")
def steps_to(answer):
    rng = np.random.default_rng(1)
    cases = ((np.full(100, 0.5), 10.0), (rng.uniform(0, 1, 500), 120.0), (np.full(50, 0.1), 100.0),
             (np.array([1.0, -0.5, 1.0, 1.0]), 2.0))
    answers = [call(answer, rewards.copy(), distance, allow_none=True) for rewards, distance in cases]  # None: never
    if all(got is None for got in answers):
        raise Wrong(NOT_YET)
    for (rewards, distance), got in zip(cases, answers):
        truth = planning.steps_to_distance(rewards, distance)
        if got == truth:
            continue
        if truth is not None and got == truth - 1:
            return False, f"off by one: the body first reaches x = {distance} after step {truth} (steps count from 1), got {got}"
        if truth is None:
            return False, f"this trace never reaches x = {distance}: expected None, got {got}"
        return False, f"expected {truth} steps to reach x = {distance}, got {got}"
    return True, "the steps to a distance are right on 4 traces, 'never' and a backward step included"


EXERCISES = (steps_to,)
