"""Act 8's evidence: ten more seeds of the decay gradient at every budget, for an interpolated optimum tight enough
to test decay*/B (claim C8.3) and the laws fitted to it (C8.1, C8.2)."""

from __future__ import annotations

import numpy as np

from ... import elementary, hpo
from ..._seeding import seeds
from ...mdp import CrawlerMDP
from . import declare

#: the act's recipe, budgets and grid (notebooks/08_scaling_laws.py)
RECIPE = dict(alpha=0.5, gamma=0.95)
BUDGETS = (10_000, 25_000, 50_000, 100_000, 250_000)
DECAYS = np.unique(elementary.geomspace(1_000, 400_000, 20).astype(int))
#: seeds added to the page's ten, by budget: 60 at 50k, whose optimum's interval straddles C8.3's band on 20 and on 40;
#: 30 at the other budgets where something crawls, so that C8.1's exponent, fitted to four optima, clears its band's
#: edge by more than a quarter of its interval (on 20 seeds it came within 0.17 of it, and a fourth seed base flipped it)
EXTRA = {10_000: 10, 25_000: 30, 50_000: 60, 100_000: 30, 250_000: 30}


@declare("scaling_seeds", act=8, description="the decay gradient at five budgets on more seeds (from seed 10 on)")
def _scaling_seeds() -> dict:
    mdp = CrawlerMDP()
    out = {}
    for budget in BUDGETS:
        extra = seeds(EXTRA[budget], start=10)  # the page trains seeds 0 to 9
        result = hpo.sweep(mdp, [dict(budget=budget, eps_decay=int(d), **RECIPE) for d in DECAYS], extra, progress=False)
        out[str(budget)] = result.mean_v.tolist()
    return {"decays": DECAYS.tolist(), "mean_v": out}
