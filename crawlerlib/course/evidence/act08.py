"""Act 8's evidence: the decay gradient on a fine grid near the optimum, at seven budgets and on many seeds, for
an optimum tight enough to test decay*/B (claim C8.3) and the laws fitted to it (C8.1, C8.2)."""

from __future__ import annotations

import numpy as np

from ... import elementary, hpo
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the act's recipe (notebooks/08_scaling_laws.py)
RECIPE = dict(alpha=0.5, gamma=0.95)
#: the page's five budgets but 10k (where nothing crawls), and one between each pair, so that a law's exponent is
#: fitted to seven optima rather than four
BUDGETS = (25_000, 35_000, 50_000, 70_000, 100_000, 150_000, 250_000)
#: the fine grid, ×1.15 a step: the page's coarse grid (×1.35 a step) puts the optimum between 43k and 113k at
#: every budget where something crawls, and the page asserts that it stays inside this grid's interior
FINE_DECAYS = np.unique(elementary.geomspace(30_000, 200_000, 15).astype(int))
#: seeds a budget, from seed 10 on (the page trains seeds 0 to 9). The ends of the fit decide the exponent (C8.1),
#: and 50k and 250k are C8.3's budgets: they get 300 seeds, the others 100. On 100 seeds at 50k and 200 at 250k,
#: two of four seed bases left C8.1 and C8.3 within a quarter width of an edge (the 50k optimum's interval reached
#: down to 1.07 against the band's 1.02); on 40 seeds of the coarse grid, a fourth seed base flipped C8.1
SEEDS_PER_BUDGET = {25_000: 300, 35_000: 100, 50_000: 300, 70_000: 100, 100_000: 100, 150_000: 100, 250_000: 300}


@declare("scaling_fine", act=8, description="the decay gradient on a fine grid near the optimum, seven budgets")
def _scaling_fine() -> dict:
    mdp = CrawlerMDP()
    out = {}
    for budget in BUDGETS:
        configs = [dict(budget=budget, eps_decay=int(d), **RECIPE) for d in FINE_DECAYS]
        out[str(budget)] = hpo.sweep(mdp, configs, seeds(SEEDS_PER_BUDGET[budget], start=10), progress=False).mean_v.tolist()
    return {"decays": FINE_DECAYS.tolist(), "mean_v": out}
