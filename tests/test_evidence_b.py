"""Acts 6-10's evidence (group b): declared once, for the right act, with the settings of the page that reads it."""

import inspect
from pathlib import Path

import numpy as np

from crawlerlib import elementary
from crawlerlib.course import evidence
from crawlerlib.course.evidence import act07, act08, act09, act10

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def _page(name):
    return (NOTEBOOKS / name).read_text()


def test_each_experiment_is_declared_for_its_act():
    names = evidence.names()
    for name, act in [("band_loops", 7), ("scaling_fine", 8), ("alpha_seeds", 9), ("dqn_seeds", 10),
                      ("dqn_one_hot_seeds", 10)]:
        assert name in names
        assert evidence.REGISTRY[name].act == act


def test_the_evidence_trains_what_its_page_trains():
    page7 = _page("07_schedule_cliff.py")
    assert "RECIPE = dict(alpha=0.5, gamma=0.95)" in page7 and "BUDGET = 50_000" in page7
    assert act07.RECIPE == dict(alpha=0.5, gamma=0.95) and act07.BUDGET == 50_000
    page8 = _page("08_scaling_laws.py")
    assert "RECIPE = dict(alpha=0.5, gamma=0.95)" in page8 and act08.RECIPE == dict(alpha=0.5, gamma=0.95)
    assert "budgets = [10_000, 25_000, 50_000, 100_000, 250_000]" in page8
    # the fine grid covers every budget of the page where something crawls (all but 10k), with a seed count for each
    assert {25_000, 50_000, 100_000, 250_000} <= set(act08.BUDGETS) and set(act08.SEEDS_PER_BUDGET) == set(act08.BUDGETS)
    assert np.all(np.diff(np.log(act08.FINE_DECAYS)) < np.log(1.16))  # finer than the page's ×1.35
    page9 = _page("09_recipe_twist.py")
    assert "decays = np.unique(elementary.geomspace(5_000, 900_000, 14).astype(int))" in page9 and "BUDGET = 300_000" in page9
    assert np.array_equal(act09.DECAYS, np.unique(elementary.geomspace(5_000, 900_000, 14).astype(int)))
    page10 = _page("10_function_approximation.py")
    assert "DQN = dict(mdp=mdp, budget=BUDGET, seeds=seeds(7), hidden=(32, 32), gamma=0.99" in page10
    assert act10.BUDGET == 100_000 and act10.SETTINGS == dict(budget=100_000, hidden=(32, 32), gamma=0.99)
    # both DQNs' extra seeds start after the page's seven, and the one-hot control is the page's one-hot DQN
    assert 'agents.dqn(**DQN, features="one_hot")' in page10 and act10.EXTRA >= 23
    assert 'seeds(EXTRA, start=7)' in inspect.getsource(act10._more_seeds)
    assert 'evidence.load("dqn_one_hot_seeds")' in page10


def test_the_evidence_seeds_are_disjoint_from_the_pages():
    # the pages train seeds 0-9 (acts 8, 9), 0-6 (act 10's DQN) and 0-4 (act 7's loop); the build starts past them
    import inspect

    assert "start=10" in inspect.getsource(act08) and "start=10" in inspect.getsource(act09)
    assert "start=7" in inspect.getsource(act10) and "start=100" in inspect.getsource(act07)
