"""Act 4's evidence: the sweeps its claim check needs, on more seeds and a finer grid than a live cell affords.

* ``act4_fine_sweep``: the 50,000-step sweep again, on 12 decays spaced ×1.18 apart from 20,000 to 120,000
  (the study's optimum, 26,000, and the course's, near the budget, both inside), 100 seeds: the optimum to
  within a grid step, where the study's grid (and the course's widened one) leaves it to within ×2. (On 20 seeds
  the curve's flat top let the bootstrap optimum, widened to its neighbours, reach from 38k to 87k on one seed base.)
* ``act4_scaling``: the sweep of decays proportional to the budget (0.1·B … 3·B) at 30k, 50k, 60k and 120k
  steps, 60 seeds: decay*/B and the fitted k with bootstrap intervals that clear the margin. (On 20 seeds the
  120k optimum moved between the fractions 0.6 and 0.8 from one seed base to another, and on one base C4.2's
  spread came within an eighth of an interval of its edge.)

Both are per-seed mean velocities (and peaks), from which the notebook computes every optimum and interval.
"""

from __future__ import annotations

from ... import elementary, hpo
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

RECIPE = dict(alpha=0.5, gamma=0.95)  # the study's first recipe (acts 3 to 8)
N_SEEDS = 100
SCALING_SEEDS = 60
FINE_GRID = [int(d) for d in elementary.geomspace(20_000, 120_000, 12).round(-2)]
BUDGETS = [30_000, 50_000, 60_000, 120_000]
FRACTIONS = [0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0]


def _metrics(result) -> dict:
    return {"max_v": result.max_v.tolist(), "mean_v": result.mean_v.tolist()}


@declare("act4_fine_sweep", act=4, description=f"the 50k sweep on a finer grid near its optimum, 12 decays × {N_SEEDS} seeds")
def _fine():
    mdp = CrawlerMDP()
    result = hpo.sweep(mdp, [dict(budget=50_000, eps_decay=d, **RECIPE) for d in FINE_GRID], seeds(N_SEEDS), progress=False)
    return {"grid": FINE_GRID, "seeds": list(seeds(N_SEEDS))} | _metrics(result)


@declare("act4_scaling", act=4, description=f"decays proportional to the budget at 30k, 50k, 60k, 120k steps × "
                                           f"{SCALING_SEEDS} seeds")
def _scaling():
    mdp = CrawlerMDP()
    out = {"budgets": BUDGETS, "fractions": FRACTIONS, "seeds": list(seeds(SCALING_SEEDS))}
    for B in BUDGETS:
        result = hpo.sweep(mdp, [dict(budget=B, eps_decay=int(f * B), **RECIPE) for f in FRACTIONS], seeds(SCALING_SEEDS),
                           progress=False)
        out[str(B)] = _metrics(result)
    return out
