"""Act 14, The full arc: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import metrics
from .base import NOT_YET, Wrong, call, close, exercise


@exercise("14.1", "t85 of a trace",
          hint="The trailing mean at step t covers steps t − 999 … t. np.convolve or a cumulative sum gives all of "
               "them; return the first t where it reaches 0.85 · v*, or None.")
def t85(answer):
    rng = np.random.default_rng(14)
    v_star = 0.9
    traces = [np.concatenate([rng.uniform(0, 0.2, 3000), rng.uniform(0.8, 1.0, 4000)]),
              rng.uniform(0, 0.3, 5000),
              np.concatenate([np.zeros(1500), np.full(2500, 0.95)])]
    answers = [call(answer, trace.copy(), v_star, allow_none=True) for trace in traces]  # None is "never"
    if all(got is None for got in answers):
        raise Wrong(NOT_YET)
    for trace, got in zip(traces, answers):
        truth = metrics.steps_to_fraction(trace, v_star)
        if isinstance(got, float) and np.isnan(got):
            got = None
        if got == truth or (got is not None and truth is not None and int(got) == truth):
            continue
        if truth is None:
            return False, f"this trace never reaches 85 % of v* in a 1000-step window: expected None, got {got}"
        if got is not None and int(got) == truth - 1:
            return False, f"off by one: expected step {truth}, got {got} (t counts steps from 1, the window ends at t)"
        if got is not None and int(got) == truth - 1000:
            return False, f"expected step {truth}, got {got}: that is where the window *starts*; t85 is where it ends"
        return False, f"expected t85 = {truth}, got {got}"
    return True, "t85 right on 3 traces, 'never' included"

@exercise("14.2", "a median with 'never'",
          hint="Replace None by infinity, take the median, and turn an infinite median back into None.")
def median_t85(answer):
    cases = ([8000, None, 9000], [8000, None, None], [5000, 6000, 7000, None], [None, None])
    answers = [call(answer, list(values), allow_none=True) for values in cases]  # None: the median run never gets there
    if all(got is None for got in answers):
        raise Wrong(NOT_YET)
    for values, got in zip(cases, answers):
        steps = np.array([np.inf if v is None else v for v in values], dtype=float)
        median = np.median(steps)
        truth = None if not np.isfinite(median) else float(median)
        if (got is None and truth is None) or (got is not None and truth is not None and close(got, truth)):
            continue
        kept = [v for v in values if v is not None]
        if kept and got is not None and close(got, np.median(kept)):
            return False, (f"for {values} you dropped the runs that never got there: a 'never' is a very late "
                           "time, not a missing one, or the median flatters the method")
        return False, f"for {values}: expected {truth}, got {got}"
    return True, "'never' counts as infinitely late: the median is None when most runs never reach 85 %"


EXERCISES = (t85, median_t85)
