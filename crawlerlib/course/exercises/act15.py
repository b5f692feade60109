"""Act 15, Synthesis: its exercises, each checker with its title and hint."""

from __future__ import annotations

from .base import Wrong, call, exercise, kind, show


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


EXERCISES = (ladder,)
