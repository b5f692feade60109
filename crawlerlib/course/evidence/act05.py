"""Act 5's evidence: more 7-D Bayesian searches than a live cell affords, and the sweep they are compared with.

One search is one draw: its top 10 evaluations are not ten independent votes, so a claim about what "the
BO consistently picks" needs the search as its unit. The notebook runs three 7-D searches live; the build runs
``N_EXTRA`` more, the same search on independent streams (its own evaluation seeds and BO seed), at the
notebook's budget for the 7-D search (100,000 steps, the budget of the study's 0.38, act 3).

* ``act5_searches_7d``: per search, the parameters and scores of every evaluation (the notebook reads the
  top 10 and the winner from them), and its winner re-evaluated on the act's 20 fresh seeds together with the
  same recipe with α held constant at its start and at its end value.
* ``act5_sweep_100k``: the α = 0.5 sweep along the ε decay at 100,000 steps on the same 20 fresh seeds.
* ``act5_searches_2d``: ``N_EXTRA2`` more 2-D searches (α, ε decay) at the notebook's 50,000 steps, the ε decays
  of each one's last 10 choices (claim C5.1 asks where EI ends up, search by search).
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from ... import agents, elementary, hpo, metrics
from ...agents import schedules
from ...mdp import CrawlerMDP
from ...seeding import seed, seeds
from . import declare

BUDGET7 = 100_000
N_EXTRA = 5
BOUNDS7 = {"alpha_start": (0.05, 1.0), "alpha_end": (0.05, 1.0), "alpha_decay": (1_000, 100_000), "gamma": (0.8, 0.995),
           "eps_start": (0.5, 1.0), "eps_end": (0.0, 0.2), "eps_decay": (1_000, 200_000)}
LOG7 = ("alpha_start", "alpha_end", "alpha_decay", "eps_decay")
#: the notebook's 2-D search: budget, bounds, and its three searches' seeds (the build's start past them)
BUDGET2 = 50_000
BOUNDS2 = {"alpha": (0.05, 1.0), "decay": (1_000, 200_000)}
N_EXTRA2 = 7
SWEEP_DECAYS = [int(d) for d in np.unique(elementary.geomspace(5_000, 200_000, 12).astype(int))]


def check_seeds():
    """The act's 20 fresh seeds for re-evaluation (the notebook's CHECK_SEEDS)."""
    return seeds(20, start=100)


def recipe(p: dict) -> dict:
    """The agent's keyword arguments for a point of the 7-D space."""
    return dict(alpha=schedules.linear(p["alpha_start"], p["alpha_end"], int(p["alpha_decay"])), gamma=p["gamma"],
                epsilon=schedules.linear(p["eps_start"], p["eps_end"], int(p["eps_decay"])))


def max_v(mdp, run_seeds, budget: int = BUDGET7, **config) -> np.ndarray:
    return metrics.max_velocity(agents.q_learning(mdp, budget=budget, seeds=run_seeds, **config).rewards)


def re_evaluate(mdp, winner: dict) -> dict:
    """The winner on the fresh seeds, and the same recipe with α constant at its start and at its end value."""
    flat_start = winner | {"alpha_end": winner["alpha_start"]}
    flat_end = winner | {"alpha_start": winner["alpha_end"]}
    return {name: max_v(mdp, check_seeds(), **recipe(p)).tolist()
            for name, p in (("winner", winner), ("flat_start", flat_start), ("flat_end", flat_end))}


def search7(mdp, k: int):
    """The k-th extra 7-D search: evaluation seeds 200 + 3k …, BO stream seed(300 + k) (disjoint from the notebook's)."""
    return hpo.bayes_opt(lambda p: max_v(mdp, seeds(3, start=200 + 3 * k), **recipe(p)).mean(), BOUNDS7, log=LOG7,
                         n_init=15, n_iter=45, seed=seed(300 + k))


@declare("act5_searches_7d", act=5, description=f"{N_EXTRA} more 7-D Bayesian searches at 100k steps, winners re-evaluated")
def _searches():
    mdp = CrawlerMDP()

    def one(k):
        result = search7(mdp, k)
        winner = {name: float(result.best[name]) for name in BOUNDS7}
        return {"params": result.params.tolist(), "y": result.y.tolist(), "winner": winner,
                "fresh": re_evaluate(mdp, winner)}

    with ThreadPoolExecutor(max_workers=2) as pool:  # the GP's numerics release the GIL: both cores
        searches = list(pool.map(one, range(N_EXTRA)))
    return {"names": list(BOUNDS7), "searches": searches}


@declare("act5_sweep_100k", act=5, description="the α = 0.5 sweep along the ε decay at 100k steps, 20 fresh seeds")
def _sweep():
    mdp = CrawlerMDP()
    result = hpo.sweep(mdp, [dict(budget=BUDGET7, alpha=0.5, gamma=0.95, eps_decay=d) for d in SWEEP_DECAYS], check_seeds(),
                       progress=False)
    return {"decays": SWEEP_DECAYS, "max_v": result.max_v.tolist()}


def search2(mdp, k: int):
    """The k-th extra 2-D search: evaluation seeds 400 + 3k …, BO stream seed(400 + k) (disjoint from the notebook's)."""
    return hpo.bayes_opt(lambda p: max_v(mdp, seeds(3, start=400 + 3 * k), budget=BUDGET2, alpha=p["alpha"], gamma=0.95,
                                         eps_decay=int(p["decay"])).mean(),
                         BOUNDS2, log=("alpha", "decay"), n_init=10, n_iter=30, seed=seed(400 + k))


@declare("act5_searches_2d", act=5, description=f"{N_EXTRA2} more 2-D Bayesian searches at 50k steps, their last choices")
def _searches_2d():
    mdp = CrawlerMDP()
    with ThreadPoolExecutor(max_workers=2) as pool:
        searches = list(pool.map(lambda k: search2(mdp, k), range(N_EXTRA2)))
    return {"late_decays": [b.params[-10:, 1].tolist() for b in searches]}
