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

from .. import _validate
from .._numba import jit, randint, seed_states, uniform
from ..agents.population import run_all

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
    # Box-Muller from two uniforms of the run's own generator
    u1 = max(uniform(rng), 1e-300)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * uniform(rng))


@jit
def _run(means, strategy, param, horizon, rng, regret):
    n_arms = means.shape[0]
    counts = np.zeros(n_arms)
    sums = np.zeros(n_arms)
    best = means.max()
    total = 0.0
    for t in range(horizon):
        if strategy == 0:  # ε-greedy
            if uniform(rng) < param:
                a = randint(rng, n_arms)
            else:
                a, top = 0, -np.inf
                for b in range(n_arms):
                    est = sums[b] / counts[b] if counts[b] > 0 else 0.0
                    if est > top:
                        a, top = b, est
        elif strategy == 1:  # UCB1
            if t < n_arms:
                a = t
            else:
                a, top = 0, -np.inf
                for b in range(n_arms):
                    score = sums[b] / counts[b] + param * np.sqrt(np.log(t) / counts[b])
                    if score > top:
                        a, top = b, score
        else:  # Thompson, Gaussian posterior
            a, top = 0, -np.inf
            for b in range(n_arms):
                sample = sums[b] / (counts[b] + 1.0) + _normal(rng) / np.sqrt(counts[b] + 1.0)
                if sample > top:
                    a, top = b, sample
        reward = means[a] + _normal(rng)
        counts[a] += 1.0
        sums[a] += reward
        total += best - means[a]
        regret[t] = total


def cumulative_regret(means, strategy: str, horizon: int = 1000, runs: int = 100, epsilon: float = 0.1,
                      c: float = 2.0, seed: int = 0) -> np.ndarray:
    """Mean cumulative pseudo-regret over ``runs`` runs of ``strategy``; shape (horizon,)."""
    means = np.asarray(means, dtype=float)
    if means.ndim != 1 or means.size < 2:
        raise ValueError(f"means of shape {means.shape} is invalid: expected at least 2 arm means")
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy={strategy!r} is invalid: expected one of {STRATEGIES}")
    horizon = _validate.positive_int("horizon", horizon)
    runs = _validate.positive_int("runs", runs)
    param = {"ε-greedy": _validate.real("epsilon", epsilon, low=0.0, high=1.0),
             "UCB": _validate.real("c", c, low=0.0), "Thompson": 0.0}[strategy]
    code = STRATEGIES.index(strategy)
    rng = seed_states(np.arange(runs) + 1_000 * _validate.integer("seed", seed, low=0))
    regret = np.zeros((runs, horizon))
    run_all(lambda k: _run(means, code, param, horizon, rng[k], regret[k]), runs)
    return regret.mean(axis=0)
