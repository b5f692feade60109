"""Act 3, First contact: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


def _update_cases():
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.normal(size=(6, 4))
        yield Q, int(rng.integers(6)), int(rng.integers(4)), float(rng.normal()), int(rng.integers(6)), \
            float(rng.uniform(0.1, 1)), float(rng.uniform(0.5, 0.99))


@exercise("3.1", "the Q-learning update",
          hint="The target is r + γ · max over a' of Q[s_next, a']. Move Q[s, a] a fraction α of the way towards it, "
               "and return the table.")
def q_update(answer):
    for Q, s, a, r, s2, alpha, gamma in _update_cases():
        truth = Q[s, a] + alpha * (r + gamma * Q[s2].max() - Q[s, a])
        got = call(answer, Q.copy(), s, a, r, s2, alpha, gamma)
        got = np.asarray(got, dtype=float)
        value = float(got[s, a]) if got.ndim == 2 else float(got)
        if close(value, truth):
            continue
        guesses = {"γ is missing from the target": Q[s, a] + alpha * (r + Q[s2].max() - Q[s, a]),
                   "the target uses Q(s', a) instead of max over a' of Q(s', a')": Q[s, a] + alpha * (r + gamma * Q[s2, a] - Q[s, a]),
                   "α is missing: the entry jumps to the target": r + gamma * Q[s2].max(),
                   "the error has its sign flipped": Q[s, a] - alpha * (r + gamma * Q[s2].max() - Q[s, a]),
                   "the target uses max over a' of Q(s, a'), the current state instead of the next":
                       Q[s, a] + alpha * (r + gamma * Q[s].max() - Q[s, a])}
        diagnosis = next((name for name, v in guesses.items() if close(value, v)), None)
        return False, (f"Q(s, a) after the update should be {truth:.4f}, got {value:.4f}"
                       + (f": {diagnosis}" if diagnosis else ""))
    return True, "the update matches Q ← Q + α (r + γ max Q(s′, ·) − Q) on 20 random cases"


@exercise("3.2", "ε-greedy probabilities with random ties",
          hint="Every action gets ε/n. The remaining 1 − ε is shared equally by the actions whose Q equals the maximum.")
def epsilon_greedy(answer):
    cases = [(np.array([1.0, 2.0, 0.5, 2.0]), 0.1), (np.array([0.0, 0.0, 0.0, 0.0]), 0.3),
             (np.array([3.0, 1.0, 2.0]), 0.0), (np.array([1.0, 5.0, 5.0, 5.0, -1.0]), 0.5), (np.array([2.0, 1.0]), 1.0)]
    for q, eps in cases:
        greedy = q == q.max()
        truth = eps / q.size + (1 - eps) * greedy / greedy.sum()
        got = np.asarray(call(answer, q.copy(), eps), dtype=float)
        if got.shape != q.shape:
            return False, f"expected one probability per action, shape {q.shape}; got shape {got.shape}"
        if close(got, truth):
            continue
        lowest = eps / q.size + (1 - eps) * (np.arange(q.size) == np.argmax(q))
        if close(got, lowest):
            return False, (f"for q = {q.tolist()} the greedy mass goes to the lowest index only: ties must share it "
                           "(the course's agents break ties uniformly at random)")
        if not np.isclose(got.sum(), 1.0):
            return False, f"for q = {q.tolist()}, ε = {eps} the probabilities sum to {got.sum():.3f}, not 1"
        return False, f"for q = {q.tolist()}, ε = {eps}: expected {np.round(truth, 3).tolist()}, got {np.round(got, 3).tolist()}"
    return True, "ε-greedy probabilities right on 5 cases, ties included"


EXERCISES = (q_update, epsilon_greedy)
