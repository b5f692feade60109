"""Act 11, The reckoning: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import planning
from ...mdp import CrawlerMDP
from .base import call, close, exercise


@exercise("11.1", "value iteration",
          hint="Start from V = 0. Repeat V ← max over a of (R + γ V[T]) until the largest change is below tol. R + γ "
               "V[T] is an (n_states, 4) array: NumPy indexing does the whole sweep at once.")
def value_iteration(answer):
    mdp = CrawlerMDP(9, 13)
    T, R = np.asarray(mdp.T), np.asarray(mdp.R)
    truth = planning.value_iteration(mdp, gamma=0.9, tol=1e-10).V
    got = np.asarray(call(answer, T.copy(), R.copy(), 0.9, 1e-10), dtype=float)
    if got.shape == T.shape:
        if close(got.max(axis=1), truth, 1e-6):
            return False, "you returned Q (one value per state and action); the exercise asks for V(s) = max_a Q(s, a)"
        return False, f"expected V of shape {truth.shape}, got Q-shaped {got.shape}"
    if got.shape != truth.shape:
        return False, f"expected V of shape {truth.shape}, got {got.shape}"
    if close(got, truth, 1e-6):
        return True, "V matches the library's value iteration on the 9 × 13 crawler (γ = 0.9, max |ΔV| ≤ 1e-6)"
    no_gamma = planning.value_iteration(mdp, gamma=0.0, tol=1e-10).V
    if close(got, no_gamma, 1e-6):
        return False, "your V equals the best one-step reward: the backup R + γ V(T) lost its γ V(T) term"
    return False, f"V differs from value iteration by up to {np.abs(got - truth).max():.4g} (did it converge to tol?)"

def _random_graphs():
    rng = np.random.default_rng(11)
    for n in (3, 5, 7):
        yield rng.integers(0, n, (n, 2)), rng.normal(size=(n, 2))


@exercise("11.2", "Karp's recurrence",
          hint="D_0 = 0; D_k(v) = max over edges u → v of D_{k−1}(u) + r. Then v* = max over v of min over k < n of "
               "(D_n(v) − D_k(v)) / (n − k), skipping −∞ entries.")
def karp(answer):
    for T, R in _random_graphs():
        class Tables:
            pass

        tables = Tables()
        tables.T, tables.R = T, R
        truth = planning.max_mean_cycle(tables)
        got = call(answer, T.copy(), R.copy())
        if close(got, truth, 1e-9):
            continue
        if close(got, R.max(), 1e-9):
            return False, "that is the best single reward, not the best cycle's mean: a reward counts only if the walk can repeat it"
        return False, f"on a random {T.shape[0]}-state graph: expected v* = {truth:.5f}, got {float(got):.5f}"
    return True, "Karp's max over v of min over k of (D_n(v) − D_k(v))/(n − k) matches the library on 3 random graphs"


EXERCISES = (value_iteration, karp)
