"""Act 1, Cold open: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import planning
from .base import NOT_YET, Wrong, call, exercise, matching, real, show, whole_or_none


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


# ---------------------------------------------------------------- 1.2: predict, then run

def _measured_at_1m() -> tuple[float, float]:
    """The median % of v* of the act's 10 seeds at 100k steps and at 1M steps with ε decaying over 60k, as the page runs
    them (the build stores them: evidence act1_plateau)."""
    from ..evidence import load

    data = load("act1_plateau")
    return data["100000"], data["1000000"]


PREDICTION_TOLERANCE = 10.0  # points of v*: a prediction, not a measurement


@exercise("1.2", "predict the plateau at 1,000,000 steps", signature="predicted_percent()",
          hint="After 60,000 steps ε sits at 0.05: the agent follows its table 95 % of the time. What does such an agent "
               "do with 940,000 more steps, and can the best 1,000-step stretch it ever reached get worse?")
def predicted_percent(answer):
    got = real(call(answer), "a percentage of v* (0 to 100)")
    if 0 < got <= 1:
        return False, f"you returned {got:g}, a fraction: the question asks for a percentage (0 to 100)"
    if not 0 <= got <= 100:
        return False, f"a peak is between 0 and 100 % of v* (v* is the fastest any policy can go); you returned {got:g}"
    at_100k, at_1m = _measured_at_1m()
    gap = got - at_1m
    if abs(gap) <= PREDICTION_TOLERANCE:
        return True, (f"you predicted {got:.0f} %, measured {at_1m:.0f} % (at 100k: {at_100k:.0f} %): ten times the steps "
                      "with ε at its floor add almost nothing, the plateau the study reports")
    if gap > 0:
        return False, (f"you predicted {got:.0f} %, measured {at_1m:.0f} % ({at_100k:.0f} % at 100k): more steps did not help. "
                       "After 60,000 steps ε is 0.05, so the agent mostly repeats the gait it has found and rarely tries the "
                       "moves that would lead to a better one; the extra experience is spent exploiting, not exploring")
    return False, (f"you predicted {got:.0f} %, measured {at_1m:.0f} % ({at_100k:.0f} % at 100k): the peak cannot fall below "
                   "the 100k run's, which is the start of the same run (the same seeds, the same schedule), and the best "
                   "1,000-step stretch is a maximum over the run")


EXERCISES = (steps_to, predicted_percent)
