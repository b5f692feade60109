import numpy as np
import pytest
from helpers import TinyMDP

from crawlerlib import agents, planning
from crawlerlib.agents import schedules


def test_same_seed_same_trace_other_seed_other_trace(small_mdp):
    a = agents.q_learning(small_mdp, 5000, seeds=[1, 2])
    b = agents.q_learning(small_mdp, 5000, seeds=[1, 2])
    assert np.array_equal(a.rewards, b.rewards) and np.array_equal(a.Q, b.Q)
    assert not np.array_equal(a.rewards[0], a.rewards[1])


def test_a_run_depends_only_on_its_seed(small_mdp, monkeypatch):
    together = agents.q_learning(small_mdp, 3000, seeds=[7, 3, 5])
    monkeypatch.setenv("CRAWLERLIB_WORKERS", "1")
    alone = agents.q_learning(small_mdp, 3000, seeds=[5])
    assert np.array_equal(together.rewards[2], alone.rewards[0])
    assert together.seeds.tolist() == [7, 3, 5]


def test_converges_to_q_star_on_a_small_mdp(chain):
    # pure exploration visits every pair often; a deterministic MDP then gives exact Q*
    runs = agents.q_learning(chain, 20_000, seeds=range(3), alpha=0.5, gamma=0.9, epsilon=schedules.constant(1.0))
    q_star = planning.value_iteration(chain, gamma=0.9, tol=1e-12).Q
    assert np.allclose(runs.Q, q_star, atol=1e-6)


def test_learns_to_crawl_on_the_cs188_grid(small_mdp):
    runs = agents.q_learning(small_mdp, 50_000, seeds=range(4), gamma=0.99)
    v_star = planning.max_mean_cycle(small_mdp)
    from crawlerlib import metrics

    assert (metrics.max_velocity(runs.rewards) > 0.5 * v_star).all()


def test_rewards_and_visits_are_consistent(small_mdp):
    runs = agents.q_learning(small_mdp, 4000, seeds=[0])
    assert runs.visits.sum() == 4000
    assert np.isin(runs.rewards, small_mdp.R).all()


def test_value_snapshots(small_mdp):
    runs = agents.q_learning(small_mdp, 1000, seeds=[0, 1], record_every=250)
    assert runs.values.shape == (2, 4, small_mdp.n_states)
    assert np.allclose(runs.values[:, -1], runs.Q.max(axis=2))


def test_epsilon_zero_is_greedy_with_random_ties():
    # two actions, both worth 0 forever: greedy with random ties picks both
    model = TinyMDP([[0, 0]], [[0.0, 0.0]])
    runs = agents.q_learning(model, 400, seeds=[0], epsilon=schedules.constant(0.0))
    assert set(runs.visits[0, 0]) != {0} and runs.visits[0, 0].min() > 100


@pytest.mark.parametrize("kwargs", [dict(exploration="boltzmann", tau=0.5), dict(exploration="count", beta=0.5),
                                    dict(exploration="ucb", c=1.0)])
def test_exploration_variants_are_reproducible(small_mdp, kwargs):
    a = agents.q_learning(small_mdp, 3000, seeds=[4], **kwargs)
    b = agents.q_learning(small_mdp, 3000, seeds=[4], **kwargs)
    assert np.array_equal(a.rewards, b.rewards)


def test_ucb_tries_every_action_of_a_state_before_repeating(small_mdp):
    runs = agents.q_learning(small_mdp, 5000, seeds=[0, 1], exploration="ucb", c=1.0)
    visits = runs.visits
    often = visits.sum(axis=2) >= 4
    assert (visits[often] >= 1).all()


def test_schedules_hit_their_ends_at_the_right_steps():
    lin = schedules.linear(1.0, 0.05, 100)
    assert lin(0) == 1.0 and lin(100) == pytest.approx(0.05) and lin(1000) == pytest.approx(0.05)
    assert lin(50) == pytest.approx(0.525)
    exp = schedules.exponential(1.0, 0.01, 100)
    assert exp(0) == 1.0 and exp(50) == pytest.approx(0.1) and exp(100) == pytest.approx(0.01)
    assert schedules.constant(0.3)(np.arange(5)).tolist() == [0.3] * 5


def test_alpha_schedules_are_accepted(small_mdp):
    runs = agents.q_learning(small_mdp, 2000, seeds=[0], alpha=schedules.linear(0.1, 0.9, 2000))
    assert runs.config["alpha"].kind == "linear"


@pytest.mark.parametrize("kwargs, name", [
    (dict(alpha=0.0), "alpha"), (dict(alpha=1.5), "alpha"), (dict(gamma=1.0), "gamma"), (dict(gamma=-0.1), "gamma"),
    (dict(budget=0), "budget"), (dict(eps_decay=0), "eps_decay"), (dict(seeds=[]), "seeds"), (dict(seeds=5), "seeds"),
    (dict(seeds=[1, 1]), "seeds"), (dict(exploration="greedy"), "exploration"), (dict(exploration="boltzmann"), "tau"),
    (dict(eps_start=2.0), "eps_start"), (dict(beta=-1.0, exploration="count"), "beta"), (dict(record_every=-1), "record_every"),
])
def test_bad_arguments_raise(small_mdp, kwargs, name):
    args = dict(mdp=small_mdp, budget=100, seeds=[0]) | kwargs
    with pytest.raises(ValueError, match=name):
        agents.q_learning(**args)


def test_bad_schedules_raise():
    with pytest.raises(ValueError, match="kind"):
        schedules.Schedule("cosine", 1.0, 0.0, 10)
    with pytest.raises(ValueError, match="length"):
        schedules.linear(1.0, 0.0, 0)
    with pytest.raises(ValueError, match="exponential"):
        schedules.exponential(1.0, 0.0, 10)


def test_reward_window_changes_learning_not_the_recorded_rewards(small_mdp):
    plain = agents.q_learning(small_mdp, 5000, seeds=[0], reward_window=1)
    shaped = agents.q_learning(small_mdp, 5000, seeds=[0], reward_window=20)
    assert not np.allclose(plain.Q, shaped.Q)
    assert np.isin(shaped.rewards, small_mdp.R).all()  # what is recorded is still the true Δx


def test_reward_window_of_one_is_plain_q_learning(small_mdp):
    a = agents.q_learning(small_mdp, 3000, seeds=[2])
    b = agents.q_learning(small_mdp, 3000, seeds=[2], reward_window=1)
    assert np.array_equal(a.Q, b.Q)


@pytest.mark.parametrize("workers", [1, 2, 3])
def test_segments_of_a_population_are_the_segments_of_its_runs(small_mdp, workers):
    from crawlerlib import seeding
    from crawlerlib.agents.qlearning import q_learning_segment, q_learning_segments
    from crawlerlib.parallel import new_stop_flag
    from crawlerlib.planning.stochastic import sampled_outcomes

    world = sampled_outcomes(small_mdp)
    T = small_mdp.T
    n, steps = 5, 700
    hyper = dict(alphas=[0.1, 0.5, 0.9, 0.3, 0.7], gammas=[0.9, 0.95, 0.99, 0.8, 0.5], epsilons=[0.0, 0.1, 0.5, 1.0, 0.2])
    batched = dict(Q=np.zeros((n, *T.shape)), N=np.zeros((n, *T.shape), dtype=np.int64), states=np.full(n, small_mdp.start),
                   rng=seeding.kernel_states(seeding.spawn(7, n)), rewards=np.zeros((n, 2 * steps)))
    single = {k: v.copy() for k, v in batched.items()}
    for lo in (0, steps):
        q_learning_segments(world, batched["states"], steps, **hyper, rng=batched["rng"], Q=batched["Q"], N=batched["N"],
                            rewards=batched["rewards"][:, lo:lo + steps], stop=new_stop_flag(), workers=workers)
        for j in range(n):
            single["states"][j] = q_learning_segment(
                world, int(single["states"][j]), steps, alpha=hyper["alphas"][j], gamma=hyper["gammas"][j],
                epsilon=hyper["epsilons"][j], rng=single["rng"][j], Q=single["Q"][j], N=single["N"][j],
                rewards=single["rewards"][j, lo:lo + steps])
    for key in batched:
        assert np.array_equal(batched[key], single[key]), key
    assert batched["rewards"].std() > 0
