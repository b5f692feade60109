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


def test_12_3_prediction_is_graded_against_the_run():
    from crawlerlib.course.exercises.act12 import _tried_shares

    ucb, eps = _tried_shares()  # compiled and measured once before the timed checks
    assert 0 < ucb < eps < 1  # UCB1 explores less of the crawler than ε-greedy (act 12's C12.5)
    assert exercises.check("12.3", lambda: ucb).passed
    assert not exercises.check("12.3", lambda: None).passed
    too_high = exercises.check("12.3", lambda: 0.95)
    assert not too_high.passed and "sweep the state space" in too_high.message
    out_of_range = exercises.check("12.3", lambda: 1.5)
    assert not out_of_range.passed and "between 0 and 1" in out_of_range.message


def test_14_3_only_the_planted_line_passes():
    assert exercises.check("14.3", lambda: 10).passed
    for line in (1, 2, 3, 4, 5, 6, 7, 8, 9, 11):
        result = exercises.check("14.3", lambda line=line: line)
        assert not result.passed and f"line {line} is right" in result.message
    assert "lines 1–11" in exercises.check("14.3", lambda: 12).message
    assert not exercises.check("14.3", lambda: None).passed


def test_14_3_sketch_has_the_lines_the_check_names():
    from crawlerlib.course.exercises.act14 import DYNA_SKETCH

    lines = DYNA_SKETCH.splitlines()
    assert [int(line.split()[0]) for line in lines] == list(range(1, 12))
    assert "Q[s2].max()" in lines[9] and "ps2" in lines[8]  # the planted bug: line 10 bootstraps from s2, not ps2


def test_13_3_prediction_is_graded_against_the_runs():
    from crawlerlib.course.exercises.act13 import _r_max_outcomes

    out = _r_max_outcomes()  # compiled and measured once before the timed checks
    assert out[4.0][0] > out[1.0][0] and out[1.0][1] is not None  # more optimism: more pairs known (act 14's sweep)
    assert exercises.check("13.3", lambda: ("more", "never")).passed == (out[4.0][1] is None)
    wrong = exercises.check("13.3", lambda: ("fewer", "sooner"))
    assert not wrong.passed and "learns more of the world" in wrong.message
    assert "one of" in exercises.check("13.3", lambda: ("lots", "never")).message
    assert not exercises.check("13.3", lambda: None).passed


def test_11_3_prediction_is_graded_against_value_iteration():
    from crawlerlib import CrawlerMDP, planning

    at_10 = planning.value_iteration(CrawlerMDP(), gamma=0.99, tol=1e-10).iterations
    assert exercises.check("11.3", lambda: at_10).passed
    assert "not in proportion" in exercises.check("11.3", lambda: 185_100).message
    assert not exercises.check("11.3", lambda: "many").passed
