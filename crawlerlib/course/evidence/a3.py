"""Appendix A3's evidence: more seeds of the two agents claim A3.3 compares (R-MAX with its exact table against the
learned world model used as a simulator), whose median t85 difference is wide on the page's 5 seeds."""

from __future__ import annotations

from ... import agents, metrics, planning
from ...agents import world_model as wm
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the appendix's loop (notebooks/A3_world_models.py): real steps, and the learned model's settings
BUDGET = 24_000
PLAN = dict(use="plan", round_steps=3000, fit_steps=200, trust_seen=True)
#: seeds of each agent besides the page's 5
MORE_SEEDS = 15


@declare("a3_more_seeds", act="A3", description=f"{MORE_SEEDS} more seeds of R-MAX and of the learned model as a simulator")
def _a3_more_seeds() -> dict:
    crawler = CrawlerMDP()
    v_star = planning.max_mean_cycle(crawler)
    more = seeds(MORE_SEEDS, start=500)
    runs = {"plan": wm.model_based(crawler, BUDGET, more, **PLAN),
            "rmax": agents.r_max(crawler, BUDGET, more, r_max=1.0, m=1)}
    return {name: metrics.steps_or_never(metrics.steps_to_fraction(r.rewards, v_star), BUDGET).tolist()
            for name, r in runs.items()}
