"""Act 9, The recipe twist: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


def _gait_value(rewards, gamma):
    rewards = np.asarray(rewards, dtype=float)
    return float(np.sum(gamma ** np.arange(len(rewards)) * rewards) / (1 - gamma ** len(rewards)))


GAITS = {"a short gait, paid at once": [2.0, 0.0], "a long gait, paid late": [0.0, 0.0, 0.0, 0.0, 0.0, 5.0],
         "an even gait": [0.4, 0.4, 0.4], "a gait with a backward step": [1.5, -0.5, 0.0, 0.6]}


@exercise("9.1", "the discounted value of a repeated gait",
          hint="Repeating a lap of L rewards forever: the laps' values form a geometric series with ratio γ^L.")
def gait_value(answer):
    for name, rewards in GAITS.items():
        for gamma in (0.5, 0.9, 0.95, 0.99):
            truth = _gait_value(rewards, gamma)
            got = call(answer, list(rewards), gamma)
            if close(got, truth, 1e-6 * max(1.0, abs(truth))):
                continue
            lap = float(np.sum(gamma ** np.arange(len(rewards)) * np.asarray(rewards)))
            flat = float(np.mean(rewards) / (1 - gamma))
            if close(got, lap, 1e-6 * max(1.0, abs(lap))):
                return False, f"{name}, γ = {gamma}: you summed one lap ({lap:.4f}); the gait repeats forever ({truth:.4f})"
            if close(got, flat, 1e-6 * max(1.0, abs(flat))):
                return False, (f"{name}, γ = {gamma}: you used the mean reward / (1 − γ) = {flat:.4f}: under discounting "
                               f"the order of the rewards matters ({truth:.4f})")
            return False, f"{name}, γ = {gamma}: expected {truth:.4f}, got {float(got):.4f}"
    return True, "V of a repeated gait, Σ γ^k r_k over one lap / (1 − γ^L), right for 4 gaits at 4 discounts"


#: gait a pays soon but averages less; gait b averages more but pays late: γ decides between them
EARLY, LATE = [1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 6.0]


@exercise("9.2", "which gait γ prefers",
          hint="Use your gait_value from 9.1 on both gaits and compare; return 'a' or 'b'.")
def preferred_gait(answer):
    short, long_ = EARLY, LATE
    for gamma in (0.5, 0.8, 0.9, 0.95, 0.99):
        truth = "a" if _gait_value(short, gamma) >= _gait_value(long_, gamma) else "b"
        got = call(answer, list(short), list(long_), gamma)
        if got == truth:
            continue
        by_average = "a" if np.mean(short) >= np.mean(long_) else "b"
        if got == by_average:
            return False, (f"at γ = {gamma} you chose by the average reward per step (what Karp's v* ranks); "
                           "the discounted objective can prefer the other gait")
        return False, f"at γ = {gamma}: expected {truth!r}, got {got!r}"
    return True, "the preferred gait is right at 5 discounts: low γ prefers the reward that comes soon, high γ the faster gait"


EXERCISES = (gait_value, preferred_gait)
