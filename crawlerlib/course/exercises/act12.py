"""Act 12, Closing the gap, or trying to: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


@exercise("12.1", "UCB1's choice",
          hint="First any action with N = 0. Otherwise the argmax of q + c·√(ln t / N), with the natural log.")
def ucb1(answer):
    cases = [(np.array([0.5, 0.2, 0.9]), np.array([3, 0, 5]), 8, 1.0),
             (np.array([0.5, 0.2, 0.9]), np.array([3, 2, 5]), 10, 1.0),
             (np.array([0.1, 0.6, 0.3, 0.2]), np.array([10, 40, 2, 8]), 60, 2.0),
             (np.array([1.0, 1.0]), np.array([4, 4]), 8, 0.0),
             (np.array([0.0, 1.0]), np.array([1, 10]), 100, 1.0)]  # ln t and log10 t choose differently here
    for q, n, t, c in cases:
        got = call(answer, q.copy(), n.copy(), t, c)
        untried = np.flatnonzero(n == 0)
        if untried.size:
            if got in untried:
                continue
            return False, f"q = {q.tolist()}, N = {n.tolist()}: an untried action ({untried.tolist()}) must come first"
        score = q + c * np.sqrt(np.log(t) / n)
        best = np.flatnonzero(np.isclose(score, score.max()))
        if got in best:
            continue
        log10 = q + c * np.sqrt(np.log10(t) / n)
        if got in np.flatnonzero(np.isclose(log10, log10.max())):
            return False, f"q = {q.tolist()}, N = {n.tolist()}, t = {t}: UCB1's bonus uses the natural log, ln t"
        return False, f"q = {q.tolist()}, N = {n.tolist()}, t = {t}, c = {c}: expected one of {best.tolist()}, got {got}"
    return True, "UCB1's choice right on 4 cases: untried first, then argmax Q + c·√(ln t / N)"


@exercise("12.2", "the count-bonus target",
          hint="The bonus β/√N(s, a) is added to the reward inside the target: r + bonus + γ · max Q(s′, ·).")
def count_bonus(answer):
    rng = np.random.default_rng(12)
    for _ in range(10):
        r, n, beta, gamma, nxt = float(rng.normal()), int(rng.integers(1, 50)), float(rng.uniform(0.1, 1)), 0.99, float(rng.normal())
        truth = r + beta / np.sqrt(n) + gamma * nxt
        got = call(answer, r, n, beta, gamma, nxt)
        if close(got, truth):
            continue
        if close(got, r + beta / n + gamma * nxt):
            return False, f"N = {n}: the bonus is β/√N, not β/N (it must shrink slowly, like a confidence interval)"
        if close(got, r + gamma * nxt):
            return False, "the bonus is missing from the target"
        return False, f"expected r + β/√N + γ·max Q(s′) = {truth:.4f}, got {float(got):.4f}"
    return True, "the count-bonus target r + β/√N(s,a) + γ max Q(s′, ·) is right on 10 cases"


EXERCISES = (ucb1, count_bonus)
