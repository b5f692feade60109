"""crawlerlib.course.evidence: computed once, read back only by the code and seeds that computed it."""

import inspect
import json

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
    from pathlib import Path

    from crawlerlib.course.evidence import act05

    page = next((Path(__file__).resolve().parents[1] / "notebooks").glob("05_*.py")).read_text()
    assert "BUDGET = 50_000" in page and act05.BUDGET2 == 50_000
    bounds = {"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}
    assert '{"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}' in page and act05.BOUNDS2 == bounds
    assert "n_init=10, n_iter=30" in page and "n_init=10, n_iter=30" in inspect.getsource(act05.search2)
    # the page's three searches evaluate seeds 0-2 and 60-65; the build's start at 400
    assert "seeds(3, start=400 + 3 * k)" in inspect.getsource(act05.search2) and act05.N_EXTRA2 >= 5
