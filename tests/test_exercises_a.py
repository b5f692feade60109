"""Tests of group a's understanding exercises (acts 1 to 5): the stub and typical mistakes fail with the right
diagnosis, the solution (and an exact sum where the solution is a derivation) passes."""

from __future__ import annotations

import math

import pytest

from crawlerlib.course import evidence, exercises


@pytest.fixture(autouse=True, scope="module")
def _stored_measurements():
    """The measurements the prediction checks compare with, stored before any check's time limit runs."""
    evidence.load("act1_plateau")
    evidence.load("act4_scaling")


def _random_moves_by_hand(budget):
    decay = 0.6 * budget
    return decay * (1 + 0.05) / 2 + (budget - decay) * 0.05


def _random_moves_exactly(budget):
    decay = int(round(0.6 * budget))
    return math.fsum(1 + (0.05 - 1) * t / decay for t in range(decay)) + (budget - decay) * 0.05


@pytest.mark.parametrize("answer", [_random_moves_by_hand, _random_moves_exactly])
def test_random_moves_derived_or_summed_passes(answer):
    result = exercises.check("3.2", answer)
    assert result.passed, result.message


@pytest.mark.parametrize("answer, diagnosis", [
    (lambda budget: None, "not yet"),
    (lambda budget: 0.6 * budget * 0.525, "last 40 %"),
    (lambda budget: budget * 0.525, "reaches its floor at 60 %"),
    (lambda budget: 0.6 * budget + 0.4 * budget * 0.05, "every step of the decay"),
    (lambda budget: _random_moves_by_hand(budget) / budget, "share of random steps"),
    (lambda budget: 2 * _random_moves_by_hand(budget), "expected about"),
])
def test_random_moves_mistakes_are_named(answer, diagnosis):
    result = exercises.check("3.2", answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_robbins_monro_solution_passes():
    assert exercises.check("5.2", lambda p: p <= 1 and 2 * p > 1).passed
    assert exercises.check("5.2", lambda p: bool(0.5 < p <= 1)).passed


@pytest.mark.parametrize("answer, diagnosis", [
    (lambda p: None, "not yet"),
    (lambda p: 0.5 <= p <= 1, "p > 1/2"),
    (lambda p: 0.5 < p < 1, "p ≤ 1, not p < 1"),
    (lambda p: p > 0.5, "Σ α converges"),
    (lambda p: p <= 0.5 or p > 1, "swapped"),
    (lambda p: True, "constant α"),
    (lambda p: "yes", "True or False"),
])
def test_robbins_monro_mistakes_are_named(answer, diagnosis):
    result = exercises.check("5.2", answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_a_prediction_near_the_plateau_passes():
    result = exercises.check("1.2", lambda: 47.0)
    assert result.passed and "measured" in result.message, result.message


@pytest.mark.parametrize("answer, diagnosis", [
    (lambda: None, "not yet"),
    (lambda: 90.0, "more steps did not help"),
    (lambda: 0.47, "a fraction"),
    (lambda: 10.0, "cannot fall below"),
    (lambda: 150.0, "between 0 and 100"),
])
def test_a_wrong_prediction_is_explained(answer, diagnosis):
    result = exercises.check("1.2", answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_share_prediction_near_the_map_passes():
    result = exercises.check("2.3", lambda: 0.85)
    assert result.passed, result.message


@pytest.mark.parametrize("answer, diagnosis", [
    (lambda: None, "not yet"),
    (lambda: 0.66, "share of *states*"),
    (lambda: 0.3, "fewer moves pay"),
    (lambda: 0.99, "more moves pay"),
    (lambda: 84.0, "between 0 and 1"),
])
def test_share_prediction_mistakes_are_named(answer, diagnosis):
    result = exercises.check("2.3", answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_ratio_prediction_from_saturation_passes():
    result = exercises.check("4.2", lambda: 65_000 / 120_000)
    assert result.passed, result.message


@pytest.mark.parametrize("answer, diagnosis", [
    (lambda: None, "not yet"),
    (lambda: 1.25, "proportional law"),
    (lambda: 65_000.0, "a decay in steps"),
    (lambda: -1.0, "positive ratio"),
])
def test_ratio_prediction_mistakes_are_named(answer, diagnosis):
    result = exercises.check("4.2", answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_ratio_prediction_is_graded_against_the_seed_range_of_the_measurement(monkeypatch):
    from crawlerlib.course.exercises import act04

    # the 120k winner moves between grid fractions 0.6 and 0.8 with the seeds: a prediction near either passes
    monkeypatch.setattr(act04, "_measured_ratios", lambda: (1.25, 0.8, (0.6, 0.8)))
    assert exercises.check("4.2", lambda: 0.54).passed
    assert "0.60–0.80 over resamples" in exercises.check("4.2", lambda: 0.54).message
    assert not exercises.check("4.2", lambda: 1.25).passed  # the proportional law, whatever the seeds
    monkeypatch.setattr(act04, "_measured_ratios", lambda: (1.25, 0.6, (0.6, 0.6)))
    assert not exercises.check("4.2", lambda: 0.9).passed
    # a seed set whose 120k range reaches 1.0, within the tolerance of the 50k ratio: the proportional law still fails,
    # a prediction inside the range still passes
    monkeypatch.setattr(act04, "_measured_ratios", lambda: (1.25, 0.8, (0.6, 1.0)))
    for law in (1.25, 1.2, 1.15):
        result = exercises.check("4.2", lambda law=law: law)
        assert not result.passed and "proportional law" in result.message, (law, result.message)
    assert exercises.check("4.2", lambda: 1.0).passed and exercises.check("4.2", lambda: 0.5).passed
    # and where the seeds cannot tell the budgets apart (the 50k ratio inside the 120k range), the law is no mistake
    monkeypatch.setattr(act04, "_measured_ratios", lambda: (1.0, 0.8, (0.6, 1.0)))
    assert exercises.check("4.2", lambda: 1.0).passed
