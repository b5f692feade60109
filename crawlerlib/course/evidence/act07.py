"""Act 7's evidence: repeated runs of the evolutionary band loop (claims C7.2 and C7.4 rest on more than one run)."""

from __future__ import annotations

from ... import hpo, seed, seeds
from ...mdp import CrawlerMDP
from . import declare

#: the act's recipe and budget (notebooks/07_schedule_cliff.py)
RECIPE = dict(alpha=0.5, gamma=0.95)
BUDGET = 50_000
#: loop runs besides the notebook's own: each on its own sampling stream and its own five training seeds
LOOPS = 6


def _loop(k: int):
    training = seeds(5, start=100 + 5 * k)

    def score(values):
        result = hpo.sweep(CrawlerMDP(), [dict(budget=BUDGET, eps_decay=int(v), **RECIPE) for v in values],
                           seeds=training, progress=False)
        return result.mean_v.mean(axis=1)

    return hpo.evolve_band(score, low=2_000, high=150_000, population=10, generations=5, keep=0.3, seed=seed(200 + k))


@declare("band_loops", act=7, description=f"{LOOPS} more runs of the evolutionary band loop, 5 generations each")
def _band_loops() -> dict:
    runs = [_loop(k) for k in range(LOOPS)]
    return {"centres": [float(r.centre[-1]) for r in runs],
            "bands": [[float(r.bands[-1][0]), float(r.bands[-1][1])] for r in runs]}
