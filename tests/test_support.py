import json

import matplotlib.pyplot as plt
import numpy as np
import pytest

from crawlerlib import claims, drawing, physics
from crawlerlib.agents._parallel import run_all


def test_drawn_tip_never_goes_below_ground_and_keeps_its_distance(mdp):
    for s in range(0, mdp.n_states, 7):
        theta, phi = mdp.angles(s)
        p = drawing.robot_points(theta, phi, x=10.0)
        x, y = physics.tip_position(theta, phi)
        assert p["tip"][1] >= -1e-9
        assert np.hypot(*(p["tip"] - [10.0, 0.0])) == pytest.approx(np.hypot(x, y))
        assert (p["tilt"] > 0) == (y < 0)


def test_artist_updates_in_place(mdp):
    fig, ax = plt.subplots()
    artist = drawing.draw_crawler(ax, mdp)
    before = np.array(artist.hand.get_xydata())
    n_lines = len(ax.lines)
    artist.update(mdp.T[mdp.start, 3], x=5.0)
    assert len(ax.lines) == n_lines
    assert not np.allclose(before, artist.hand.get_xydata())
    plt.close(fig)


def test_claim_registry_round_trips(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    check = claims.ClaimCheck(act=3, title="First contact")
    check.add("C3.1", "peak after 30k", "0.38", "0.06", claims.FAILS, note="stuck below the cliff")
    check.add("C1.2", "R-MAX", "100 %", "—", claims.LATER + " (act 14)")
    saved = json.loads(check.save().read_text())
    assert saved["3"]["act"] == 3 and [c["claim_id"] for c in saved["3"]["claims"]] == ["C3.1", "C1.2"]
    assert "❌ does not hold" in check.markdown() and "stuck below the cliff" in check.markdown()
    other = claims.ClaimCheck(act=11, title="The reckoning")
    other.add("C11.5", "16-step cycle", "16", "16", claims.HOLDS)
    other.save()
    check.save()  # saving an act again replaces its rows, it does not duplicate them
    rows = claims.all_claims()
    assert [(r["act"], r["claim_id"]) for r in rows] == [(3, "C3.1"), (3, "C1.2"), (11, "C11.5")]
    table = claims.registry_table(expected=[3, 11, 15])
    assert table.count("| 3 | **C3") == 1 and "| 11 | **C11.5**" in table and "Not yet run:** act 15" in table
    assert claims.verdict_counts() == {claims.FAILS: 1, claims.LATER: 1, claims.HOLDS: 1}
    with pytest.raises(ValueError, match="verdict"):
        check.add("C0", "x", 1, 1, "fine")


def test_empty_registry_says_so(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    assert claims.all_claims() == [] and "No act" in claims.registry_table()


def test_within():
    assert claims.within(0.41, 0.411, 0.01) and not claims.within(0.06, 0.38, 0.2)


def test_run_all_runs_everything_and_reraises():
    done = []
    run_all(done.append, 5, workers=2)
    assert sorted(done) == list(range(5))

    def fail(k):
        if k == 3:
            raise RuntimeError("run 3 failed")

    with pytest.raises(RuntimeError, match="run 3"):
        run_all(fail, 5, workers=2)


def test_map_processes_matches_a_plain_loop(small_mdp):
    from crawlerlib.agents import map_processes, q_learning

    calls = [dict(mdp=small_mdp, budget=2000, seeds=[k]) for k in range(3)]
    parallel = map_processes(q_learning, calls, workers=2)
    serial = [q_learning(**c) for c in calls]
    assert all(np.array_equal(p.rewards, s.rewards) for p, s in zip(parallel, serial))
