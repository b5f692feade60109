"""Act 14, The full arc: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import metrics
from .base import NOT_YET, Wrong, call, close, exercise, matching, number_or_none, show, whole, whole_or_none


def _first(means, level, offset):
    hit = np.flatnonzero(means >= level)
    return int(hit[0]) + offset if hit.size else None


@exercise("14.1", "t85 of a trace", signature="my_t85(rewards, v_star)", answer_in=("metrics.steps_to_fraction",),
          hint="The trailing mean at step t covers steps t − 999 … t, so the first one exists at t = 1000. np.convolve "
               "or a cumulative sum gives all of them at once; return the first t where it reaches 85 % of v*, or None.")
def t85(answer):
    rng = np.random.default_rng(14)
    v_star = 0.9
    traces = [np.concatenate([rng.uniform(0, 0.2, 3000), rng.uniform(0.8, 1.0, 4000)]),
              rng.uniform(0, 0.3, 5000),
              np.concatenate([np.zeros(1500), np.full(2500, 0.95)]),
              np.concatenate([np.full(2000, 0.8), np.zeros(2000)])]   # crawls early, then stops
    raw = [call(answer, trace.copy(), v_star, allow_none=True) for trace in traces]  # None is "never"
    if all(got is None for got in raw):
        raise Wrong(NOT_YET)
    answers = [whole_or_none(got, "a step (an int) or None") for got in raw]
    truth = [metrics.steps_to_fraction(trace, v_star) for trace in traces]
    if answers == truth:
        return True, "t85 right on 4 traces, 'never' included"
    level = 0.85 * v_star
    windows = [np.convolve(trace, np.ones(1000), mode="valid") / 1000 for trace in traces]
    variants = {
        "off by one: t counts steps from 1, so the first window ends at t = 1000": [_first(w, level, 999) for w in windows],
        "that is where the window *starts*; t85 is the step where it ends": [_first(w, level, 0) for w in windows],
        "you used the mean of all the steps so far; t85 uses the trailing 1000-step mean":
            [_first(np.cumsum(t) / np.arange(1, len(t) + 1), level, 1) for t in traces],
        "t85 is where the trailing mean reaches 85 % of v*, not v* itself": [_first(w, v_star, 1000) for w in windows],
    }
    likely = matching(answers, variants, lambda a, b: a == b)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if a != t)
    if likely:
        return False, f"{likely} (trace {k + 1}: expected {truth[k]}, got {answers[k]})"
    if truth[k] is None:
        return False, f"trace {k + 1} never reaches 85 % of v* in a 1000-step window: expected None, got {answers[k]}"
    return False, f"trace {k + 1}: expected t85 = {truth[k]}, got {show(answers[k])}"


def _median(values, drop=False):
    steps = np.array([np.inf if v is None else v for v in values if not (drop and v is None)], dtype=float)
    if not steps.size:
        return None
    median = float(np.median(steps))
    return median if np.isfinite(median) else None


@exercise("14.2", "a median with 'never'", signature="median_t85(values)",
          answer_in=("experiments.MethodSummary.t85_median",),
          hint="A run that never gets there is later than every run that does. Where does that put it when you sort "
               "the runs, and what is the median when the middle run is one of them?")
def median_t85(answer):
    cases = ([8000, None, 9000], [8000, None, None], [5000, 6000, 7000, None], [None, None], [5000, None], [7000])
    raw = [call(answer, list(values), allow_none=True) for values in cases]  # None: the median run never gets there
    if all(got is None for got in raw):
        raise Wrong(NOT_YET)
    answers = []
    for got in raw:
        if isinstance(got, (float, np.floating)) and np.isinf(got):
            raise Wrong("when the median run never gets there, return None, not infinity")
        if isinstance(got, str):
            raise Wrong(f"return None for 'never', not the text {show(got)}")
        answers.append(number_or_none(got, "a median step (a number) or None"))
    truth = [_median(values) for values in cases]
    if all((a is None and t is None) or (a is not None and t is not None and close(a, t)) for a, t in zip(answers, truth)):
        return True, "'never' counts as infinitely late: the median is None when most runs never reach 85 %"

    def same(a, b):
        return (a is None and b is None) or (a is not None and b is not None and close(a, b))

    variants = {"you dropped the runs that never got there: a 'never' is a very late time, not a missing one, or the "
                "median flatters the method": [_median(v, drop=True) for v in cases],
                "a single 'never' does not make the median 'never': only when the middle run is one":
                    [None if None in v else _median(v) for v in cases],
                "that is a mean; the line-up reports the median": [None if None in v else float(np.mean(v)) for v in cases]}
    likely = matching(answers, variants, same)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if not same(a, t))
    return False, likely or f"for {cases[k]}: expected {truth[k]}, got {show(answers[k]) if answers[k] is not None else None}"


#: the planted-bug sketch of exercise 14.3, as the notebook shows it (line numbers are the check's)
DYNA_SKETCH = """\
 1  Q, model, s = np.zeros((n_states, 4)), {}, start
 2  for t in range(budget):
 3      a = epsilon_greedy(Q[s], epsilon(t))
 4      s2, r = T[s, a], R[s, a]                                   # one real step
 5      Q[s, a] += alpha * (r + gamma * Q[s2].max() - Q[s, a])      # learn from it
 6      model[s, a] = (s2, r)                                      # remember it
 7      for _ in range(n):                                         # n imagined steps
 8          ps, pa = pairs_seen[randint(len(pairs_seen))]
 9          ps2, pr = model[ps, pa]
10          Q[ps, pa] += alpha * (pr + gamma * Q[s2].max() - Q[ps, pa])
11      s = s2"""

_NOT_THE_BUG = {
    1: "starting from Q = 0 and an empty model is Dyna's start",
    2: "the loop runs once per real step: the budget counts real steps",
    3: "acting ε-greedily on Q is Dyna-Q's behaviour policy (the study's recipe)",
    4: "this is the one real transition of the step",
    5: "the real step's Q-learning update is right: target r + γ max Q(s2)",
    6: "recording the real transition after learning from it is fine: m = 1 on a deterministic crawler",
    7: "n planning updates per real step is what n counts",
    8: "planning replays pairs it has *seen*: the model knows nothing of the others",
    9: "the imagined next state and reward come from the model, for the replayed pair",
    11: "moving to the real next state is right",
}


@exercise("14.3", "find the planted bug in a Dyna-Q sketch", signature="buggy_line()",
          hint="Read each update as 'the value of a pair moves toward what that pair leads to'. In the planning loop, "
               "which pair is being updated, and which next state does its target use?")
def planted_bug(answer):
    line = whole(call(answer), "a line number of the sketch, an int")
    if line == 10:
        return True, ("line 10 bootstraps the imagined pair from the *real* step's next state s2; it must use the model's "
                      "ps2. With the bug, every replayed pair learns the value of wherever the agent happens to be")
    if line in _NOT_THE_BUG:
        return False, f"line {line} is right: {_NOT_THE_BUG[line]}. Look again at the planning loop's update"
    return False, f"the sketch has lines 1–11; got {line}"


EXERCISES = (t85, median_t85, planted_bug)
