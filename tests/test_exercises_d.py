"""The appendices' understanding exercises (A1.2, A2.2, A3.2): beyond the shared table of typical mistakes in
test_exercises.py, the right answer in another form passes and an answer that is no probability is named so."""

from __future__ import annotations

import math

import numpy as np

from crawlerlib.course import exercises


def test_a1_2_an_answer_outside_0_1_is_not_a_probability():
    result = exercises.check("A1.2", lambda p, m: 2.0 + p)
    assert not result.passed and "not a probability" in result.message


def test_a1_2_the_chance_that_exactly_one_slipped_is_named():
    result = exercises.check("A1.2", lambda p, m: m * p * (1 - p) ** (m - 1))
    assert not result.passed and "exactly one" in result.message


def test_a2_2_the_majority_written_with_a_loop_passes():
    def by_counting(q, n):
        total = 0.0
        for k in range(n // 2 + 1, n + 1):
            total += math.factorial(n) / (math.factorial(k) * math.factorial(n - k)) * q ** k * (1 - q) ** (n - k)
        return total

    assert exercises.check("A2.2", by_counting).passed


def test_a2_2_an_off_by_one_majority_is_named():
    from math import comb

    result = exercises.check("A2.2", lambda q, n: sum(comb(n, k) * q ** k * (1 - q) ** (n - k) for k in range((n + 3) // 2, n + 1)))
    # at n = 3 one more than a majority is all three: the check names that; at n ≥ 5 it names the off-by-one
    assert not result.passed and ("off by one" in result.message or "all n escape" in result.message)


def test_a3_2_the_exponential_form_passes_and_a_wrong_law_fails():
    assert exercises.check("A3.2", lambda n, k: 1 - np.exp(-n / k)).passed
    result = exercises.check("A3.2", lambda n, k: 1 - (1 / k) ** n)
    assert not result.passed and "missed by a step" in result.message
