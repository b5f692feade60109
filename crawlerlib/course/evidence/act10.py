"""Act 10's evidence: more seeds of the angle DQN (claims C10.1, C10.3 and C11.3b rest on its outcome distribution,
and the page can afford seven seeds a cell), and of the same DQN on one-hot states, C10.3's control: on seven seeds
a cell the difference of the two medians reached below 0 on one seed base (its lower end −0.017) and above 0.05 on
others."""

from __future__ import annotations

from ... import agents, metrics
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the page's DQN (notebooks/10_function_approximation.py, section 2): 100,000 steps, γ = 0.99, 32-32 ReLU, defaults else
BUDGET = 100_000
#: seeds beyond the page's seven, for each of the two DQNs (the page's seeds are 0-6, these 7 to 7 + EXTRA - 1)
EXTRA = 23
SETTINGS = dict(budget=BUDGET, hidden=(32, 32), gamma=0.99)


def _more_seeds(**features) -> dict:
    run = agents.dqn(mdp=CrawlerMDP(), seeds=seeds(EXTRA, start=7), **SETTINGS, **features)
    return {"max_v": [float(v) for v in metrics.max_velocity(run.rewards)]}


@declare("dqn_seeds", act=10, description=f"the angle DQN on {EXTRA} more seeds (7 to {7 + EXTRA - 1})")
def _dqn_seeds() -> dict:
    return _more_seeds()


@declare("dqn_one_hot_seeds", act=10, description=f"the one-hot DQN on {EXTRA} more seeds (7 to {7 + EXTRA - 1})")
def _dqn_one_hot_seeds() -> dict:
    return _more_seeds(features="one_hot")
