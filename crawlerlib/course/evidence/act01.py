"""Act 1's evidence: the plateau at 1,000,000 steps that exercise 1.2 asks a student to predict.

``act1_plateau``: the median % of v* of the act's 10 seeds after 100,000 steps and after 1,000,000 steps with the
same ε schedule (1 → 0.05 over 60,000 steps), the runs the page makes. Stored so that the exercise's check compares a
prediction with the measurement without running ten million steps inside its time limit.
"""

from __future__ import annotations

import numpy as np

from ... import agents, metrics, planning
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare


@declare("act1_plateau", act=1, description="Q-learning at 100k and at 1M steps with ε decaying over 60k, 10 seeds")
def _plateau():
    mdp = CrawlerMDP()
    v_star = planning.max_mean_cycle(mdp)
    out = {}
    for budget in (100_000, 1_000_000):
        runs = agents.q_learning(mdp, budget=budget, seeds=seeds(10), alpha=0.5, gamma=0.99, eps_decay=60_000)
        out[str(budget)] = float(np.median(metrics.percent_of_optimum(metrics.max_velocity(runs.rewards), v_star)))
    return out
