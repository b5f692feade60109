"""Act 15, Synthesis: its exercises, each checker with its title and hint."""

from __future__ import annotations

from .base import call, exercise


@exercise("15.1", "ranking the ladder",
          hint="sorted() with key=percents.get and reverse=True.")
def ladder(answer):
    percents = {"ε-greedy": 46.0, "count bonus": 47.0, "Dyna-Q": 91.0, "R-MAX": 101.0, "UCB1": 5.0}
    truth = sorted(percents, key=percents.get, reverse=True)
    got = call(answer, dict(percents))
    got = list(got)
    if got == truth:
        return True, "the ladder, best first: " + " > ".join(truth)
    if got == truth[::-1]:
        return False, "the ladder is upside down: rank by % of v*, highest first"
    return False, f"expected {truth}, got {got}"


EXERCISES = (ladder,)
