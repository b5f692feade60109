import numpy as np
import pytest
from helpers import TinyMDP

from crawlerlib import planning
from crawlerlib.agents.deep_q import FEATURES, MLP, Adam, ReplayBuffer, dqn, state_features


def _loss(net, x, targets):
    out, _ = net.forward(x)
    return 0.5 * np.sum((out - targets) ** 2)


def test_backward_matches_finite_differences():
    rngs = [np.random.default_rng(k) for k in range(2)]
    net = MLP((3, 5, 4, 2), rngs)
    for p in net.params[1::2]:
        p += rngs[0].normal(size=p.shape)  # non-zero biases so every ReLU is away from its kink
    x = rngs[1].normal(size=(2, 6, 3))
    targets = rngs[1].normal(size=(2, 6, 2))
    out, cache = net.forward(x)
    grads = net.backward(cache, out - targets)
    h = 1e-6
    for p, g in zip(net.params, grads):
        numeric = np.zeros_like(p)
        for idx in np.ndindex(p.shape):
            old = p[idx]
            p[idx] = old + h
            up = _loss(net, x, targets)
            p[idx] = old - h
            down = _loss(net, x, targets)
            p[idx] = old
            numeric[idx] = (up - down) / (2 * h)
        rel = np.abs(numeric - g) / np.maximum(1e-8, np.abs(numeric) + np.abs(g))
        assert rel.max() < 1e-6


def test_one_adam_step_by_hand():
    p = [np.array([[1.0, -2.0]])]
    g = [np.array([[0.5, 0.1]])]
    adam = Adam(p, lr=0.01, beta1=0.9, beta2=0.999, eps=1e-8)
    adam.step(p, g)
    m = 0.1 * g[0]
    v = 0.001 * g[0] ** 2
    m_hat, v_hat = m / (1 - 0.9), v / (1 - 0.999)
    expected = np.array([[1.0, -2.0]]) - 0.01 * m_hat / (np.sqrt(v_hat) + 1e-8)
    assert np.allclose(p[0], expected, rtol=0, atol=1e-12)


def test_replay_buffer_samples_stored_transitions_and_overwrites_the_oldest():
    buf = ReplayBuffer(n_nets=2, capacity=3)
    for t in range(5):  # transitions 0..4; the buffer keeps 2, 3, 4
        buf.add(np.array([t, 10 + t]), np.array([t % 2, 1]), np.array([float(t), 0.0]), np.array([t + 1, 11 + t]))
    assert buf.size == 3 and sorted(buf.states[0]) == [2, 3, 4]
    idx, (s, a, r, s2) = buf.sample(np.random.default_rng(0).random((2, 100)))
    assert set(s[0]) <= {2, 3, 4} and set(s[1]) <= {12, 13, 14}
    assert (s2[0] == s[0] + 1).all() and (r[0] == s[0]).all()


def test_target_network_changes_only_at_sync_steps(chain, monkeypatch):
    snapshots = []
    original = MLP.copy_params

    def spy(self):
        params = original(self)
        snapshots.append(params)
        return params

    monkeypatch.setattr(MLP, "copy_params", spy)
    runs = dqn(chain, 1000, seeds=[0], hidden=(8,), features="one_hot", target_sync=300, warmup=50, batch=8,
               implementation="numpy")
    assert runs.config["sync_steps"] == [300, 600, 900]
    assert len(snapshots) == 1 + 3  # the initial copy, then one per sync
    final_target = runs.model["target"]
    assert all(np.array_equal(a, b) for a, b in zip(final_target, snapshots[-1]))


@pytest.mark.parametrize("features", FEATURES)
def test_the_jitted_target_network_is_the_network_of_the_last_sync(small_mdp, features):
    """Training stopped at a sync step leaves θ⁻ = θ; one step later θ has moved and θ⁻ has not."""
    kwargs = dict(mdp=small_mdp, seeds=[0], hidden=(8,), features=features, target_sync=300, warmup=50, batch=8,
                  train_every=1, eps_decay=500, dtype=np.float64)  # the same schedule at both budgets
    at_sync, after = dqn(budget=900, **kwargs), dqn(budget=901, **kwargs)
    assert all(np.array_equal(a, b) for a, b in zip(at_sync.model["target"], at_sync.model["params"]))
    assert all(np.array_equal(a, b) for a, b in zip(after.model["target"], at_sync.model["target"]))
    assert not all(np.array_equal(a, b) for a, b in zip(after.model["params"], at_sync.model["params"]))


@pytest.mark.parametrize("features, window, loss", [("angles", 1, "huber"), ("one_hot", 10, "mse"),
                                                    ("angles", 50, "mse")])
def test_the_jitted_dqn_trains_the_numpy_dqn_s_networks(features, window, loss):
    """Same seeds, same random numbers: in float64 the two implementations take the same actions and end
    with the same networks, to rounding (the matrix products sum in different orders)."""
    from crawlerlib import CrawlerMDP

    kwargs = dict(mdp=CrawlerMDP(9, 13), budget=3000, seeds=[5, 6], hidden=(16, 8), features=features,
                  reward_window=window, loss=loss, warmup=200, target_sync=250, batch=16, lr=3e-3, dtype=np.float64)
    jitted, reference = dqn(implementation="numba", **kwargs), dqn(implementation="numpy", **kwargs)
    assert np.array_equal(jitted.rewards, reference.rewards)
    assert np.allclose(jitted.Q, reference.Q, rtol=0, atol=1e-9) and np.ptp(jitted.Q) > 0.1
    for a, b in zip(jitted.model["params"], reference.model["params"]):
        assert np.allclose(a, b, rtol=0, atol=1e-9)
    for a, b in zip(jitted.model["target"], reference.model["target"]):
        assert np.allclose(a, b, rtol=0, atol=1e-9)


def test_the_jitted_dqn_in_float32_learns_what_the_float64_one_learns():
    from crawlerlib import CrawlerMDP

    kwargs = dict(mdp=CrawlerMDP(9, 13), budget=4000, seeds=[1], hidden=(16,), warmup=200, target_sync=250)
    single, double = dqn(dtype=np.float32, **kwargs), dqn(dtype=np.float64, **kwargs)
    assert single.Q.dtype == np.float32 and double.Q.dtype == np.float64
    assert np.allclose(single.Q, double.Q, rtol=0, atol=1e-2 * np.abs(double.Q).max())


def test_dqn_learns_a_small_mdp_with_known_q_star(chain):
    runs = dqn(chain, 6000, seeds=[0, 1], hidden=(16,), features="one_hot", lr=5e-3, gamma=0.9, target_sync=200,
               warmup=100, batch=32, loss="mse", dtype=np.float64)
    q_star = planning.value_iteration(chain, gamma=0.9, tol=1e-12).Q
    for k in range(2):
        assert (np.argmax(runs.Q[k], axis=1) == np.argmax(q_star, axis=1)).all()
        assert np.allclose(runs.Q[k], q_star, rtol=0.1, atol=0.1)


def test_dqn_is_reproducible_by_seed(small_mdp):
    a = dqn(small_mdp, 1500, seeds=[3, 4], hidden=(8,), warmup=100)
    b = dqn(small_mdp, 1500, seeds=[3, 4], hidden=(8,), warmup=100)
    alone = dqn(small_mdp, 1500, seeds=[4], hidden=(8,), warmup=100)
    assert np.array_equal(a.rewards, b.rewards) and not np.array_equal(a.rewards[0], a.rewards[1])
    assert np.array_equal(a.rewards[1], alone.rewards[0])


def test_features():
    from crawlerlib import CrawlerMDP

    phi = state_features(CrawlerMDP(9, 13))
    assert phi.shape == (117, 2) and phi.min() == -1 and phi.max() == 1
    assert state_features(CrawlerMDP(9, 13), "one_hot").shape == (117, 117)


@pytest.mark.parametrize("kwargs, name", [
    (dict(budget=0), "budget"), (dict(seeds=[]), "seeds"), (dict(lr=0), "lr"), (dict(batch=0), "batch"),
    (dict(target_sync=0), "target_sync"), (dict(gamma=1.0), "gamma"), (dict(loss="l1"), "loss"),
    (dict(features="pixels"), "features"), (dict(hidden=(0,)), "hidden"), (dict(reward_window=0), "reward_window"),
    (dict(implementation="torch"), "implementation"),
])
def test_bad_arguments_raise(small_mdp, kwargs, name):
    with pytest.raises(ValueError, match=name):
        dqn(**(dict(mdp=small_mdp, budget=10, seeds=[0]) | kwargs))


def test_angle_features_need_a_crawler():
    with pytest.raises(ValueError, match="angles"):
        state_features(TinyMDP([[0, 0]], [[0.0, 0.0]]))


def test_mlp_rejects_bad_sizes():
    with pytest.raises(ValueError, match="sizes"):
        MLP((3,), [np.random.default_rng(0)])
    assert FEATURES == ("angles", "one_hot")


def test_one_hot_mlp_is_the_mlp_on_one_hot_vectors_and_its_sparse_gradient_the_dense_one():
    from crawlerlib.agents.deep_q import OneHotMLP

    rngs = [np.random.default_rng(k) for k in range(2)]
    dense, sparse = MLP((6, 5, 3), rngs), OneHotMLP((6, 5, 3), rngs)
    sparse.params = [p.copy() for p in dense.params]
    for p in dense.params[1::2]:
        p += 0.3
    sparse.params = [p.copy() for p in dense.params]
    states = np.array([[0, 2, 2, 5], [1, 1, 3, 0]])  # repeated states within a batch
    d_out = np.random.default_rng(9).normal(size=(2, 4, 3))
    out_d, cache_d = dense.forward(np.eye(6)[states])
    out_s, cache_s = sparse.forward(states)
    assert np.allclose(out_d, out_s)
    g_d, g_s = dense.backward(cache_d, d_out), sparse.backward(cache_s, d_out)
    assert np.allclose(g_s[0].dense(dense.params[0].shape), g_d[0])
    assert all(np.allclose(a, b) for a, b in zip(g_d[1:], g_s[1:]))


def test_lazy_adam_is_adam_when_every_row_has_a_gradient_and_leaves_other_rows_alone():
    from crawlerlib.agents.deep_q import SparseRows

    rng = np.random.default_rng(1)
    W = rng.normal(size=(1, 3, 2))
    dense_p, lazy_p = [W.copy()], [W.copy()]
    dense_opt, lazy_opt = Adam(dense_p, lr=0.05), Adam(lazy_p, lr=0.05)
    for _ in range(3):
        index = np.array([[0, 1, 2, 1]])
        values = rng.normal(size=(1, 4, 2))
        g = SparseRows(index, values)
        dense_opt.step(dense_p, [g.dense(W.shape)])
        lazy_opt.step(lazy_p, [g])
    assert np.allclose(dense_p[0], lazy_p[0])
    lazy_opt.step(lazy_p, [SparseRows(np.array([[0]]), np.ones((1, 1, 2)))])
    assert np.array_equal(lazy_p[0][0, 1:], dense_p[0][0, 1:])  # rows 1 and 2 had no gradient: untouched



def test_the_jitted_adam_flushes_a_vanishing_first_moment_and_the_parameters_do_not_notice():
    from crawlerlib.agents._mlp_kernel import adam_update

    rng = np.random.default_rng(0)
    theta = rng.normal(size=64).astype(np.float32)
    m = np.full(64, 1.25e-38, np.float32)  # no gradient this step: 0.9 m falls below float32's smallest normal
    v = rng.uniform(1e-12, 1e-6, 64).astype(np.float32)
    grad = np.zeros(64, np.float32)
    m_plain = (0.9 * m.astype(np.float64)).astype(np.float32)  # what Adam without the flush would store
    assert (m_plain != 0).all() and (np.abs(m_plain) < np.finfo(np.float32).tiny).all()
    v_plain = (0.999 * v.astype(np.float64)).astype(np.float32)
    theta_plain = (theta - 1e-3 * m_plain.astype(np.float64) / (np.sqrt(v_plain) + 1e-8)).astype(np.float32)
    before = theta.copy(), m.copy(), v.copy()
    adam_update(theta, grad, m, v, 8, 56, 0.9, 0.999, 1e-3, 1e-8)
    inside = slice(8, 56)
    assert (m[inside] == 0).all()
    np.testing.assert_array_equal(theta[inside], theta_plain[inside])
    np.testing.assert_array_equal(v[inside], v_plain[inside])
    for after, original in zip((theta, m, v), before):  # outside [lo, hi) nothing moves
        np.testing.assert_array_equal(np.r_[after[:8], after[56:]], np.r_[original[:8], original[56:]])
