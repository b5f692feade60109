"""Act 9's evidence: more seeds on the α axis, whose five optima claim C9.1 compares with the study's."""

from __future__ import annotations

import numpy as np

from ... import elementary, hpo
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the act's budget and decay grid (notebooks/09_recipe_twist.py), γ = 0.95 on the α axis
BUDGET = 300_000
DECAYS = np.unique(elementary.geomspace(5_000, 900_000, 14).astype(int))
#: the α values, and the seeds added to the page's ten. On ten more seeds at α = 0.3 and 0.5 only, the α = 0.15
#: optimum read 198k [180k, 205k] on seed base 0 and 142k [142.2k, 142.6k] on base 250000, against a band edge at
#: 168k: an optimum on a flat top sits on a grid point in every bootstrap draw, so ten seeds left its interval falsely
#: narrow. Forty seeds at every α
ALPHAS = (0.05, 0.15, 0.3, 0.5, 0.8)
EXTRA = 30


@declare("alpha_seeds", act=9, description=f"the α axis at every α on {EXTRA} more seeds (10 to {9 + EXTRA})")
def _alpha_seeds() -> dict:
    mdp = CrawlerMDP()
    out = {}
    for alpha in ALPHAS:
        result = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(d), alpha=alpha, gamma=0.95) for d in DECAYS],
                           seeds(EXTRA, start=10), progress=False)
        out[str(alpha)] = result.mean_v.tolist()
    return {"decays": DECAYS.tolist(), "mean_v": out}
