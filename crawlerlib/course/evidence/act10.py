"""Act 10's evidence: more seeds of the angle DQN (claims C10.1, C10.3 and C11.3b rest on its outcome distribution,
and the page can afford seven seeds a cell)."""

from __future__ import annotations

from ... import agents, metrics
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the page's DQN (notebooks/10_function_approximation.py, section 2): 100,000 steps, γ = 0.99, 32-32 ReLU, defaults else
BUDGET = 100_000
#: seeds beyond the page's seven
EXTRA = 14


@declare("dqn_seeds", act=10, description=f"the angle DQN on {EXTRA} more seeds (7 to {7 + EXTRA - 1})")
def _dqn_seeds() -> dict:
    run = agents.dqn(mdp=CrawlerMDP(), budget=BUDGET, seeds=seeds(EXTRA, start=7), hidden=(32, 32), gamma=0.99)
    return {"max_v": [float(v) for v in metrics.max_velocity(run.rewards)]}
