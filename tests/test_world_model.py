"""The learned world model (appendix A3): inputs and targets, tables that converge to the true ones on the
pairs seen, imagined updates that solve the true model, and a learning loop that is reproducible per seed."""

import numpy as np
import pytest

from crawlerlib import CrawlerMDP, agents, planning
from crawlerlib.agents import world_model as wm

SMALL = CrawlerMDP(5, 7)


def _data(mdp, steps, seeds):
    walk = agents.q_learning(mdp, steps, seeds, epsilon=agents.schedules.constant(1.0))
    seen = walk.visits > 0
    counts, pairs = wm.training_pairs(seen)
    return seen, counts, pairs


def test_training_pairs_lists_each_runs_tried_pairs_in_order():
    seen = np.zeros((2, 3, 4), bool)
    seen[0, 0, 1] = seen[0, 2, 3] = seen[1, 1, 0] = True
    counts, pairs = wm.training_pairs(seen)
    assert counts.tolist() == [2, 1] and pairs[0, :2].tolist() == [1, 11] and pairs[1, 0] == 4


def test_inputs_and_targets_describe_each_pair():
    x = wm.model_inputs(SMALL)
    assert x.shape == (SMALL.n_states * 4, 6)
    row = 3 * 4 + 2  # state 3 = (arm 0, hand 3), action 2
    assert np.allclose(x[row], [-1.0, 0.0, 0, 0, 1, 0])
    model = wm.WorldModel(SMALL, [0])
    pairs = np.array([[row]])
    y = model.targets(pairs, SMALL.T.ravel()[pairs], SMALL.R.ravel()[pairs])
    (i, j), (i2, j2) = divmod(3, 7), divmod(int(SMALL.T[3, 2]), 7)
    assert np.allclose(y[0, 0], [i2 - i, j2 - j, SMALL.R[3, 2]], atol=1e-6)


def test_the_learned_tables_converge_to_the_true_ones_on_the_pairs_seen():
    seen, counts, pairs = _data(SMALL, 400, [0, 1])
    model = wm.WorldModel(SMALL, [0, 1])
    targets = model.targets(pairs, SMALL.T.ravel()[pairs], SMALL.R.ravel()[pairs])
    rngs = [np.random.default_rng(k) for k in range(2)]
    errors = []
    for _ in range(4):
        model.fit(pairs, targets, counts, 500, 64, rngs)
        T_hat, R_hat = model.tables()
        errors.append([wm.model_errors(SMALL, T_hat[k], R_hat[k], seen[k]) for k in range(2)])
    final = errors[-1]
    assert all(e["wrong_next_seen"] == 0.0 for e in final)
    assert all(e["reward_rmse_seen"] < 0.1 * np.abs(SMALL.R).max() for e in final)
    assert final[0]["reward_rmse_seen"] < errors[0][0]["reward_rmse_seen"]  # more training, closer
    assert ((T_hat >= 0) & (T_hat < SMALL.n_states)).all()  # rounded and clipped into range everywhere


def test_model_errors_are_zero_on_the_true_tables_and_refuse_other_shapes():
    seen = np.zeros(SMALL.T.shape, bool)
    seen[:3] = True
    e = wm.model_errors(SMALL, SMALL.T, SMALL.R, seen)
    assert e["wrong_next_seen"] == e["wrong_next_unseen"] == e["reward_rmse_unseen"] == 0.0
    assert e["share_seen"] == pytest.approx(3 / SMALL.n_states)
    with pytest.raises(ValueError, match="T_hat"):
        wm.model_errors(SMALL, SMALL.T[:2], SMALL.R, seen)


def test_imagined_updates_on_the_true_tables_solve_the_mdp():
    from crawlerlib.rng import seed_states

    Q = np.zeros(SMALL.T.shape)
    wm.imagined_updates(Q, SMALL.T, SMALL.R, 400_000, 0.5, 0.9, seed_states([0])[0])
    exact = planning.value_iteration(SMALL, gamma=0.9, tol=1e-10).Q
    assert np.abs(Q - exact).max() < 1e-3


def test_the_loop_is_reproducible_per_seed_and_records_its_rounds():
    a = wm.model_based(SMALL, 1200, [3, 4], round_steps=400, fit_steps=20, trust_seen=True)
    b = wm.model_based(SMALL, 1200, [4], round_steps=400, fit_steps=20, trust_seen=True)
    assert np.array_equal(a.rewards[1], b.rewards[0]) and np.array_equal(a.Q[1], b.Q[0])
    assert a.model["steps"] == [400, 800, 1200] and a.model["believed_v"].shape == (3, 2)
    d = wm.model_based(SMALL, 800, [0], use="dyna", round_steps=400, fit_steps=20)
    assert d.config["agent"] == "world_model_dyna" and np.abs(d.Q).sum() > 0


@pytest.mark.parametrize("kwargs, name", [(dict(use="dream"), "use"), (dict(round_steps=0), "round_steps"),
                                          (dict(epsilon=1.5), "epsilon"), (dict(imagined=-1), "imagined"),
                                          (dict(fit_steps=0), "fit_steps"), (dict(seeds=[1, 1]), "seeds"),
                                          (dict(trust_seen=1), "trust_seen"), (dict(hidden=(0,)), "hidden")])
def test_bad_arguments_raise(kwargs, name):
    call = dict(mdp=SMALL, budget=100, seeds=[0]) | kwargs
    with pytest.raises(ValueError, match=name):
        wm.model_based(**call)
    with pytest.raises(ValueError, match="slip"):
        wm.model_based(CrawlerMDP(5, 7, slip=0.1), 100, [0])
