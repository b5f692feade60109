"""Act 6's evidence: more PBT runs of the two variants claim C6.1 compares (Pure against Baseline), whose ratio of
medians is wide on the page's 10 runs each."""

from __future__ import annotations

from ... import hpo, metrics
from ...mdp import CrawlerMDP
from ...seeding import seeds
from . import declare

#: the act's PBT (notebooks/06_population_based_training.py)
SETTINGS = dict(members=16, budget=100_000, interval=5_000)
#: PBT runs per variant besides the page's 10, on seeds of their own
RUNS = 30


def best_max_v(result) -> float:
    """A PBT run's best member max_v (the page's ``best_max_v``)."""
    return float(metrics.max_velocity(result.rewards.reshape(-1, result.rewards.shape[-1])).max())


@declare("pbt_more_runs", act=6, description=f"{RUNS} more PBT runs each of Baseline and Pure")
def _pbt_more_runs() -> dict:
    mdp = CrawlerMDP()
    return {variant: [best_max_v(r) for r in hpo.pbt_runs(mdp, variant, seeds(RUNS, start=50), **SETTINGS)]
            for variant in ("baseline", "pure")}
