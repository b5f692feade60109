"""Act 6, Population-based training: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


@exercise("6.1", "PBT's truncation selection",
          hint="Sort the members by score. With n members and quantile q, the n·q lowest are losers and the n·q highest "
               "winners.")
def truncation(answer):
    scores = np.array([0.30, 0.05, 0.70, 0.12, 0.44, 0.01, 0.66, 0.20])
    order = np.argsort(scores)
    truth = (set(order[:2].tolist()), set(order[-2:].tolist()))
    got = call(answer, scores.copy(), 0.25)
    try:
        losers, winners = (set(int(i) for i in part) for part in got)
    except (TypeError, ValueError):
        return False, f"expected a pair (losers, winners) of index lists, got {got!r}"
    if (losers, winners) == truth:
        return True, "the bottom quarter (members 5 and 1) is replaced from the top quarter (members 6 and 2)"
    if (winners, losers) == truth:
        return False, "losers and winners are swapped: the bottom quarter copies from the top, not the other way round"
    return False, f"expected losers {sorted(truth[0])} and winners {sorted(truth[1])}, got {sorted(losers)} and {sorted(winners)}"

@exercise("6.2", "PBT's perturbation of γ",
          hint="Perturb the horizon 1 − γ by the factor, then turn it back into a discount.")
def perturb_gamma(answer):
    for gamma, factor in ((0.95, 1.25), (0.99, 0.8), (0.9, 1.25), (0.999, 1.25)):
        truth = 1 - (1 - gamma) * factor
        got = call(answer, gamma, factor)
        if close(got, truth, 1e-12):
            continue
        if close(got, gamma * factor, 1e-12):
            return False, (f"γ = {gamma} × {factor} = {gamma * factor:.4f}: multiplying γ itself can push it past 1; "
                           "PBT perturbs the horizon, 1 − γ")
        return False, f"γ = {gamma}, factor {factor}: expected {truth:.5f}, got {float(got):.5f}"
    return True, "γ is perturbed through its horizon, 1 − (1 − γ)·factor, so it stays below 1"


EXERCISES = (truncation, perturb_gamma)
