"""Act 14's evidence: the two Dyna agents on more seeds (C14.1, C14.2, C14.6, C14.7; act 15's C15.4 reads it too),
and the tuned R-MAX on more seeds (C14.3).

Dyna-Q is bimodal (a share of seeds crawls near v*, the rest stall): ten seeds put its median in either mode.
C14.3 reads "all three seeds reach 0.901" as a failure rate of at most 0.21: on the page's 60 seeds, a seed base
where 6 of 60 fell short left the exact interval's upper end within a quarter width of that bound.
"""

from __future__ import annotations

from ...agents import dyna_q, r_max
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


#: the tuned R-MAX of the line-up (crawlerlib.experiments.FULL_ARC[6]; the notebook checks it is the same), and its seeds
#: beyond the page's 60 (0-9 and 100-149): 150 to 150 + RMAX_EXTRA - 1
RMAX_SETTINGS = {"optimistic_reward": 1.0, "m": 1, "sweeps": 20, "gamma": 0.99}
RMAX_BUDGET = 10_000
RMAX_EXTRA = 150


@declare("rmax_more_seeds", act=14, description=f"the tuned R-MAX (10k steps) on {RMAX_EXTRA} more seeds")
def _rmax():
    mdp = CrawlerMDP()
    runs = r_max(mdp, RMAX_BUDGET, seeds=seeds(RMAX_EXTRA, start=150), **RMAX_SETTINGS)
    return {"max_v": max_velocity(runs.rewards).tolist(),
            "t85": [None if t is None else int(t) for t in steps_to_fraction(runs.rewards, max_mean_cycle(mdp))]}
