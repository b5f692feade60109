"""Tabular Q-learning with the DQN's replay (act 10's control)."""

import numpy as np
import pytest

from crawlerlib import agents, metrics, planning


def test_same_seed_same_run_and_a_run_depends_only_on_its_seed(small_mdp):
    a = agents.replay_q_learning(small_mdp, 3000, seeds=[0, 1], warmup=100)
    b = agents.replay_q_learning(small_mdp, 3000, seeds=[1], warmup=100)
    assert np.array_equal(a.rewards[1], b.rewards[0]) and np.array_equal(a.Q[1], b.Q[0])
    assert not np.array_equal(a.rewards[0], a.rewards[1])


def test_nothing_is_learned_before_the_warmup(small_mdp):
    runs = agents.replay_q_learning(small_mdp, 500, seeds=[0], warmup=500)
    assert not runs.Q.any() and runs.visits.sum() == 500


def test_replayed_updates_learn_the_rewards_of_every_stored_pair(small_mdp):
    # γ = 0 and α = 1: one replay of a pair sets Q to its (deterministic) reward; with 64 replays
    # every 2 steps, every stored pair is replayed many times over
    R = small_mdp.R
    runs = agents.replay_q_learning(small_mdp, 4000, seeds=[3], alpha=1.0, gamma=0.0, batch=64, train_every=2,
                                    warmup=10, epsilon=1.0)
    seen = runs.visits[0] > 0
    assert seen.sum() > 100 and np.allclose(runs.Q[0][seen], R[seen]) and not runs.Q[0][~seen].any()
    assert np.isclose(runs.rewards[0].sum(), (runs.visits[0] * R).sum())


def test_converges_to_q_star_on_a_small_mdp(chain):
    vi = planning.value_iteration(chain, gamma=0.9, tol=1e-12)
    runs = agents.replay_q_learning(chain, 20_000, seeds=[0], alpha=0.5, gamma=0.9, epsilon=1.0, warmup=10,
                                    target_sync=50)
    q_star = chain.R + 0.9 * vi.V[chain.T]
    assert np.allclose(runs.Q[0], q_star, atol=1e-3)


def test_replay_learns_the_cs188_gait_faster_than_plain_q_learning(small_mdp):
    # 8 replayed updates per real step: at 20k steps every replayed run crawls faster on average
    plain = agents.q_learning(small_mdp, 20_000, seeds=range(6), alpha=0.5, gamma=0.99)
    replayed = agents.replay_q_learning(small_mdp, 20_000, seeds=range(6), alpha=0.5, gamma=0.99)
    assert metrics.mean_velocity(replayed.rewards).min() > np.median(metrics.mean_velocity(plain.rewards))


@pytest.mark.parametrize("kwargs, name", [(dict(batch=0), "batch"), (dict(buffer=0), "buffer"), (dict(warmup=0), "warmup"),
                                          (dict(train_every=0), "train_every"), (dict(target_sync=0), "target_sync")])
def test_bad_arguments_raise(small_mdp, kwargs, name):
    with pytest.raises(ValueError, match=name):
        agents.replay_q_learning(small_mdp, 100, seeds=[0], **kwargs)
