"""Group c's exercises (acts 11-16, issue 28 part 2): the stub fails, typical mistakes are named, the solution passes."""

from __future__ import annotations

import math

from crawlerlib.course import exercises


def _seeds_needed(rate, confidence):
    return math.ceil(math.log((1 - confidence) / 2) / math.log(1 - rate))


def test_15_2_solution_passes_and_names_the_counts():
    result = exercises.check("15.2", _seeds_needed)
    assert result.passed and "13" in result.message


def test_15_2_stub_fails():
    result = exercises.check("15.2", lambda rate, confidence: None)
    assert not result.passed and result.message.startswith("✗")


def test_15_2_mistakes_are_diagnosed():
    one_sided = exercises.check("15.2", lambda r, c: math.ceil(math.log(1 - c) / math.log(1 - r)))
    assert not one_sided.passed and "two-sided" in one_sided.message
    floor = exercises.check("15.2", lambda r, c: _seeds_needed(r, c) - 1)
    assert not floor.passed and "round up" in floor.message
    as_float = exercises.check("15.2", lambda r, c: float(_seeds_needed(r, c)))
    assert not as_float.passed and "int" in as_float.message


def test_15_2_the_bound_is_exact_at_the_answer():
    for rate, confidence in ((0.21, 0.9), (0.1, 0.9), (0.05, 0.95), (0.26, 0.9)):
        n, tail = _seeds_needed(rate, confidence), (1 - confidence) / 2
        assert 1 - tail ** (1 / n) <= rate < 1 - tail ** (1 / (n - 1))
