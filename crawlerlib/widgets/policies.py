"""From Q-values to action probabilities: softmax (Boltzmann) and ε-greedy, and their entropy."""

from __future__ import annotations

import numpy as np

from .. import _validate, elementary


def _q(q) -> np.ndarray:
    q = _validate.float_array("q", q, ndim=1)
    if q.size < 2:
        raise ValueError(f"q={q!r} is invalid: expected a 1-D array of at least 2 finite Q-values")
    return q


def softmax_probabilities(q, tau: float) -> np.ndarray:
    """P(a) = exp(Q(a)/τ) / Σ_b exp(Q(b)/τ), computed stably; τ > 0."""
    q = _q(q)
    tau = _validate.real("tau", tau, low=0.0, low_open=True)
    z = elementary.exp((q - q.max()) / tau)
    return z / z.sum()


def epsilon_greedy_probabilities(q, epsilon: float) -> np.ndarray:
    """P(a) = ε/n + (1 − ε)·[a is greedy]/(number of greedy actions): ties share the greedy mass."""
    q = _q(q)
    epsilon = _validate.real("epsilon", epsilon, low=0.0, high=1.0)
    greedy = q == q.max()
    return epsilon / q.size + (1 - epsilon) * greedy / greedy.sum()


def normalized_entropy(p) -> float:
    """H(p) / ln n: 0 for a deterministic choice, 1 for the uniform distribution."""
    p = np.asarray(p, dtype=float)
    if p.ndim != 1 or p.size < 2 or (p < 0).any() or not np.isclose(p.sum(), 1.0):
        raise ValueError(f"p={p!r} is invalid: expected a probability vector of length >= 2")
    nz = p[p > 0]
    return float(-(nz * elementary.log(nz)).sum() / elementary.log(float(p.size)))
