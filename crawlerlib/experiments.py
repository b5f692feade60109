"""The course's reference experiments, defined once so that every act that shows them runs the
same thing (the same agents, budgets and seeds give the same numbers, bit for bit).

:data:`FULL_ARC` is act 14's line-up: every method of the study at its budget, from ε-greedy
Q-learning to R-MAX. :func:`run_methods` trains a line-up and :func:`summarize_methods` turns
the runs into the numbers the course reports.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from . import agents, metrics
from .paths import results_dir


@dataclass(frozen=True)
class Method:
    """One row of a comparison: a label, an agent, its budget and keyword arguments."""

    label: str
    agent: str
    budget: int
    kwargs: dict = field(default_factory=dict)
    family: str = "model-free"

    def run(self, mdp, seeds, progress: bool = False):
        return agents.get(self.agent)(mdp, budget=self.budget, seeds=seeds, progress=progress, **self.kwargs)


#: the recipe act 9 finds best, used by every tabular learner of acts 10, 12 and 14
RECIPE = dict(alpha=0.5, gamma=0.99)

FULL_ARC = (
    Method("ε-greedy", "q_learning", 100_000, RECIPE),
    Method("count bonus β = 0.5", "q_learning", 100_000, RECIPE | dict(exploration="count", beta=0.5)),
    Method("UCB1 c = 1", "q_learning", 100_000, RECIPE | dict(exploration="ucb", c=1.0)),
    Method("Dyna-Q n = 50", "dyna_q", 30_000, RECIPE | dict(n_planning=50), "model-based"),
    Method("Dyna-Q+ n = 50, κ = 1e-3", "dyna_q", 30_000, RECIPE | dict(n_planning=50, kappa=1e-3), "model-based"),
    Method("prioritized sweeping n = 50", "prioritized_sweeping", 30_000, RECIPE | dict(n_planning=50), "model-based"),
    Method("R-MAX m = 1, K = 20, R_max = 1 (tuned)", "r_max", 10_000,
           dict(optimistic_reward=1.0, m=1, sweeps=20, gamma=0.99), "model-based"),
)

#: model-free Q-learning given what it needs: ten times act 14's budget, ε decay scaled to it
LONG_EPSILON_GREEDY = Method("ε-greedy, 1M steps, decay scaled", "q_learning", 1_000_000, RECIPE)


def run_methods(mdp, methods, seeds, progress: bool = False) -> dict:
    """Train every method on ``seeds``: ``{label: Runs}``."""
    return {m.label: m.run(mdp, seeds, progress=progress) for m in methods}


@dataclass(frozen=True)
class MethodSummary:
    label: str
    family: str
    budget: int
    max_v: np.ndarray
    t85: list
    greedy_v: np.ndarray
    v_star: float

    @property
    def percent(self) -> np.ndarray:
        return metrics.percent_of_optimum(self.max_v, self.v_star)

    @property
    def t85_median(self):
        """Median t85 over seeds, counting "never" as infinitely late (None if most never get there)."""
        steps = np.array([np.inf if t is None else t for t in self.t85])
        median = np.median(steps)
        return None if not np.isfinite(median) else int(median)


def summarize_methods(mdp, methods, runs: dict, v_star: float) -> list[MethodSummary]:
    """max_v, t85 and greedy_v of every run of every method."""
    out = []
    for m in methods:
        r = runs[m.label]
        out.append(MethodSummary(m.label, m.family, m.budget, metrics.max_velocity(r.rewards),
                                 metrics.steps_to_fraction(r.rewards, v_star), metrics.greedy_velocity(mdp, r.Q), v_star))
    return out


# --- a line-up's summaries, kept for the next notebook ----------------------------------------------

@cache
def _source_hash() -> str:
    """A hash of the package's source: stored results are reused only by the code that computed them."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).resolve().parent.rglob("*.py")):
        digest.update(path.read_bytes())
    return digest.hexdigest()


def fingerprint(mdp, methods, seeds) -> str:
    """What a line-up's numbers depend on: the crawler, the methods, the seeds and the package's code."""
    what = repr((type(mdp).__name__, getattr(mdp, "n_arm", None), getattr(mdp, "n_hand", None), getattr(mdp, "slip", 0.0),
                 tuple(methods), [int(s) for s in seeds], _source_hash()))
    return hashlib.sha256(what.encode()).hexdigest()


def save_summaries(name: str, key: str, summaries) -> Path:
    """Store a line-up's summaries in ``build/line-ups/<name>.json`` under the :func:`fingerprint` ``key``."""
    rows = [asdict(s) | dict(max_v=[float(x) for x in s.max_v], greedy_v=[float(x) for x in s.greedy_v],
                             t85=[None if t is None else int(t) for t in s.t85]) for s in summaries]
    path = results_dir("line-ups") / f"{name}.json"
    path.write_text(json.dumps(dict(fingerprint=key, summaries=rows)))
    return path


def load_summaries(name: str, key: str) -> list[MethodSummary] | None:
    """The summaries stored under ``name`` if their fingerprint is ``key`` (same crawler, methods, seeds and
    code), else None: an act that shows a line-up another act trained reads it instead of re-training."""
    path = results_dir("line-ups") / f"{name}.json"
    try:
        stored = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if stored.get("fingerprint") != key:
        return None
    return [MethodSummary(r["label"], r["family"], r["budget"], np.array(r["max_v"]), r["t85"], np.array(r["greedy_v"]),
                          r["v_star"]) for r in stored["summaries"]]
