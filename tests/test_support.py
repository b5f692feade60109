
import matplotlib.pyplot as plt
import numpy as np
import pytest

from crawlerlib import drawing, physics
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


def test_a_recap_has_three_to_five_points():
    from crawlerlib.course import recap

    text = recap(["one 1", "two 2", "three 3"])
    assert text.startswith("**Recap") and text.count("\n* ") == 3
    with pytest.raises(ValueError, match="3 to 5"):
        recap(["one", "two"])
    with pytest.raises(ValueError, match="points"):
        recap("a single string")
    with pytest.raises(ValueError, match="points"):
        recap(["fine", "", "also fine"])
