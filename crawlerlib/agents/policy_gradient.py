"""Policy-gradient agents in NumPy (for appendix A2): REINFORCE with a baseline and PPO.

The policy is a softmax over a linear function of the state's features,
π(a | s) = softmax(φ(s)ᵀθ)_a, with φ one-hot (a table in disguise) or Gaussian bumps over the two
joint angles (neighbouring states share what they learn). The pieces, each tested against finite
differences or a direct formula:

* :func:`policy_probabilities` and :func:`log_policy_gradient`: ∇_θ log π(a|s) = φ(s) (e_a − π(·|s))ᵀ;
* :func:`reinforce_gradient`: mean_t ∇ log π(a_t|s_t) (G_t − b(s_t)) (Williams 1992);
* :func:`advantages_gae`: generalised advantage estimation, A_t = Σ_k (γλ)^k δ_{t+k} (Schulman et al. 2016);
* :func:`ppo_objective` and :func:`ppo_gradient`: the clipped surrogate
  mean_t min(ρ_t A_t, clip(ρ_t, 1 − ε, 1 + ε) A_t), ρ_t = π_θ(a_t|s_t) / π_old(a_t|s_t) (Schulman et al. 2017).

The crawler never ends, so both agents learn from consecutive segments of ``horizon`` steps; REINFORCE's
returns are truncated at the segment's end, PPO bootstraps them with its value estimate.

Every product of a dense feature matrix is :mod:`crawlerlib.products`' fixed-order sum (BLAS's kernels
differ from one CPU to the next, and a learning run amplifies the difference), and exp and log are
fdlibm's (:mod:`crawlerlib.elementary`). One-hot features of a large MDP are kept sparse: each row has
a single 1, so its products are exact whatever the order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse

from .. import _validate, elementary
from .._numba import jit
from ..constraints import Interval, Options
from ..elementary import fast_exp, fast_exp_scalar, fast_log
from ..products import matmul, matmul_tn
from ..progress import progress_bar
from ..rng import seed_states, uniform
from ._core import Runs, check_memory, prepare
from .spec import Hyperparameters, agent, discount, hyperparameter

FEATURES = ("one_hot", "angles")


def policy_features(mdp, kind: str = "one_hot", bumps: int = 6) -> np.ndarray:
    """φ(s) of every state, (n_states, d): one-hot, or ``bumps`` × ``bumps`` Gaussian bumps over the angles."""
    n_states = np.shape(mdp.R)[0]
    kind = _validate.choice("features", kind, FEATURES)
    if kind == "one_hot":
        check_memory(8.0 * n_states * n_states, f"features='one_hot' for {n_states} states (an {n_states} × {n_states} array)")
        return np.eye(n_states)
    if not hasattr(mdp, "decode"):
        raise ValueError("features='angles' needs an MDP with n_arm, n_hand and decode (a CrawlerMDP)")
    bumps = _validate.integer("bumps", bumps, low=2, high=50)
    i, j = mdp.decode(np.arange(n_states))
    x, y = i / (mdp.n_arm - 1), j / (mdp.n_hand - 1)
    centres = np.linspace(0, 1, bumps)
    width = 1.0 / (bumps - 1)
    gx = elementary.exp(-0.5 * ((x[:, None] - centres[None, :]) / width) ** 2)
    gy = elementary.exp(-0.5 * ((y[:, None] - centres[None, :]) / width) ** 2)
    return (gx[:, :, None] * gy[:, None, :]).reshape(n_states, -1)


def features_times(phi, weights):
    """φ w for feature rows ``phi`` (n, d, dense or sparse one-hot) and ``weights`` (d,) or (d, k)."""
    if sparse.issparse(phi):
        return np.asarray(phi @ weights)
    weights = np.asarray(weights, dtype=float)
    if weights.ndim == 1:
        return matmul(phi, weights[:, None])[:, 0]
    return matmul(phi, weights)


def features_transpose_times(phi, values):
    """φᵀ v (d,) or (d, k): each feature's sum over the rows, for ``values`` (n,) or (n, k)."""
    if sparse.issparse(phi):
        return np.asarray(phi.T @ values)
    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        return matmul_tn(phi, values[:, None])[:, 0]
    return matmul_tn(phi, values)


@jit
def _softmax_rows(logits):
    """Each row of ``logits`` (n, k) replaced, in place, by its softmax: e^(x − max) / Σ e^(x − max).

    The exponentials are fdlibm's; each row's sum is added left to right, the order of NumPy's
    ``e.sum(axis=-1)`` on rows of fewer than 8 entries (every action set of the course); a NaN logit
    makes its row NaN.
    """
    for i in range(logits.shape[0]):
        row = logits[i]
        top = row[0]
        for j in range(1, row.shape[0]):
            if row[j] > top or row[j] != row[j]:
                top = row[j]
                if top != top:
                    break
        total = 0.0
        for j in range(row.shape[0]):
            row[j] = fast_exp_scalar(row[j] - top)
            total += row[j]
        for j in range(row.shape[0]):
            row[j] = row[j] / total


def policy_probabilities(theta, phi):
    """π(·|s) for feature rows ``phi`` (n, d) and weights ``theta`` (d, n_actions): (n, n_actions)."""
    logits = np.ascontiguousarray(features_times(phi, theta), dtype=float)  # a new array: softmaxed in place
    if logits.ndim != 2:
        raise ValueError(f"theta of shape {np.shape(theta)} and phi of shape {np.shape(phi)} are invalid: expected phi "
                         "(n, d) and theta (d, n_actions)")
    _softmax_rows(logits)
    return logits


def log_policy_gradient(theta, phi_s, a):
    """∇_θ log π(a|s) = φ(s) (e_a − π(·|s))ᵀ, shape of ``theta``."""
    p = policy_probabilities(theta, phi_s[None, :])[0]
    e = np.zeros_like(p)
    e[a] = 1.0
    return np.outer(phi_s, e - p)


def discounts(gamma: float, n: int) -> np.ndarray:
    """γ^t for t = 0 … n − 1, by repeated multiplication (one fixed order: the same bits everywhere)."""
    return np.cumprod(np.r_[1.0, np.full(max(n - 1, 0), float(gamma))])[:n]


@jit
def _backward_sums(terms, factor, out):
    """out[t] = terms[t] + factor · out[t + 1], from the end (out past the end is 0)."""
    running = 0.0
    for t in range(terms.shape[0] - 1, -1, -1):
        running = terms[t] + factor * running
        out[t] = running


def discounted_returns(rewards, gamma: float):
    """G_t = Σ_{k ≥ 0} γ^k r_{t+k} within the segment (truncated at its end), as G_t = r_t + γ G_{t+1}."""
    rewards = np.ascontiguousarray(rewards, dtype=float)
    G = np.zeros(len(rewards))
    _backward_sums(rewards, float(gamma), G)
    return G


def reinforce_gradient(theta, phis, actions, returns, baselines):
    """mean_t ∇ log π(a_t|s_t) (G_t − b_t): the gradient of the surrogate mean_t log π(a_t|s_t) (G_t − b_t)."""
    p = policy_probabilities(theta, phis)
    onehot = np.zeros_like(p)
    onehot[np.arange(len(actions)), actions] = 1.0
    weights = (np.asarray(returns) - np.asarray(baselines))[:, None] * (onehot - p)
    return features_transpose_times(phis, weights) / len(actions)


def advantages_gae(rewards, values, next_value: float, gamma: float, lam: float):
    """A_t = Σ_k (γλ)^k δ_{t+k}, δ_t = r_t + γ V(s_{t+1}) − V(s_t), with V(s_H) = ``next_value``."""
    values = np.asarray(values, dtype=float)
    following = np.r_[values[1:], next_value]
    deltas = np.ascontiguousarray(np.asarray(rewards) + gamma * following - values, dtype=float)
    A = np.zeros(len(deltas))
    _backward_sums(deltas, gamma * lam, A)  # A_t = δ_t + γλ A_{t+1}
    return A


def _ratios(theta, old_log_prob, phis, actions):
    p = policy_probabilities(theta, phis)
    return p, fast_exp(fast_log(p[np.arange(len(actions)), actions]) - old_log_prob)


def ppo_objective(theta, old_log_prob, phis, actions, advantages, clip: float = 0.2) -> float:
    """mean_t min(ρ_t A_t, clip(ρ_t, 1 − ε, 1 + ε) A_t)."""
    _, rho = _ratios(theta, old_log_prob, phis, actions)
    A = np.asarray(advantages)
    return float(np.mean(np.minimum(rho * A, np.clip(rho, 1 - clip, 1 + clip) * A)))


def ppo_gradient(theta, old_log_prob, phis, actions, advantages, clip: float = 0.2):
    """∇_θ of :func:`ppo_objective`: A_t ρ_t ∇ log π(a_t|s_t) where the unclipped term is the minimum, else 0."""
    p, rho = _ratios(theta, old_log_prob, phis, actions)
    A = np.asarray(advantages)
    active = rho * A <= np.clip(rho, 1 - clip, 1 + clip) * A  # the clipped branch is constant in θ
    onehot = np.zeros_like(p)
    onehot[np.arange(len(actions)), actions] = 1.0
    weights = (active * A * rho)[:, None] * (onehot - p)
    return features_transpose_times(phis, weights) / len(actions)


def _check(mdp, budget, seeds, features):
    setup = prepare(mdp, budget, seeds, firm_floor="the policy-gradient agents")
    T, R, start, seeds = setup.T, setup.R, setup.start, setup.seeds
    n_states = T.shape[0]
    sparse_one_hot = features == "one_hot" and n_states > 512  # φᵀ·w then costs a segment's length, not |S|²
    width = n_states if features == "one_hot" else 36  # the angles' 6 × 6 bumps
    phi_bytes = n_states * 16.0 if sparse_one_hot else n_states * width * 8.0
    # the runs' rewards and logits, the features, and each segment's policy over every state
    setup.check_memory(budget * 16.0 + T.size * 8.0, f"budget={budget} with {len(seeds)} seeds and features={features!r} for "
                       f"{n_states} states", shared=phi_bytes + width * T.shape[1] * 32.0 + T.size * 32.0)
    if sparse_one_hot:  # the rows of np.eye, stored sparse (below ~500 states dense is faster)
        phi = sparse.identity(n_states, format="csr")
    else:
        phi = policy_features(mdp, features)
    return T, R, start, seeds, phi


@jit
def _segment(T, R, cumulative, s, horizon, rng, states, actions, rewards):
    """Walk ``horizon`` steps of the fixed policy whose cumulative action probabilities per state are
    ``cumulative``, filling the three arrays; return the state reached."""
    n_actions = cumulative.shape[1]
    for t in range(horizon):
        u = uniform(rng)
        a = 0
        while a < n_actions - 1 and u >= cumulative[s, a]:
            a += 1
        states[t], actions[t], rewards[t] = s, a, R[s, a]
        s = T[s, a]
    return s


def _train(T, R, start, budget, seeds, horizon, phi, update, config, progress: bool, rates) -> Runs:
    """Run every seed on consecutive segments; ``update(theta, w, phi_states, actions, rewards, phi_end)``
    changes the policy weights θ and the value weights w in place after each segment.

    θ is fixed within a segment, so the policy of every state is computed once per segment and the
    walk itself is a jitted loop; the updates are a few small matrix products per segment. ``rates``
    names the step sizes of θ and of w, blamed if either diverges.
    """
    rewards_all, logits = np.zeros((len(seeds), budget)), np.zeros((len(seeds),) + T.shape)
    rngs = seed_states(seeds)
    states, actions = np.empty(min(horizon, budget), np.int64), np.empty(min(horizon, budget), np.int64)
    bar = progress_bar(progress, len(seeds) * budget, config["agent"], "step")
    try:
        for k in range(len(seeds)):
            theta, w, s = np.zeros((phi.shape[1], T.shape[1])), np.zeros(phi.shape[1]), start
            for lo in range(0, budget, horizon):
                steps = min(horizon, budget - lo)
                cumulative = np.cumsum(policy_probabilities(theta, phi), axis=1)
                s = _segment(T, R, cumulative, s, steps, rngs[k], states, actions, rewards_all[k, lo:lo + steps])
                update(theta, w, phi[states[:steps]], actions[:steps], rewards_all[k, lo:lo + steps], phi[[s]])
                _check_finite(theta, w, rates, config)
                bar.update(steps)
            logits[k] = features_times(phi, theta)
    finally:  # on Ctrl-C too: the bar's line is finished before anything else is printed
        bar.close()
    return Runs(rewards_all, logits, np.zeros(logits.shape, np.int64), seeds, np.zeros((len(seeds), 0, T.shape[0])),
                       config)


def _check_finite(theta, w, rates, config) -> None:
    """Refuse a run whose weights have diverged, naming the step size to lower (w's first: it feeds θ's)."""
    for name, weights in ((rates[1], w), (rates[0], theta)):
        if not np.isfinite(weights).all():
            raise ValueError(f"{name}={config[name]!r} is invalid: the {'value' if weights is w else 'policy'} weights "
                             "diverged to NaN or infinity during training (lower it)")


def _features():
    return hyperparameter("one_hot", Options(FEATURES))


def _step_size(default, low_open=True):
    return hyperparameter(default, Interval(float, 0.0, None, closed="right" if low_open else "both"))


def _horizon(default):  # a budget shorter than a segment is one short segment
    return hyperparameter(default, Interval(int, 2))


@dataclass(frozen=True, kw_only=True)
class Reinforce(Hyperparameters):
    """REINFORCE's hyperparameters: the ``features`` φ, the policy's step size ``lr`` (> 0), the
    baseline's ``baseline_lr`` (≥ 0), the segment length ``horizon`` (≥ 2) and the discount ``gamma``."""

    features: str = _features()
    lr: float = _step_size(0.5)
    baseline_lr: float = _step_size(0.1, low_open=False)
    horizon: int = _horizon(200)
    gamma: float = discount()


@dataclass(frozen=True, kw_only=True)
class PPO(Hyperparameters):
    """PPO's hyperparameters: ``features``, ``lr``, ``value_lr`` and ``horizon`` as for :class:`Reinforce`
    (``value_lr`` the value function's), ``epochs`` gradient steps per segment, the ``clip`` ε in (0, 1),
    the discount ``gamma`` and GAE's ``lam`` in [0, 1]."""

    features: str = _features()
    lr: float = _step_size(0.5)
    value_lr: float = _step_size(0.1, low_open=False)
    horizon: int = _horizon(256)
    epochs: int = hyperparameter(4, Interval(int, 1, 1000))
    clip: float = hyperparameter(0.2, Interval(float, 0.0, 1.0, closed="neither"))
    gamma: float = discount()
    lam: float = hyperparameter(0.95, Interval(float, 0.0, 1.0))


@agent(Reinforce)
def reinforce(mdp, budget: int, seeds, hp: Reinforce, progress: bool) -> Runs:
    """REINFORCE with a learned linear baseline, one run per seed, on consecutive segments of ``horizon`` steps.

    The hyperparameters are keyword only (:class:`Reinforce`). ``Q`` of the result holds the final
    policy's logits φ(s)ᵀθ (its greedy action is the policy's mode).
    """
    T, R, start, seeds, phi = _check(mdp, budget, seeds, hp.features)
    lr, baseline_lr, horizon, gamma = hp.lr, hp.baseline_lr, hp.horizon, hp.gamma

    def update(theta, w, phis, actions, rewards, phi_end):
        G = discounted_returns(rewards, gamma)
        b = features_times(phis, w)
        theta += lr * reinforce_gradient(theta, phis, actions, G, b)
        w += baseline_lr * features_transpose_times(phis, G - b) / len(rewards)

    return _train(T, R, start, budget, seeds, horizon, phi, update, dict(agent="reinforce", budget=budget, **hp.as_dict()),
                  progress, ("lr", "baseline_lr"))


@agent(PPO)
def ppo(mdp, budget: int, seeds, hp: PPO, progress: bool) -> Runs:
    """PPO with the clipped surrogate and GAE, a linear value function, full-batch steps over each segment.

    The hyperparameters are keyword only (:class:`PPO`).
    """
    T, R, start, seeds, phi = _check(mdp, budget, seeds, hp.features)
    lr, value_lr, horizon, epochs, clip, gamma, lam = hp.lr, hp.value_lr, hp.horizon, hp.epochs, hp.clip, hp.gamma, hp.lam

    def update(theta, w, phis, actions, rewards, phi_end):
        values = features_times(phis, w)
        A = advantages_gae(rewards, values, float(features_times(phi_end, w)[0]), gamma, lam)
        old = fast_log(policy_probabilities(theta, phis)[np.arange(len(actions)), actions])
        for _ in range(epochs):
            theta += lr * ppo_gradient(theta, old, phis, actions, A, clip)
        w += value_lr * features_transpose_times(phis, A) / len(rewards)  # towards the GAE returns A + V: the error is A

    return _train(T, R, start, budget, seeds, horizon, phi, update, dict(agent="ppo", budget=budget, **hp.as_dict()),
                  progress, ("lr", "value_lr"))
