"""Act 14's evidence: the two Dyna agents on more seeds (C14.1, C14.2, C14.6, C14.7; act 15's C15.4 reads it too).

Dyna-Q is bimodal (a share of seeds crawls near v*, the rest stall): ten seeds put its median in either mode.
"""

from __future__ import annotations

from ...agents import dyna_q
from ...mdp import CrawlerMDP
from ...metrics import max_velocity, steps_to_fraction
from ...planning import max_mean_cycle
from ...seeding import seeds
from . import declare

#: the extra seeds (beyond the line-up's 10), from seed 100 on the course's base: Dyna's median sits in whichever of its
#: two modes holds most seeds, so the seeds must pin the crawling share away from one half (on 60 seeds a fourth seed
#: base moved C14.2's median into the other mode)
DYNA_EXTRA = 250
#: the line-up's two Dyna agents (crawlerlib.experiments.FULL_ARC[3:5]; the notebook checks they are the same)
DYNA_SETTINGS = {"dyna_q": {"alpha": 0.5, "gamma": 0.99, "n_planning": 50},
                 "dyna_q_plus": {"alpha": 0.5, "gamma": 0.99, "n_planning": 50, "kappa": 0.001}}
BUDGET = 30_000


@declare("dyna_more_seeds", act=14, description=f"Dyna-Q and Dyna-Q+ (n = 50, 30k steps) on {DYNA_EXTRA} more seeds")
def _():
    mdp = CrawlerMDP()
    v_star = max_mean_cycle(mdp)
    out = {}
    for name, kwargs in DYNA_SETTINGS.items():
        runs = dyna_q(mdp, BUDGET, seeds=seeds(DYNA_EXTRA, start=100), **kwargs)
        out[name] = {"max_v": max_velocity(runs.rewards).tolist(),
                     "t85": [None if t is None else int(t) for t in steps_to_fraction(runs.rewards, v_star)]}
    return out
