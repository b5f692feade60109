"""Act 12's evidence: UCB1 on more seeds, so its median peak clears the band's edges (C12.3)."""

from __future__ import annotations

from ...agents import q_learning
from ...mdp import CrawlerMDP
from ...metrics import max_velocity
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
