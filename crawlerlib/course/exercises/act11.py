"""Act 11, The reckoning: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import planning
from ...mdp import CrawlerMDP
from .base import Wrong, array, call, close, exercise, matching, real


def _iterate(T, R, gamma, combine, sweeps=10_000, tol=1e-12):
    V = np.zeros(T.shape[0])
    for _ in range(sweeps):
        V_new = combine(R + gamma * V[T])
        if np.abs(V_new - V).max() < tol:
            return V_new
        V = V_new
    return V


@exercise("11.1", "value iteration", signature="my_value_iteration(T, R, gamma, tol)", answer_in=("planning.value_iteration",),
          hint="Start from V = 0. One sweep gives every state the value of its best action: the reward now plus γ "
               "times the value of where it leads (NumPy indexing does the whole table at once). Sweep until V stops "
               "changing by more than tol.")
def value_iteration(answer):
    mdp = CrawlerMDP(9, 13)
    T, R, gamma = np.asarray(mdp.T), np.asarray(mdp.R), 0.9
    truth = planning.value_iteration(mdp, gamma=gamma, tol=1e-10).V
    per_action = (f"V has {T.shape[1]} entries, one per action: the max over axis 0 runs over the states; "
                  "V(s) = max_a Q(s, a) is the max over the actions, axis=1")
    try:
        got = call(answer, T.copy(), R.copy(), gamma, 1e-10)
    except Wrong as error:  # the next sweep's V[T] indexes a V of one entry per action
        if "IndexError" in str(error) and f"size {T.shape[1]}" in str(error):
            raise Wrong(f"{error}. Your {per_action}") from None
        raise
    if np.shape(got) == (T.shape[1],):
        raise Wrong(per_action)
    if np.shape(got) == T.shape and isinstance(got, (np.ndarray, list)):
        Q = array(got, T.shape, "Q")
        if close(Q.max(axis=1), truth, 1e-6):
            raise Wrong("you returned Q (one value per state and action); the exercise asks for V(s) = max_a Q(s, a)")
        raise Wrong(f"expected V, one value per state, shape {truth.shape}; got the shape of Q, {T.shape}")
    got = array(got, truth.shape, "V, one value per state,")
    if close(got, truth, 1e-6):
        return True, "V matches the library's value iteration on the 9 × 13 crawler (γ = 0.9, max |ΔV| ≤ 1e-6)"
    variants = {
        "your V equals the best one-step reward: the backup R + γ V(T) lost its γ V(T) term": [R.max(axis=1)],
        "you averaged over the actions: that is the value of the uniformly random policy; V* takes the best action "
        "(the max over actions)": [_iterate(T, R, gamma, lambda q: q.mean(axis=1))],
        "you took the worst action (min over actions); V* takes the best": [_iterate(T, R, gamma, lambda q: q.min(axis=1))],
        "that is V after a single sweep: repeat the backup until the largest change is below tol":
            [_iterate(T, R, gamma, lambda q: q.max(axis=1), sweeps=1)],
    }
    likely = matching([got], variants, lambda a, b: close(a, b, 1e-6))
    if likely:
        return False, likely
    error = np.abs(got - truth).max()
    stopped_early = any(close(got, _iterate(T, R, gamma, lambda q: q.max(axis=1), sweeps=k), 1e-9) for k in (2, 5, 10, 50))
    if stopped_early:
        return False, f"V stops short of convergence (off by up to {error:.3g}): keep sweeping until the change is below tol"
    return False, f"V differs from value iteration by up to {error:.4g} (state {int(np.argmax(np.abs(got - truth)))})"


def _random_graphs():
    """Four random graphs; a ring whose one cycle passes through all n states (on it an off-by-one in k, a min
    that skips k = 0 or walks of n − 1 steps, gives another number, where on the random graphs, whose best
    cycles are short, it does not); a graph on which a min that stops before k = n − 1 overestimates; and a
    graph with a state no walk reaches."""
    rng = np.random.default_rng(11)
    for n in (3, 5, 7, 6):
        yield rng.integers(0, n, (n, 2)), rng.normal(size=(n, 2))
    ring = np.array([2.0, -1.0, 0.5, 1.5, -2.0, 0.8])  # action 1 follows the ring too, for 1 less
    yield np.array([[(i + 1) % 6] * 2 for i in range(6)]), np.stack([ring, ring - 1], axis=1)
    # a graph on which a min over k that stops before k = n − 1 overestimates v*
    yield np.array([[2, 2], [2, 0], [1, 2]]), np.array([[-0.83, 2.35], [-0.7, -0.45], [-1.07, -0.35]])
    # state 0 has no predecessor: D_k(0) = −∞ for k ≥ 1, which the max over v and the min over k must skip
    yield np.array([[1, 1], [1, 1]]), np.array([[0.0, 0.0], [1.0, 1.0]])


def _walks(T, R) -> np.ndarray:
    """D[k, v] for k = 0 … n: the largest total reward of a k-step walk ending in v (−∞ where none does)."""
    n = T.shape[0]
    D = np.full((n + 1, n), -np.inf)
    D[0] = 0.0
    for k in range(1, n + 1):
        for u in range(n):
            for a in range(T.shape[1]):
                D[k, T[u, a]] = max(D[k, T[u, a]], D[k - 1, u] + R[u, a])
    return D


def _karp_variant(T, R, skip_zero=False, stop_early=False):
    """Karp's formula with an off-by-one: the min over k without k = 0 (on the ring, the same number as walks of
    n − 1 steps in place of n), or without k = n − 1."""
    n = last = T.shape[0]
    D = _walks(T, R)
    best = -np.inf
    for v in range(n):
        ks = [k for k in range(1 if skip_zero else 0, last - 1 if stop_early else last) if np.isfinite(D[k, v])]
        if np.isfinite(D[last, v]) and ks:
            best = max(best, min((D[last, v] - D[k, v]) / (last - k) for k in ks))
    return float(best)


def _best_walk_mean(T, R):
    """max over v of D_n(v)/n: the best n-step walk's mean, which need not repeat."""
    n = T.shape[0]
    D = _walks(T, R)[n]
    return float(D[np.isfinite(D)].max() / n)


@exercise("11.2", "Karp's recurrence", signature="karp(T, R)", answer_in=("planning.max_mean_cycle",),
          hint="D_0 = 0 everywhere; a walk of k steps ending in v extends one of k − 1 steps ending in a predecessor "
               "of v. Which D entries are −∞, and which must the min over k skip?")
def karp(answer):
    for T, R in _random_graphs():
        class Tables:
            pass

        tables = Tables()
        tables.T, tables.R = T, R
        truth = planning.max_mean_cycle(tables)
        raw = call(answer, T.copy(), R.copy())
        if isinstance(raw, (float, np.floating)) and np.isnan(raw):
            where = "on a graph where state 0 has no predecessor" if T.shape[0] == 2 else f"on a {T.shape[0]}-state graph"
            return False, (f"{where}: got NaN, a −∞ minus −∞: D_k(v) is −∞ where no k-step walk ends in v, and such "
                           "entries must be skipped, in the min over k and in the max over v")
        got = real(raw, "v*, a number")
        if close(got, truth, 1e-9):
            continue
        variants = {"that is the best single reward, not the best cycle's mean: a reward counts only if the walk can "
                    "repeat it": [R.max()],
                    "that is the mean of the best n-step walk, D_n(v)/n, which need not come back to where it started; "
                    "Karp's min over k compares it with every shorter walk": [_best_walk_mean(T, R)],
                    "that is the mean of all the rewards, not the best cycle's": [R.mean()],
                    "an off-by-one in k: Karp compares the n-step walks D_n with every shorter walk, from k = 0 (D_0 = 0) "
                    "to k = n − 1; if you skip k = 0 or stop at D_(n − 1), a cycle through all n states, as on this "
                    "ring, is never closed": [_karp_variant(T, R, skip_zero=True)],
                    "an off-by-one in k: the min over k runs from 0 to n − 1 inclusive; stopping before k = n − 1 "
                    "leaves out the shortest comparison": [_karp_variant(T, R, stop_early=True)]}
        likely = matching([got], variants, lambda a, b: close(a, b, 1e-9))
        where = "on a ring of 6 states" if T.shape[0] == 6 and (T[:, 0] == (np.arange(6) + 1) % 6).all() else \
            "on a graph where state 0 has no predecessor" if T.shape[0] == 2 else f"on a {T.shape[0]}-state graph"
        return False, f"{where}: " + (likely or f"expected v* = {truth:.5f}, got {got:.5f}")
    return True, ("Karp's max over v of min over k of (D_n(v) − D_k(v))/(n − k) matches the library on 4 random graphs, "
                  "a ring whose one cycle passes through every state, and graphs where some walks cannot exist (−∞)")


@exercise("11.3", "predict, then observe: value iteration at a tolerance 100 times finer",
          signature="predicted_sweeps_1e10()",
          hint="The Bellman residual shrinks by a factor γ = 0.99 in every sweep. How many sweeps does it take to shrink "
               "by a factor 10? A tolerance 100 times finer needs that twice, on top of the count at 10⁻⁸.")
def finer_tolerance(answer):
    guess = real(call(answer), "a number of sweeps")
    mdp = CrawlerMDP()
    at_8, at_10 = (planning.value_iteration(mdp, gamma=0.99, tol=tol).iterations for tol in (1e-8, 1e-10))
    seen = f"value iteration needs {at_10:,} sweeps at 10⁻¹⁰ ({at_8:,} at 10⁻⁸)"
    if abs(guess - at_10) <= 0.02 * at_10:
        return True, f"{seen}: your {guess:,.0f} is within 2 %. The count grows with log(1/tol), about " \
                     f"{(at_10 - at_8) / 2:.0f} sweeps per factor of 10"
    one_decade, horizon = at_8 + (at_10 - at_8) / 2, at_8 + 200  # ln 10 / −ln γ ≈ 229 sweeps a decade, or 2 × 100
    if abs(guess - at_8) <= 0.02 * at_8:
        why = "a finer tolerance costs more sweeps: the residual must shrink 100 times more"
    elif abs(guess - one_decade) <= 0.02 * at_10 and abs(guess - one_decade) <= abs(guess - horizon):
        why = ("your cost of a factor 10 is right, but 10⁻¹⁰ is 100 times finer than 10⁻⁸: two factors of 10, "
               "so that cost twice")
    elif abs(guess - horizon) <= 0.02 * at_10:
        why = ("1/(1 − γ) = 100 sweeps is the horizon, not the cost of a factor 10: solve γ^k = 1/10 for k, the "
               "residual shrinking by γ per sweep")
    elif guess >= 10 * at_8:
        why = "the count grows with the logarithm of 1/tol, not in proportion to it: each sweep divides the residual by 1/γ"
    else:
        why = "each factor of 10 costs the same number of sweeps: how many factors of γ make 1/10?"
    return False, f"{seen}; you predicted {guess:,.0f}: {why}"


EXERCISES = (value_iteration, karp, finer_tolerance)
