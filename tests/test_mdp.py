import numpy as np
import pytest

from crawlerlib import CrawlerMDP


@pytest.mark.parametrize("n_arm, n_hand", [(36, 52), (9, 13)])
def test_sizes_and_start(n_arm, n_hand):
    mdp = CrawlerMDP(n_arm, n_hand)
    assert mdp.n_states == n_arm * n_hand and mdp.n_actions == 4
    assert mdp.T.shape == mdp.R.shape == (n_arm * n_hand, 4)
    assert mdp.decode(mdp.start) == (n_arm // 2, n_hand // 2)


def test_the_study_resolution_has_1872_states(mdp):
    assert mdp.n_states == 1872 and mdp.n_states * mdp.n_actions == 7488


def test_encode_decode_round_trip(small_mdp):
    for s in range(small_mdp.n_states):
        assert small_mdp.encode(*small_mdp.decode(s)) == s
    i, j = small_mdp.decode(np.arange(small_mdp.n_states))
    assert (i * small_mdp.n_hand + j == np.arange(small_mdp.n_states)).all()


def test_actions_move_the_right_joint(mdp):
    i, j = 10, 20
    s = mdp.encode(i, j)
    assert mdp.decode(mdp.T[s, 0]) == (i + 1, j)
    assert mdp.decode(mdp.T[s, 1]) == (i - 1, j)
    assert mdp.decode(mdp.T[s, 2]) == (i, j + 1)
    assert mdp.decode(mdp.T[s, 3]) == (i, j - 1)


def test_moves_past_the_edge_stay_put_with_zero_reward(mdp):
    corner = mdp.encode(mdp.n_arm - 1, mdp.n_hand - 1)
    for a in (0, 2):
        assert mdp.step(corner, a) == (corner, 0.0)
    corner = mdp.encode(0, 0)
    for a in (1, 3):
        assert mdp.step(corner, a) == (corner, 0.0)


def test_tables_agree_with_the_continuous_simulation(small_mdp):
    for s in range(small_mdp.n_states):
        for a in range(4):
            s2, r = small_mdp.simulate(s, a)
            assert s2 == small_mdp.T[s, a]
            assert r == pytest.approx(small_mdp.R[s, a], abs=1e-12)


def test_tables_are_read_only(mdp):
    with pytest.raises(ValueError):
        mdp.R[0, 0] = 1.0


@pytest.mark.parametrize("kwargs, name", [({"n_arm": 1}, "n_arm"), ({"n_hand": 0}, "n_hand"), ({"n_arm": 3.5}, "n_arm")])
def test_bad_resolution_raises(kwargs, name):
    with pytest.raises(ValueError, match=name):
        CrawlerMDP(**kwargs)


def test_bad_state_and_action_raise(small_mdp):
    with pytest.raises(ValueError, match="action"):
        small_mdp.step(0, 4)
    with pytest.raises(ValueError, match="state"):
        small_mdp.step(small_mdp.n_states, 0)
    with pytest.raises(ValueError, match="i="):
        small_mdp.encode(9, 0)
    with pytest.raises(ValueError, match="s="):
        small_mdp.decode(np.array([-1, 2]))
