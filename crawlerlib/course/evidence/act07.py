"""Act 7's evidence: repeated runs of the evolutionary band loop (claims C7.2 and C7.4 rest on more than one run), and
more seeds at every decay of the gradient sweep (claim C7.1's cliff is decided by half the seeds of one decay)."""

from __future__ import annotations

import numpy as np

from ... import elementary, hpo
from ...mdp import CrawlerMDP
from ...parallel import run_all
from ...seeding import seed, seeds
from . import declare

#: the act's recipe and budget (notebooks/07_schedule_cliff.py)
RECIPE = dict(alpha=0.5, gamma=0.95)
BUDGET = 50_000
#: loop runs besides the notebook's own: each on its own sampling stream and its own five training seeds
#: 40 runs with the page's left C7.4's median centre / budget (1.18–1.20 on five seed bases) within a quarter width of
#: its band's edge at 1.25 on four of them; 160 narrow its interval by 2, enough for a median of up to about 1.21
LOOPS = 159


def _loop(k: int, mdp: CrawlerMDP):
    training = seeds(5, start=100 + 5 * k)

    def score(values):
        result = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(v), **RECIPE) for v in values],
                           seeds=training, progress=False)
        return result.mean_v.mean(axis=1)

    return hpo.evolve_band(score, low=2_000, high=150_000, population=10, generations=5, keep=0.3, seed=seed(200 + k))


@declare("band_loops", act=7, description=f"{LOOPS} more runs of the evolutionary band loop, 5 generations each")
def _band_loops() -> dict:
    mdp, runs = CrawlerMDP(), [None] * LOOPS

    def one(k):  # each loop has its own streams: two at a time (a loop's 5 seeds leave a core idle) change no number
        runs[k] = _loop(k, mdp)

    run_all(one, LOOPS)
    return {"centres": [float(r.centre[-1]) for r in runs],
            "bands": [[float(r.bands[-1][0]), float(r.bands[-1][1])] for r in runs]}


#: seeds per decay besides the page's 5, at every decay of its gradient sweep
MORE_SEEDS = 25


def sweep_decays():
    """The page's 50-point grid of ε decays (section 1)."""
    return np.unique(elementary.geomspace(2_000, 150_000, 50).astype(int))


@declare("cliff_more_seeds", act=7, description=f"{MORE_SEEDS} more seeds at each of the gradient sweep's decays")
def _cliff_more_seeds() -> dict:
    decays = sweep_decays()
    result = hpo.sweep(CrawlerMDP(), [dict(budget=BUDGET, eps_decay=int(d), **RECIPE) for d in decays],
                       seeds=seeds(MORE_SEEDS, start=300), progress=False)
    return {"decays": decays.tolist(), "mean_v": result.mean_v.tolist()}
