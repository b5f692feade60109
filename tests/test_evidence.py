"""crawlerlib.course.evidence: computed once, read back only by the code and seeds that computed it."""

import inspect
import json
from pathlib import Path

import pytest

from crawlerlib.course import evidence


@pytest.fixture
def counted(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    monkeypatch.delenv("CRAWLERLIB_SEED_BASE", raising=False)
    calls = []

    def experiment():
        from crawlerlib import seeds

        calls.append(1)
        return {"seeds": list(seeds(3))}

    monkeypatch.setitem(evidence.REGISTRY, "tiny", evidence.Evidence("tiny", 3, "three seeds", experiment))
    return calls, tmp_path


def test_evidence_is_computed_once_and_read_back(counted):
    calls, root = counted
    assert evidence.load("tiny") == {"seeds": [0, 1, 2]} and len(calls) == 1  # no file yet: computed in the cell
    assert evidence.load("tiny") == {"seeds": [0, 1, 2]} and len(calls) == 1  # read back
    stored = json.loads((root / "build" / "evidence" / "tiny.json").read_text())
    assert stored["fingerprint"] == evidence.fingerprint("tiny") and stored["data"] == {"seeds": [0, 1, 2]}


def test_a_stale_file_is_never_read(counted, monkeypatch):
    calls, root = counted
    evidence.compute("tiny")
    path = root / "build" / "evidence" / "tiny.json"
    record = json.loads(path.read_text())
    path.write_text(json.dumps(record | {"fingerprint": "other code", "data": {"seeds": "stale"}}))
    assert evidence.load("tiny") == {"seeds": [0, 1, 2]} and len(calls) == 2
    path.write_text("not json")
    assert evidence.load("tiny") == {"seeds": [0, 1, 2]} and len(calls) == 3


def test_another_seed_base_has_its_own_evidence(counted, monkeypatch):
    calls, root = counted
    evidence.load("tiny")
    monkeypatch.setenv("CRAWLERLIB_SEED_BASE", "10000")
    assert evidence.load("tiny") == {"seeds": [10000, 10001, 10002]} and len(calls) == 2
    assert evidence.fingerprint("tiny") != json.loads((root / "build" / "evidence" / "tiny.json").read_text())["fingerprint"]


def test_names_are_declared_once_and_unknown_names_refused(counted):
    with pytest.raises(ValueError, match="declared already"):
        evidence.declare("tiny", 3, "again")(lambda: {})
    with pytest.raises(ValueError, match="name="):
        evidence.load("no_such_experiment")
    with pytest.raises(ValueError, match="identifier"):
        evidence.declare("not a name", 3, "x")
    assert "tiny" in evidence.names()


def test_act5_2d_searches_are_the_pages_search_on_their_own_seeds():
    from crawlerlib.course.evidence import act05

    page = next((Path(__file__).resolve().parents[1] / "notebooks").glob("05_*.py")).read_text()
    assert "BUDGET = 50_000" in page and act05.BUDGET2 == 50_000
    bounds = {"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}
    assert '{"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}' in page and act05.BOUNDS2 == bounds
    assert "n_init=10, n_iter=30" in page and "n_init=10, n_iter=30" in inspect.getsource(act05.search2)
    # the page's three searches evaluate seeds 0-2 and 60-65; the build's start at 400
    assert "seeds(3, start=400 + 3 * k)" in inspect.getsource(act05.search2) and act05.N_EXTRA2 >= 5


def test_the_eps_greedy_baseline_evidence_trains_the_line_ups_agent_on_disjoint_seeds():
    from crawlerlib import experiments
    from crawlerlib.course.evidence import a2, act12

    assert "eps_greedy_more_seeds" in evidence.names() and evidence.REGISTRY["eps_greedy_more_seeds"].act == 12
    baseline = experiments.FULL_ARC[0]
    assert a2.Q_RECIPE == act12.EPS_RECIPE == baseline.kwargs == experiments.RECIPE  # the course layer's copies of it
    assert act12.EPS_RUNS["100k"] == dict(budget=baseline.budget)
    assert act12.EPS_RUNS["1m_fixed"]["eps_decay"] == 0.6 * baseline.budget  # the 100k run's decay, for 1M steps
    assert "seeds(EPS_EXTRA, start=100)" in inspect.getsource(act12._eps_greedy) and act12.EPS_EXTRA >= 30


def test_a2_evidence_adds_disjoint_seeds_of_every_agent_the_page_compares():
    from crawlerlib.course.evidence import a2

    assert evidence.REGISTRY["a2_more_seeds"].act == "A2" and a2.EXTRA >= 30
    page = Path(__file__).parents[1].joinpath("notebooks", "A2_policy_gradients.py").read_text()
    # the page's sweep and evaluation seeds (500-502 and 0-9) are not the build's (100 on)
    assert "tuning, evaluation = seeds(3, start=500), seeds(10)" in page and a2.TUNING_SEEDS == dict(n=3, start=500)
    assert "seeds(EXTRA, start=100)" in inspect.getsource(a2._a2_more_seeds)
    assert 'more_a2["best_lr"] == best_lr' in page  # the page refuses runs at step sizes its sweep did not pick


def test_a3_evidence_runs_the_appendix_agents():
    from crawlerlib.course.evidence import a3

    page = next((Path(__file__).resolve().parents[1] / "notebooks").glob("A3_*.py")).read_text()
    assert "BUDGET = 24_000" in page and a3.BUDGET == 24_000
    source = inspect.getsource(a3._a3_more_seeds)
    for agent in ('"plan"', '"rmax"', '"dyna"', '"q_learning"', '"dqn"'):
        assert agent in source
    assert a3.DYNA["use"] == "dyna" and {k: v for k, v in a3.DYNA.items() if k != "use"} == {
        k: v for k, v in a3.PLAN.items() if k != "use"}


def test_act14_evidence_trains_the_line_ups_dyna_and_r_max_agents_on_seeds_the_page_does_not_use():
    from crawlerlib import experiments
    from crawlerlib.course.evidence import act14

    for key, method in zip(act14.DYNA_SETTINGS, experiments.FULL_ARC[3:5]):
        assert act14.DYNA_SETTINGS[key] == method.kwargs and act14.BUDGET == method.budget
    rmax = experiments.FULL_ARC[6]
    assert rmax.agent == "r_max" and act14.RMAX_SETTINGS == rmax.kwargs and act14.RMAX_BUDGET == rmax.budget
    assert evidence.REGISTRY["rmax_more_seeds"].act == 14 and act14.RMAX_EXTRA >= 140
    # the page trains R-MAX on seeds 0-9 and 100-149; the build's start at 150
    page = Path(__file__).parents[1].joinpath("notebooks", "14_full_arc.py").read_text()
    assert "seeds(25, start=125)" in page and "seeds(RMAX_EXTRA, start=150)" in inspect.getsource(act14._rmax)
