"""Appendix A2's evidence: more seeds of the policy gradients and of Q-learning on CS188's 9 × 13 crawler (A2.1).

A2.1 compares the median peak of Q-learning with that of the best policy gradient at 50,000 steps. The policy
gradients' peaks spread from nothing to most of the optimum from seed to seed (PPO on angle bumps is bimodal), so
on the page's 10 seeds the bootstrap interval of the difference is several times the band's margin wide: on a seed
base kept aside it reached from 9 to 60 points, and the verdict could not be called. The build adds 30 seeds of
every agent, each policy gradient at the step size the page's own sweep picks (recomputed here on the same tuning
seeds; the page checks the two agree).
"""

from __future__ import annotations

import numpy as np

from ... import agents, metrics, planning
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the appendix's crawler experiment (notebooks/A2_policy_gradients.py, section 3)
BUDGET = 50_000
STEP_SIZES = (0.05, 0.2, 0.5, 2.0)
#: each policy gradient, by the page's name: the registered agent and its features
PG_AGENTS = {"REINFORCE, one-hot": ("reinforce", "one_hot"), "REINFORCE, angle bumps": ("reinforce", "angles"),
             "PPO, one-hot": ("ppo", "one_hot"), "PPO, angle bumps": ("ppo", "angles")}
#: the step-size sweep's tuning seeds, and Q-learning's recipe (act 9's)
TUNING_SEEDS = dict(n=3, start=500)
Q_RECIPE = {"alpha": 0.5, "gamma": 0.99}  # = crawlerlib.experiments.RECIPE (tests/test_evidence.py)
#: seeds of each agent besides the page's 10 (seeds 0-9), from seed 100 on the course's base
EXTRA = 30


@declare("a2_more_seeds", act="A2", description=f"{EXTRA} more seeds of Q-learning and of each policy gradient on the "
                                                 "9 × 13 crawler at 50,000 steps")
def _a2_more_seeds() -> dict:
    small = CrawlerMDP(9, 13)
    v_star = planning.max_mean_cycle(small)
    tuning, more = seeds(**TUNING_SEEDS), seeds(EXTRA, start=100)

    def peaks(agent, seed_list, **settings):  # max_v of each seed, in the page's arithmetic
        return metrics.max_velocity(getattr(agents, agent)(small, BUDGET, seed_list, **settings).rewards)

    best_lr = {}
    for name, (agent, features) in PG_AGENTS.items():
        scores = [np.median(peaks(agent, tuning, features=features, lr=lr)) / v_star for lr in STEP_SIZES]
        best_lr[name] = STEP_SIZES[int(np.argmax(scores))]
    max_v = {name: (100 * peaks(agent, more, features=features, lr=best_lr[name]) / v_star).tolist()
             for name, (agent, features) in PG_AGENTS.items()}
    max_v["Q-learning"] = (100 * peaks("q_learning", more, **Q_RECIPE) / v_star).tolist()
    return {"best_lr": best_lr, "max_v": max_v}
