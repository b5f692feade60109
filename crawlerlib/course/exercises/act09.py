"""Act 9, The recipe twist: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, choice, close, exercise, matching, real


def _gait_value(rewards, gamma):
    rewards = np.asarray(rewards, dtype=float)
    return float(np.sum(gamma ** np.arange(len(rewards)) * rewards) / (1 - gamma ** len(rewards)))


def _lap(rewards, gamma, start=0):
    return float(np.sum(gamma ** np.arange(start, start + len(rewards)) * np.asarray(rewards, dtype=float)))


GAITS = {"a short gait, paid at once": [2.0, 0.0], "a long gait, paid late": [0.0, 0.0, 0.0, 0.0, 0.0, 5.0],
         "an even gait": [0.4, 0.4, 0.4], "a gait with a backward step": [1.5, -0.5, 0.0, 0.6]}
DISCOUNTS = (0.5, 0.9, 0.95, 0.99)


@exercise("9.1", "the discounted value of a repeated gait", signature="gait_value(rewards, gamma)",
          hint="Write out the first two laps: the second lap's rewards are the first lap's, each discounted by how "
               "many more steps? Then sum the laps forever.")
def gait_value(answer):
    cases = [(name, rewards, gamma) for name, rewards in GAITS.items() for gamma in DISCOUNTS]
    answers = [real(call(answer, list(rewards), gamma), "a value, a number") for _, rewards, gamma in cases]
    truth = [_gait_value(rewards, gamma) for _, rewards, gamma in cases]

    def same(a, b):
        return close(a, b, 1e-6 * max(1.0, abs(b)))

    if all(same(g, t) for g, t in zip(answers, truth)):
        return True, "V of a repeated gait, Σ γ^k r_k over one lap / (1 − γ^L), right for 4 gaits at 4 discounts"
    variants = {
        "you summed one lap; the gait repeats forever": [_lap(r, g) for _, r, g in cases],
        "you used the mean reward / (1 − γ): under discounting the order of the rewards matters":
            [float(np.mean(r) / (1 - g)) for _, r, g in cases],
        "the laps repeat every L steps, so each lap is worth γ^L times the one before, not γ times":
            [_lap(r, g) / (1 - g) for _, r, g in cases],
        "the first reward is not discounted: its weight is γ⁰ = 1": [_lap(r, g, start=1) / (1 - g ** len(r)) for _, r, g in cases],
        "you dropped the discounts inside a lap: Σ_k γ^k r_k, not Σ_k r_k": [float(np.sum(r)) / (1 - g ** len(r)) for _, r, g in cases],
    }
    likely = matching(answers, variants, same)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not same(g, t))
    name, _, gamma = cases[k]
    return False, f"{name}, γ = {gamma}: " + (f"{likely} (expected {truth[k]:.4f}, got {answers[k]:.4f})" if likely else
                                             f"expected {truth[k]:.4f}, got {answers[k]:.4f}")


#: gait pairs (a, b) on which the rules a student might use disagree: on the first, a pays soon but
#: averages less, and γ decides; on the second, a collects more per lap but less per step
PAIRS = (([1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 6.0]), ([0.0] * 9 + [3.0], [0.0, 1.0]))
PREFERENCE_CASES = [(a, b, g) for a, b in PAIRS[:1] for g in (0.5, 0.8, 0.9, 0.95, 0.99)] + \
                   [(PAIRS[1][0], PAIRS[1][1], g) for g in (0.5, 0.99)]


@exercise("9.2", "which gait γ prefers", signature="preferred(a, b, gamma)",
          hint="Use your gait_value from 9.1 on both gaits and compare; return 'a' or 'b'.")
def preferred_gait(answer):
    answers = [choice(call(answer, list(a), list(b), gamma), ("a", "b"), "the string") for a, b, gamma in PREFERENCE_CASES]

    def pick(score):
        return ["a" if score(a, g) >= score(b, g) else "b" for a, b, g in PREFERENCE_CASES]

    truth = pick(_gait_value)
    if answers == truth:
        return True, ("the preferred gait is right at 7 discounts and two pairs: low γ prefers the reward that comes soon, "
                      "high γ the faster gait")
    variants = {
        "you chose by the average reward per step (what Karp's v* ranks); the discounted objective can prefer the other "
        "gait": pick(lambda r, g: np.mean(r)),
        "you compared what one lap pays in total; a longer lap pays more per lap but less per step, and later":
            pick(lambda r, g: np.sum(r)),
        "you compared one discounted lap; each gait repeats forever, and a short lap comes round sooner":
            pick(_lap),
        "you returned the gait with the lower value": ["b" if t == "a" else "a" for t in truth],
    }
    likely = matching(answers, variants, lambda x, y: x == y)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    a, b, gamma = PREFERENCE_CASES[k]
    return False, f"a = {a}, b = {b}, γ = {gamma}: " + (likely or f"expected {truth[k]!r}, got {answers[k]!r}")


EXERCISES = (gait_value, preferred_gait)
