"""Act 16, The class challenge: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import metrics, planning
from ...mdp import CrawlerMDP
from .base import call, close, exercise, real


@exercise("16.1", "t85 after exploring", signature="t85_after(explore_steps)", answer_in=("metrics.steps_to_fraction",),
          hint="From step E on, the agent earns v* a step. The trailing mean at step t ≥ 1000 then holds t − E steps of "
               "the gait out of 1,000; when is that 85 %? And it is not defined before step 1,000.")
def t85_after_exploring(answer):
    mdp = CrawlerMDP()
    v_star = planning.max_mean_cycle(mdp)
    cycle = planning.limit_cycle(mdp, planning.value_iteration(mdp).policy)
    lap = np.asarray(cycle.rewards, dtype=float)
    tolerance = len(lap)  # where in its lap the gait is when the window fills moves t85 by less than a lap
    for explore in (0, 100, 150, 400, 1000, 2500, 6745):
        gait = np.tile(lap, (explore + 3000) // len(lap) + 1)
        truth = metrics.steps_to_fraction(np.concatenate([np.zeros(explore), gait]), v_star)
        got = real(call(answer, explore), f"t85_after({explore}), a number of steps")
        if abs(got - truth) <= tolerance:
            continue
        if close(got, explore + 1000, tolerance):
            return False, (f"for {explore} steps of exploring you said {got:,.0f}, the measured t85 is {truth:,}: the window "
                           "need not be full of the gait, 85 % of it is enough")
        if got < 1000:
            return False, (f"for {explore} steps of exploring you said {got:,.0f}: no t85 is below 1,000, the trailing "
                           "mean is not defined until the window is full")
        if close(got, 1000, tolerance) and truth > 1000 + tolerance:
            return False, f"for {explore} steps of exploring the measured t85 is {truth:,}: a long exploration costs steps too"
        return False, f"for {explore} steps of exploring: the measured t85 is {truth:,}, you said {got:,.0f}"
    return True, ("t85 = max(1000, E + 850): the first 150 steps of exploring are free (the 15 % slack of a full window), "
                  "every later one costs a step")


EXERCISES = (t85_after_exploring,)
