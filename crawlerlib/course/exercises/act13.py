"""Act 13, The model-based pivot: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .act03 import judge_table_update
from .base import call, close, exercise, matching, real


@exercise("13.1", "R-MAX's optimistic value of a pair", signature="optimistic_q(known, r_hat, s_next, V, r_max, gamma)",
          answer_in=("agents.rmax._q_hat",),
          hint="A known pair is valued by what its model predicts: this step's reward, then the discounted value of "
               "the state it leads to. An unknown one as if it paid R_max at every step forever: sum that series.")
def optimistic_q(answer):
    rng = np.random.default_rng(13)
    V = rng.normal(size=5)
    cases = [(known, r_hat, s_next, r_max, gamma) for known, r_hat, s_next in
             ((True, 0.3, 2), (False, 0.0, 0), (True, -0.1, 4), (False, 0.7, 1)) for r_max, gamma in ((1.0, 0.99), (2.1, 0.9))]
    answers = [real(call(answer, known, r_hat, s_next, V.copy(), r_max, gamma), "Q̂, a number")
               for known, r_hat, s_next, r_max, gamma in cases]
    truth = [r_hat + gamma * V[s_next] if known else r_max / (1 - gamma) for known, r_hat, s_next, r_max, gamma in cases]
    if all(close(a, t) for a, t in zip(answers, truth)):
        return True, "Q̂ right for known pairs (R̂ + γ V(ŝ′)) and unknown ones (R_max / (1 − γ))"

    def when_unknown(value):
        return [t if known else value(r_max, gamma) for t, (known, _, _, r_max, gamma) in zip(truth, cases)]

    variants = {"an unknown pair is worth R_max *forever*: R_max / (1 − γ), the value of collecting R_max at every "
                "step, not R_max once": when_unknown(lambda r_max, gamma: r_max),
                "an unknown pair must look as good as possible (that is the optimism), not worthless":
                    when_unknown(lambda r_max, gamma: 0.0),
                "the first step pays R_max too: R_max + γ R_max + γ² R_max + … = R_max / (1 − γ), not γ R_max / (1 − γ)":
                    when_unknown(lambda r_max, gamma: gamma * r_max / (1 - gamma)),
                "a known pair is valued by its model, R̂ + γ V(ŝ′): only unknown pairs get the optimistic bound":
                    [r_max / (1 - gamma) for _, _, _, r_max, gamma in cases],
                "γ is missing for a known pair: R̂ + γ V(ŝ′)":
                    [r_hat + V[s_next] if known else t for t, (known, r_hat, s_next, _, _) in zip(truth, cases)]}
    likely = matching(answers, variants)
    k = next(k for k, (a, t) in enumerate(zip(answers, truth)) if not close(a, t))
    known, r_hat, _, _, gamma = cases[k]
    return False, likely or f"known={known}, R̂={r_hat}, γ={gamma}: expected {truth[k]:.4f}, got {answers[k]:.4f}"


@exercise("13.2", "one Dyna planning update", signature="dyna_planning_update(Q, model_next, model_reward, s, a, alpha, gamma)",
          hint="Read the next state and the reward from the model for the pair, then do the Q-learning update of "
               "exercise 3.1 with them.")
def dyna_step(answer):
    rng = np.random.default_rng(13)
    for _ in range(10):
        Q, nxt, rew = rng.normal(size=(5, 4)), rng.integers(0, 5, (5, 4)), rng.normal(size=(5, 4))
        s, a, alpha, gamma = int(rng.integers(5)), int(rng.integers(4)), 0.5, 0.99
        s2 = nxt[s, a]
        truth = Q[s, a] + alpha * (rew[s, a] + gamma * Q[s2].max() - Q[s, a])
        given = Q.copy()
        got = call(answer, given, nxt.copy(), rew.copy(), s, a, alpha, gamma, may_change=("Q",))
        guesses = {"the max is over the *model's* next state, model_next[s, a], not over s itself":
                   Q[s, a] + alpha * (rew[s, a] + gamma * Q[s].max() - Q[s, a]),
                   "the reward is the model's for the pair, model_reward[s, a]":
                       Q[s, a] + alpha * (rew[s2].max() + gamma * Q[s2].max() - Q[s, a]),
                   "γ is missing from the target": Q[s, a] + alpha * (rew[s, a] + Q[s2].max() - Q[s, a]),
                   "α is missing: the entry jumps to the target": rew[s, a] + gamma * Q[s2].max(),
                   "the target uses Q(s′, a) instead of the max over the next state's actions":
                       Q[s, a] + alpha * (rew[s, a] + gamma * Q[s2, a] - Q[s, a])}
        wrong = judge_table_update(got, Q, given, s, a, truth, guesses, "the planning update")
        if wrong:
            return False, wrong
    return True, "a planning update is a Q-learning update on a transition replayed from the model"


EXERCISES = (optimistic_q, dyna_step)
