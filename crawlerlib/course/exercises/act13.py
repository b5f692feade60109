"""Act 13, The model-based pivot: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


@exercise("13.1", "R-MAX's optimistic value of a pair",
          hint="A known pair is valued by its model, R̂ + γ V(ŝ′). An unknown one as if it paid R_max at every step "
               "forever.")
def optimistic_q(answer):
    rng = np.random.default_rng(13)
    V = rng.normal(size=5)
    for known, r_hat, s_next in ((True, 0.3, 2), (False, 0.0, 0), (True, -0.1, 4), (False, 0.7, 1)):
        for r_max, gamma in ((1.0, 0.99), (2.1, 0.9)):
            truth = r_hat + gamma * V[s_next] if known else r_max / (1 - gamma)
            got = call(answer, known, r_hat, s_next, V.copy(), r_max, gamma)
            if close(got, truth):
                continue
            if not known and close(got, r_max):
                return False, ("an unknown pair is worth R_max *forever*: R_max / (1 − γ), the value of "
                               "collecting R_max at every step, not R_max once")
            if not known and close(got, 0.0):
                return False, "an unknown pair must look as good as possible (that is the optimism), not worthless"
            return False, f"known={known}, R̂={r_hat}, γ={gamma}: expected {truth:.4f}, got {float(got):.4f}"
    return True, "Q̂ right for known pairs (R̂ + γ V(ŝ′)) and unknown ones (R_max / (1 − γ))"

@exercise("13.2", "one Dyna planning update",
          hint="Read (ŝ′, r̂) from the model for the pair, then do the Q-learning update of exercise 3.1 with them.")
def dyna_step(answer):
    rng = np.random.default_rng(13)
    for _ in range(10):
        Q, nxt, rew = rng.normal(size=(5, 4)), rng.integers(0, 5, (5, 4)), rng.normal(size=(5, 4))
        s, a, alpha, gamma = int(rng.integers(5)), int(rng.integers(4)), 0.5, 0.99
        truth = Q[s, a] + alpha * (rew[s, a] + gamma * Q[nxt[s, a]].max() - Q[s, a])
        got = np.asarray(call(answer, Q.copy(), nxt.copy(), rew.copy(), s, a, alpha, gamma), dtype=float)
        value = float(got[s, a]) if got.ndim == 2 else float(got)
        if close(value, truth):
            continue
        if close(value, Q[s, a] + alpha * (rew[s, a] + gamma * Q[s].max() - Q[s, a])):
            return False, "the max is over the *model's* next state, model_next[s, a], not over s itself"
        return False, f"expected Q(s, a) = {truth:.4f} after the planning update, got {value:.4f}"
    return True, "a planning update is a Q-learning update on a transition replayed from the model"


EXERCISES = (optimistic_q, dyna_step)
