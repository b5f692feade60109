"""Act 6, Population-based training: its exercises, each checker with its title and hint."""

from __future__ import annotations

import math

import numpy as np

from .base import Wrong, call, close, exercise, kind, matching, real, show, whole

#: (scores, quantile) where n · quantile is a whole number; no ties
TOURNAMENTS = ((np.array([0.30, 0.05, 0.70, 0.12, 0.44, 0.01, 0.66, 0.20]), 0.25),
               (np.array([0.9, 0.1, 0.5, 0.3, 0.7, 0.2, 0.8, 0.4, 0.6, 0.05, 0.95, 0.15]), 0.25),
               (np.array([0.4, 0.1, 0.3, 0.5, 0.2]), 0.2))


def _indices(part, scores, what):
    """One part of the answer as a set of member indices, or Wrong."""
    if isinstance(part, (str, bytes, dict)) or not hasattr(part, "__iter__"):
        raise Wrong(f"{what} should be a list of member indices, got {kind(part)}: {show(part)}")
    items = list(part)
    if any(isinstance(x, (float, np.floating)) and not float(x).is_integer() for x in items):
        if all(isinstance(x, (float, np.floating)) and np.any(np.isclose(scores, x)) for x in items):
            raise Wrong(f"{what} holds scores ({show(items)}): return the members' indices (their positions in "
                        "scores, as np.argsort gives them), not their scores")
        raise Wrong(f"{what} should hold member indices (ints), got {show(items)}")
    if not all(isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)) for x in items):
        raise Wrong(f"{what} should hold member indices (ints), got {show(items)}")
    if not all(0 <= int(x) < len(scores) for x in items):
        raise Wrong(f"{what} holds {show(items)}: member indices run from 0 to {len(scores) - 1}")
    if len(set(int(x) for x in items)) != len(items):
        raise Wrong(f"{what} names a member twice: {show(items)}")
    return set(int(x) for x in items)


@exercise("6.1", "PBT's truncation selection", signature="truncation(scores, quantile)",
          answer_in=("hpo.pbt.exploit_explore",),
          hint="Rank the members by score. How many members make up a quantile q of n members? The losers are that "
               "many from the bottom of the ranking, the winners that many from the top; return their indices.")
def truncation(answer):
    for scores, quantile in TOURNAMENTS:
        got = call(answer, scores.copy(), quantile)
        if not isinstance(got, (tuple, list)) or len(got) != 2:
            raise Wrong(f"expected a pair (losers, winners) of index lists, got {kind(got)}: {show(got)}")
        losers, winners = _indices(got[0], scores, "losers"), _indices(got[1], scores, "winners")
        order, k = np.argsort(scores, kind="stable"), round(quantile * len(scores))
        truth = set(order[:k].tolist()), set(order[-k:].tolist())
        if (losers, winners) == truth:
            continue
        n = len(scores)
        if (winners, losers) == truth:
            return False, "losers and winners are swapped: the bottom quarter copies from the top, not the other way round"
        if losers == truth[0] and winners == set(range(n)) - truth[0]:
            return False, "the winners are only the top quantile, not every member who did not lose"
        if len(losers) != k or len(winners) != k:
            return False, (f"with {n} members and quantile {quantile}, each side has n·q = {k} member"
                           f"{'s' if k > 1 else ''}; you returned {len(losers)} losers and {len(winners)} winners")
        return False, (f"scores {scores.tolist()}, quantile {quantile}: expected losers {sorted(truth[0])} and winners "
                       f"{sorted(truth[1])}, got {sorted(losers)} and {sorted(winners)}")
    return True, "the bottom quantile is replaced from the top quantile, on 3 populations of 5 to 12 members"


@exercise("6.2", "PBT's perturbation of γ", signature="perturb_gamma(gamma, factor)",
          answer_in=("hpo.pbt.exploit_explore", "hpo.pbt._perturb"),
          hint="Multiplying γ itself by 1.25 can push it past 1. The task names the quantity to multiply instead: "
               "multiply it, then turn the result back into a discount. Will the new γ stay below 1?")
def perturb_gamma(answer):
    cases = ((0.95, 1.25), (0.99, 0.8), (0.9, 1.25), (0.999, 1.25), (0.8, 0.8))
    answers = [real(call(answer, gamma, factor), "the perturbed γ, a number") for gamma, factor in cases]
    truth = [1 - (1 - gamma) * factor for gamma, factor in cases]
    if all(close(g, t, 1e-12) for g, t in zip(answers, truth)):
        return True, "γ is perturbed through its horizon, 1 − (1 − γ)·factor, so it stays below 1"
    variants = {
        "multiplying γ itself can push it past 1 (0.95 × 1.25 = 1.19); PBT perturbs the horizon, 1 − γ":
            [gamma * factor for gamma, factor in cases],
        "you returned the perturbed horizon (1 − γ)·factor; turn it back into a discount":
            [(1 - gamma) * factor for gamma, factor in cases],
        "you divided the horizon 1 − γ by the factor (that perturbs 1/(1 − γ)); multiply it, as this act's PBT does":
            [1 - (1 - gamma) / factor for gamma, factor in cases],
    }
    likely = matching(answers, variants, lambda a, b: close(a, b, 1e-12))
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not close(g, t, 1e-12))
    gamma, factor = cases[k]
    return False, likely or f"γ = {gamma}, factor {factor}: expected {truth[k]:.5f}, got {answers[k]:.5f}"


# ---------------------------------------------------------------- 6.3: how far γ can climb, derived

#: (γ from, γ to): none on a boundary (the exact count k is at least 0.1 from a whole number)
CLIMBS = ((0.9, 0.99), (0.95, 0.99), (0.9, 0.95), (0.9, 0.998), (0.8, 0.97), (0.99, 0.95))


def _climb(gamma_from: float, gamma_to: float, factor: float = 0.8) -> int:
    """The fewest explore steps by ``factor`` on the horizon 1 − γ that take γ from ``gamma_from`` to ``gamma_to``."""
    horizon, k = 1 - gamma_from, 0
    while 1 - horizon < gamma_to:
        horizon *= factor
        k += 1
    return k


@exercise("6.3", "how many explore steps raise γ", signature="perturbations_needed(gamma_from, gamma_to)",
          forms=("math.ceil(math.log((1 - gamma_to) / (1 - gamma_from)) / math.log(0.8))",
                 "np.ceil(np.log((1 - gamma_to) / (1 - gamma_from)) / np.log(0.8))"),
          hint="One explore step that raises γ multiplies the horizon 1 − γ by 0.8. After k such steps, what is the "
               "horizon? Solve for the smallest whole k whose γ reaches gamma_to, and think about a γ that is already "
               "there.")
def perturbations_needed(answer):
    answers = [whole(call(answer, a, b), "a number of explore steps (an int)") for a, b in CLIMBS]
    truth = [_climb(a, b) for a, b in CLIMBS]
    if answers == truth:
        return True, ("right: each step shrinks the horizon 1 − γ by 0.8, so γ climbs from 0.9 to 0.99 in "
                      f"{truth[0]} steps, each a tournament that the member loses and whose draw goes its way")
    exact = [math.log((1 - b) / (1 - a)) / math.log(0.8) for a, b in CLIMBS]
    variants = {
        "rounded down: after the whole part of k steps γ is still short of the target; round up (the fewest steps "
        "that get there)": [max(0, math.floor(k)) for k in exact],
        "rounded down: after the whole part of k steps γ is still short of the target; round up (the fewest steps "
        "that get there; and where γ is already above the target, no step is needed: 0)": [math.floor(k) for k in exact],
        "γ is already above the target in one case: no step is needed, 0, not a negative count":
            [math.ceil(k) for k in exact],
        "×1.25 on the horizon lowers γ; the steps that raise it multiply the horizon 1 − γ by 0.8 (or are "
        "gamma_from and gamma_to swapped?)":
            [max(0, math.ceil(math.log((1 - b) / (1 - a)) / math.log(1.25))) for a, b in CLIMBS],
        "a negative count: the steps that raise γ multiply the horizon by 0.8, not 1.25 (and where γ is already "
        "above the target, the answer is 0)":
            [math.ceil(math.log((1 - b) / (1 - a)) / math.log(1.25)) for a, b in CLIMBS],
        "that perturbs γ itself (γ·1.25 passes 1 in one step); PBT perturbs the horizon 1 − γ (exercise 6.2)":
            [1 if b > a else 0 for a, b in CLIMBS],
    }
    likely = matching(answers, variants, lambda x, y: x == y)
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    where = f"from γ = {CLIMBS[k][0]} to {CLIMBS[k][1]}"
    return False, f"{likely} ({where}: expected {truth[k]}, got {answers[k]})" if likely else (
        f"{where}: expected {truth[k]} steps, got {answers[k]} (after k steps the horizon is (1 − γ)·0.8^k)")


EXERCISES = (truncation, perturb_gamma, perturbations_needed)
