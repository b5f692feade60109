"""Act 12's evidence: UCB1 on more seeds, so its median peak clears the band's edges (C12.3); and the ε-greedy
baseline on more seeds, for every claim (acts 1, 10, 11, 12, 14, 15) that reads its median.

Tabular ε-greedy Q-learning at 100k steps stalls near 0.07 on about one seed in five (act 10's 40 seeds), so on
ten seeds three or four stall now and then: on a seed base where they did, the bootstrap interval of the median
reached down to 0.07 and ten rows that compare with ε-greedy turned inconclusive. On 40 seeds, a stalled majority
in a resample is out of reach."""

from __future__ import annotations

from ... import planning
from ...agents import q_learning
from ...mdp import CrawlerMDP
from ...metrics import max_velocity, steps_to_fraction
from ...seeding import seeds
from . import declare

#: the extra seeds (beyond the notebook's 10), from seed 100 on the course's base
UCB_EXTRA = 30
#: the act's UCB1: the recipe of act 9 (α = 0.5, γ = 0.99) with c = 1 (the notebook checks it is its own)
UCB_SETTINGS = {"alpha": 0.5, "gamma": 0.99, "exploration": "ucb", "c": 1.0}


@declare("ucb1_more_seeds", act=12, description=f"UCB1 (c = 1) for 500k steps on {UCB_EXTRA} more seeds")
def _():
    # UCB1 has no schedule: the first 100k steps of a 500k run are the 100k run, step for step (the notebook checks
    # this on its own seeds), so one run per seed gives both budgets' peaks
    runs = q_learning(CrawlerMDP(), budget=500_000, seeds=seeds(UCB_EXTRA, start=100), **UCB_SETTINGS)
    return {"max_v_100k": max_velocity(runs.rewards[:, :100_000]).tolist(), "max_v_500k": max_velocity(runs.rewards).tolist()}


#: the ε-greedy baseline's extra seeds, from seed 100 on (the pages train seeds 0 to 9; the count bonus's extra seeds
#: of acts 12 and 15 are the same 30, so that a difference compares the same seeds)
EPS_EXTRA = 30
#: the recipe of act 9, ε 1 → 0.05 over 60 % of the budget unless eps_decay is given (crawlerlib.experiments.RECIPE,
#: which the course layer may not import: tests/test_evidence.py checks the two are equal)
EPS_RECIPE = {"alpha": 0.5, "gamma": 0.99}
#: the baseline's runs, by name: 100k steps (and with act 10's 50-step reward window), and 1M steps with the 100k
#: run's decay (the study's 1M run) or with the decay scaled to the budget
EPS_RUNS = {"100k": dict(budget=100_000), "100k_w50": dict(budget=100_000, reward_window=50),
            "1m_fixed": dict(budget=1_000_000, eps_decay=60_000), "1m_scaled": dict(budget=1_000_000)}


@declare("eps_greedy_more_seeds", act=12, description=f"the ε-greedy baseline at 100k and 1M steps on {EPS_EXTRA} more seeds")
def _eps_greedy():
    mdp = CrawlerMDP()
    v_star = planning.max_mean_cycle(mdp)
    out = {}
    for name, settings in EPS_RUNS.items():
        rewards = q_learning(mdp, seeds=seeds(EPS_EXTRA, start=100), **EPS_RECIPE, **settings).rewards
        out[f"max_v_{name}"] = max_velocity(rewards).tolist()
        if name == "100k":  # what acts 11 and 14 read from the 100k runs: steps to x = 500, and to 10 % of v*
            out["steps_to_500"] = [None if t is None else int(t) for t in planning.steps_to_distance(rewards, 500)]
            out["t10"] = [None if t is None else int(t) for t in steps_to_fraction(rewards, v_star, fraction=0.10)]
    return out
