"""Act 15, Synthesis: its exercises, each checker with its title and hint."""

from __future__ import annotations

import math

from .base import Wrong, call, exercise, kind, matching, show, whole


@exercise("15.1", "ranking the ladder", signature="ranked(percents)",
          hint="sorted() can order the keys of a dict by any function of each key, and in either direction: which "
               "function gives a method's % of v*, and which direction puts the best first?")
def ladder(answer):
    cases = ({"ε-greedy": 46.0, "count bonus": 47.0, "Dyna-Q": 91.0, "R-MAX": 101.0, "UCB1": 5.0},
             {"b": 3.0, "a": 1.0, "c": 2.0})
    for percents in cases:
        truth = sorted(percents, key=percents.get, reverse=True)
        got = call(answer, dict(percents))
        if isinstance(got, dict):
            raise Wrong("you returned a dict; return the method names in order, a list")
        if not isinstance(got, (list, tuple)):
            raise Wrong(f"expected a list of method names, got {kind(got)}: {show(got)}")
        got = list(got)
        if got and all(isinstance(x, tuple) and len(x) == 2 for x in got):
            raise Wrong("you returned (name, percent) pairs; return just the names, best first")
        if got and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in got):
            raise Wrong("you returned the percents; return the method names, ranked by their percents")
        if not all(isinstance(x, str) for x in got):
            raise Wrong(f"expected a list of method names (strings), got {show(got)}")
        if sorted(got) != sorted(percents):
            return False, f"the ladder must hold every method once: expected the names {sorted(percents)}, got {got}"
        if got == truth:
            continue
        if got == truth[::-1]:
            return False, "the ladder is upside down: rank by % of v*, highest first"
        if got == sorted(percents) or got == sorted(percents, reverse=True):
            return False, "you sorted the names alphabetically; rank them by their % of v*"
        return False, f"expected {truth}, got {got}"
    return True, "the ladder, best first: " + " > ".join(sorted(cases[0], key=cases[0].get, reverse=True))


#: (failure rate to bound, confidence) on which the likely mistakes give different counts
_DESIGNS = ((0.21, 0.9), (0.1, 0.9), (0.05, 0.95), (0.26, 0.9))


def _needed(rate: float, tail: float) -> int:
    """The fewest seeds, none failing, whose exact upper bound on the failure rate, 1 − tail^(1/n), is ≤ rate."""
    n = 1
    while 1 - tail ** (1 / n) > rate:
        n += 1
    return n


@exercise("15.2", "designing the experiment: how many seeds bound a failure rate", signature="seeds_needed(rate, confidence)",
          hint="If none of n seeds fails, the exact (Clopper-Pearson) interval of the failure rate is [0, u]. Its upper "
               "end u is the rate at which n successes in a row would happen with probability equal to one tail of "
               "the interval. How much of 1 − confidence does one tail of a two-sided interval hold?")
def seeds_for_a_bound(answer):
    answers = [whole(call(answer, rate, confidence), "a number of seeds, an int") for rate, confidence in _DESIGNS]
    truth = [_needed(rate, (1 - confidence) / 2) for rate, confidence in _DESIGNS]
    if answers == truth:
        return True, ("the fewest failure-free seeds whose 90 % interval excludes the rate: 13 bound it below 0.21 "
                      "(act 14's band), 10 below 0.26 (why 10 seeds prove so little)")
    variants = {
        "the interval is two-sided: each tail holds (1 − confidence)/2, not 1 − confidence":
            [_needed(rate, 1 - confidence) for rate, confidence in _DESIGNS],
        "the rule of three (3 / rate) is a 95 % one-sided rule of thumb; solve 1 − tail^(1/n) ≤ rate exactly":
            [math.ceil(3 / rate) for rate, _ in _DESIGNS],
        "round up: with one seed fewer the bound is still above the rate":
            [_needed(rate, (1 - confidence) / 2) - 1 for rate, confidence in _DESIGNS],
        "n successes in a row have probability (1 − rate)^n; one seed per 1/rate is far too few":
            [math.ceil(1 / rate) for rate, _ in _DESIGNS],
    }
    likely = matching(answers, variants, lambda a, b: a == b)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if a != t)
    rate, confidence = _DESIGNS[k]
    return False, f"rate {rate}, confidence {confidence}: " + (f"{likely} (expected {truth[k]}, got {answers[k]})" if likely
                                                                else f"expected {truth[k]} seeds, got {answers[k]}")


EXERCISES = (ladder, seeds_for_a_bound)
