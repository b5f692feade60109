"""Act 9's evidence: more seeds on the α axis where the optimum lies near claim C9.1's band edges (α = 0.3, 0.5)."""

from __future__ import annotations

import numpy as np

from ... import elementary, hpo
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the act's budget and decay grid (notebooks/09_recipe_twist.py), γ = 0.95 on the α axis
BUDGET = 300_000
DECAYS = np.unique(elementary.geomspace(5_000, 900_000, 14).astype(int))
#: the α values whose optima sit near C9.1's band edges, and the seeds added to the page's ten
ALPHAS = (0.3, 0.5)
EXTRA = 10


@declare("alpha_seeds", act=9, description=f"the α axis at α = 0.3 and 0.5 on {EXTRA} more seeds (10 to {9 + EXTRA})")
def _alpha_seeds() -> dict:
    mdp = CrawlerMDP()
    out = {}
    for alpha in ALPHAS:
        result = hpo.sweep(mdp, [dict(budget=BUDGET, eps_decay=int(d), alpha=alpha, gamma=0.95) for d in DECAYS],
                           seeds(EXTRA, start=10), progress=False)
        out[str(alpha)] = result.mean_v.tolist()
    return {"decays": DECAYS.tolist(), "mean_v": out}
