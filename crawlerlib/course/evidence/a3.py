"""Appendix A3's evidence: more seeds of the agents the appendix's claims compare, at its 24,000 real steps.

* A3.3 compares the t85 of R-MAX with its exact table and of the learned world model used as a simulator, whose
  median difference is wide on the page's 5 seeds;
* A3.1 and A3.1c compare peaks (max_v): the learned model for imagined updates against Q-learning alone, and the
  model as a simulator against the better model-free agent (Q-learning or the DQN). The model-based agents crawl
  or stall from seed to seed, so on 5 seeds a resample where most stall is likely enough to reach a band's edge;
* A3.2 reads the gap between what the simulator's model believes (Karp on its tables) and what its plan achieves,
  after the first round and the last: the same runs' history, at no extra cost. On the page's 5 seeds its interval
  reached the band's edge on a seed base never used before (250000).
"""

from __future__ import annotations

from ... import agents, metrics, planning
from ...agents import world_model as wm
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the appendix's loop (notebooks/A3_world_models.py): real steps, and the learned model's settings
BUDGET = 24_000
PLAN = dict(use="plan", round_steps=3000, fit_steps=200, trust_seen=True)
DYNA = PLAN | dict(use="dyna")
#: seeds of each agent besides the page's 5
MORE_SEEDS = 15


@declare("a3_more_seeds", act="A3", description=f"{MORE_SEEDS} more seeds of R-MAX, the learned model (both uses), "
                                                 "Q-learning and the DQN")
def _a3_more_seeds() -> dict:
    crawler = CrawlerMDP()
    v_star = planning.max_mean_cycle(crawler)
    more = seeds(MORE_SEEDS, start=500)
    runs = {"plan": wm.model_based(crawler, BUDGET, more, **PLAN),
            "rmax": agents.r_max(crawler, BUDGET, more, optimistic_reward=1.0, m=1),
            "dyna": wm.model_based(crawler, BUDGET, more, **DYNA),
            "q_learning": agents.q_learning(crawler, BUDGET, more, alpha=0.5, gamma=0.99),
            "dqn": agents.dqn(crawler, BUDGET, more)}
    history = runs["plan"].model  # (rounds, runs) of the model's belief and its plan's true velocity
    gap = (history["believed_v"] - history["true_v"]) / v_star
    return {"gap": {"first": gap[0].tolist(), "last": gap[-1].tolist()},
            "t85": {name: metrics.steps_or_never(metrics.steps_to_fraction(runs[name].rewards, v_star), BUDGET).tolist()
                    for name in ("plan", "rmax")},
            "max_v": {name: metrics.max_velocity(r.rewards).tolist() for name, r in runs.items()}}
