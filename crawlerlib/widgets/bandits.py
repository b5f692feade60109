"""The 10-armed testbed and three exploration strategies, averaged over many runs.

* Arms: the best has mean 1.0, the others means drawn uniformly from [0, 1); a pull pays the
  arm's mean plus Gaussian noise of standard deviation 1.
* ε-greedy: sample-average estimates, a random arm with probability ε.
* UCB1: every arm once, then argmax  mean + c·√(ln t / n).
* Thompson sampling, Gaussian model with known noise σ = 1: each arm's mean has prior N(0, 1),
  so after n pulls summing to S its posterior is N(S / (n + 1), 1 / (n + 1)); sample one value
  per arm and pull the largest.

Regret is the pseudo-regret Σ_t (μ* − μ_{a_t}): what the chosen arms cost in expectation.
"""

from __future__ import annotations

import numpy as np

from .. import _validate, seeding
from .._numba import jit
from ..agents._core import greedy_action
from ..elementary import fast_cos, fast_log
from ..parallel import CHECK_MASK, new_stop_flag, run_chunks
from ..rng import randint, uniform

STRATEGIES = ("ε-greedy", "UCB", "Thompson")


def testbed(n_arms: int = 10, seed: int = 0) -> np.ndarray:
    """Arm means: one at 1.0, the rest uniform in [0, 1), in a seeded random order."""
    n_arms = _validate.integer("n_arms", n_arms, low=2)
    seed = _validate.integer("seed", seed, low=0)
    rng = np.random.default_rng(seed)
    means = rng.uniform(0.0, 1.0, n_arms)
    means[rng.integers(n_arms)] = 1.0
    return means


@jit
def _normal(rng):
    """A standard normal draw from two uniforms of the run's own generator (Box-Muller)."""
    u1 = max(uniform(rng), 1e-300)
    return np.sqrt(-2.0 * fast_log(u1)) * fast_cos(2.0 * np.pi * uniform(rng))


@jit
def _run(means, strategy, param, horizon, rng, regret, stop):
    """One bandit run of ``horizon`` pulls with strategy code ``strategy`` (0 ε-greedy, 1 UCB1, 2 Thompson)
    and its constant ``param``, on arms of mean ``means`` with unit-variance Gaussian rewards; writes the
    cumulative regret after every pull into ``regret`` (horizon,).
    """
    n_arms = means.shape[0]
    counts = np.zeros(n_arms)
    sums = np.zeros(n_arms)
    best = means.max()
    total = 0.0
    scores = np.empty((1, n_arms))  # each strategy scores the arms; the argmax breaks ties at random
    for t in range(horizon):
        if (t & CHECK_MASK) == 0 and stop[0] != 0:  # Ctrl-C (see crawlerlib.parallel)
            return
        if strategy == 0 and uniform(rng) < param:  # ε-greedy: explore
            a = randint(rng, n_arms)
        elif strategy == 1 and t < n_arms:  # UCB1: every arm once first
            a = t
        else:
            for b in range(n_arms):
                if strategy == 0:  # ε-greedy: exploit the sample means
                    scores[0, b] = sums[b] / counts[b] if counts[b] > 0 else 0.0
                elif strategy == 1:  # UCB1
                    scores[0, b] = sums[b] / counts[b] + param * np.sqrt(fast_log(t) / counts[b])
                else:  # Thompson, Gaussian posterior
                    scores[0, b] = sums[b] / (counts[b] + 1.0) + _normal(rng) / np.sqrt(counts[b] + 1.0)
            a = greedy_action(scores, 0, rng)
        reward = means[a] + _normal(rng)
        counts[a] += 1.0
        sums[a] += reward
        total += best - means[a]
        regret[t] = total


def cumulative_regret(means, strategy: str, horizon: int = 1000, runs: int = 100, epsilon: float = 0.1,
                      c: float = 2.0, seed: int = 0) -> np.ndarray:
    """Mean cumulative pseudo-regret over ``runs`` runs of ``strategy``; shape (horizon,)."""
    strategy = _validate.choice("strategy", strategy, STRATEGIES)
    return cumulative_regrets(means, (strategy,), horizon, runs, epsilon, c, seed)[strategy]


def cumulative_regrets(means, strategies=STRATEGIES, horizon: int = 1000, runs: int = 100, epsilon: float = 0.1,
                       c: float = 2.0, seed: int = 0) -> dict:
    """``{strategy: cumulative_regret(means, strategy, …)}`` for several strategies, in one pass on all cores.

    The numbers are those of one call per strategy: run k of every strategy starts from the same
    seeded stream (common random numbers), whichever core trains it.
    """
    means = _validate.float_array("means", means, ndim=1)
    if means.size < 2:
        raise ValueError(f"means of shape {means.shape} is invalid: expected at least 2 arm means")
    if isinstance(strategies, str) or not strategies:
        raise ValueError(f"strategies={strategies!r} is invalid: expected a non-empty list of names from {STRATEGIES}")
    strategies = [_validate.choice("strategy", s, STRATEGIES) for s in strategies]
    horizon = _validate.positive_int("horizon", horizon)
    runs = _validate.positive_int("runs", runs)
    _validate.memory(len(strategies) * runs * horizon * 8.0, f"runs={runs} with horizon={horizon}")
    params = {"ε-greedy": _validate.real("epsilon", epsilon, low=0.0, high=1.0),
              "UCB": _validate.real("c", c, low=0.0), "Thompson": 0.0}
    codes = np.array([STRATEGIES.index(s) for s in strategies], dtype=np.int64)
    values = np.array([params[s] for s in strategies])
    streams = seeding.kernel_states(seeding.spawn(seed, runs))
    rng = np.stack([streams] * len(strategies))  # (strategy, run, state): each strategy advances its own copy
    regret = np.zeros((len(strategies), runs, horizon))
    # a run takes microseconds, so each core gets one compiled call over a contiguous share of the
    # (run, strategy) pairs, run-major: every share holds the cheap and the dear strategies alike
    stop = new_stop_flag()
    run_chunks(lambda pairs: _pairs(pairs, means, codes, values, horizon, rng, regret, stop), runs * len(strategies), stop=stop)
    return {s: regret[j].mean(axis=0) for j, s in enumerate(strategies)}


@jit
def _pairs(pairs, means, codes, values, horizon, rng, regret, stop):
    """:func:`_run` for each index of ``pairs`` (i = run · n_strategies + strategy), into ``regret``
    (n_strategies, runs, horizon), each with its own generator ``rng[strategy, run]``.
    """
    n_strategies = codes.shape[0]
    for i in pairs:
        if stop[0] != 0:
            return
        k, j = i // n_strategies, i % n_strategies  # run k of strategy j
        _run(means, codes[j], values[j], horizon, rng[j, k], regret[j, k], stop)
