"""Act 13, The model-based pivot: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .act03 import judge_table_update
from .base import Wrong, call, choice, close, exercise, matching, real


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


#: the check's own R-MAX runs: fixed, not shifted by the course's seed base, so that a prediction gets the same
#: verdict in every run of the course (the page's runs, which do shift, are what the student reads)
CHECK_SEEDS = range(1301, 1304)


def _r_max_outcomes() -> dict:
    """Median pairs known after 10k steps and median t85 (None: most seeds never) of R-MAX at R_max = 1 and 4."""
    from ...agents import r_max
    from ...mdp import CrawlerMDP
    from ...metrics import steps_to_fraction
    from ...planning import max_mean_cycle

    mdp = CrawlerMDP()
    v_star = max_mean_cycle(mdp)
    out = {"gait": v_star / (1 - 0.99)}
    for value in (1.0, 4.0):
        runs = r_max(mdp, 10_000, seeds=CHECK_SEEDS, optimistic_reward=value)
        t85 = sorted(np.inf if t is None else t for t in steps_to_fraction(runs.rewards, v_star))[1]
        out[value] = (float(np.median(runs.model["known"].sum(axis=(1, 2)))), None if t85 == np.inf else int(t85))
    return out


@exercise("13.3", "predict, then observe: R-MAX with more optimism", signature="predict_r_max_4()",
          hint="With R_max = 4 an unknown pair is worth 4/(1 − γ) = 400, against about 89 for the optimal gait. How long "
               "does an unknown pair stay more attractive than everything the agent knows? And what must R-MAX do "
               "before it trusts a plan?")
def more_optimism(answer):
    got = call(answer)
    if not isinstance(got, (tuple, list)) or len(got) != 2:
        raise Wrong("return two words: (how many pairs it knows, when it starts crawling), e.g. ('fewer', 'sooner')")
    known = choice(got[0], ("fewer", "same", "more"), "for the pairs known, one of")
    crawl = choice(got[1], ("sooner", "later", "never"), "for when it crawls, one of")
    out = _r_max_outcomes()
    (k1, t1), (k4, t4) = out[1.0], out[4.0]
    truth_known = "more" if k4 > 1.1 * k1 else "fewer" if k4 < 0.9 * k1 else "same"
    truth_crawl = "never" if t4 is None else "sooner" if t1 is not None and t4 < t1 else "later"
    def when(t):
        return "never within the budget" if t is None else f"after {t:,} steps"

    seen = (f"on three runs of this check's own (medians; the page's single run differs), R_max = 4 knows {k4:,.0f} "
            f"pairs after 10,000 steps (R_max = 1: {k1:,.0f}) and reaches 85 % of v* {when(t4)} (R_max = 1: {when(t1)})")
    worth, gait = 4.0 / (1 - 0.99), out["gait"]
    if (known, crawl) == (truth_known, truth_crawl):
        return True, seen + ": optimism that outbids the gait sends R-MAX to try almost everything before it plans"
    why = []
    if known != truth_known:
        why.append(f"every unknown pair is worth {worth:.0f} to it, far more than the gait's {gait:.0f}, so it goes on "
                   "discovering pairs: it learns more of the world, not less")
    if crawl != truth_crawl:
        why.append(f"it does learn a good model, but its values start at {worth:.0f} and each discovery's 20 sweeps shrink "
                   "them by at most a factor γ each: the plan is unfinished when the budget ends (act 14 checks this)")
    return False, seen + "; you predicted (" + f"{known!r}, {crawl!r}): " + "; ".join(why)


EXERCISES = (optimistic_q, dyna_step, more_optimism)
