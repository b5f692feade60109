"""The course's own agents as baseline rows of the board: tabular Q-learning, Dyna-Q, R-MAX tuned and
R-MAX guaranteed.

They run as the library's agents (:mod:`crawlerlib.agents`), on each variant's crawler with the
split's seeds and budget, and are scored by the same code as a student's agent. Not through the
harness's protocol, on purpose: these are the jitted implementations every act measures, so a
baseline row is the course's own number (a second, step-by-step Python copy of each algorithm would
be a different implementation, and R-MAX's planning in Python would not fit the grading budget).
Two differences follow, both stated on the board: their slips are drawn by the agents' own streams
(the same floor, other draws), and the library's limits are not the harness's.

The guaranteed R-MAX sets R_max to the variant's largest reward, which a student's agent is not
told: it is the R-MAX whose PAC bound holds (act 13).
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

from .. import agents
from .leaderboard import package_version
from .scoring import SeedScore, score_run
from .splits import Variant

RECIPE = dict(alpha=0.5, gamma=0.99)


@dataclass(frozen=True)
class Baseline:
    """A library agent with its settings; ``r_max_from_rewards`` sets R-MAX's R_max to the largest reward."""

    name: str
    agent: str
    kwargs: dict = field(default_factory=dict)
    r_max_from_rewards: bool = False

    def settings(self, variant: Variant) -> dict:
        kwargs = dict(self.kwargs)
        if self.r_max_from_rewards:
            kwargs["optimistic_reward"] = float(np.max(variant.mdp.R))
        return kwargs

    @property
    def sha256(self) -> str:
        """What identifies the baseline on the board (in place of a file's hash): its spec and the library version."""
        spec = json.dumps(dict(agent=self.agent, kwargs=self.kwargs, r_max_from_rewards=self.r_max_from_rewards,
                               version=package_version()), sort_keys=True)
        return hashlib.sha256(spec.encode()).hexdigest()


#: the baselines, by name (the one list of them)
BASELINES = {b.name: b for b in (
    Baseline("baseline: Q-learning ε-greedy", "q_learning", RECIPE),
    Baseline("baseline: Dyna-Q n = 50", "dyna_q", RECIPE | dict(n_planning=50)),
    Baseline("baseline: R-MAX tuned (R_max = 1)", "r_max", dict(optimistic_reward=1.0, m=1, sweeps=20, gamma=0.99)),
    Baseline("baseline: R-MAX guaranteed (R_max = max R)", "r_max", dict(m=1, sweeps=20, gamma=0.99), True),
)}


def get(name: str) -> Baseline:
    if not isinstance(name, str) or name not in BASELINES:
        raise ValueError(f"name={name!r} is invalid: expected one of {sorted(BASELINES)}")
    return BASELINES[name]


def run_baseline(name: str, variant: Variant, runs) -> list[SeedScore]:
    """Train baseline ``name`` on ``variant`` for the runs ``[(run index, seed), …]`` and score each seed
    (a task an executor can run: it returns scores, not reward traces)."""
    baseline = get(name)
    runs = list(runs)
    seeds = [seed for _, seed in runs]
    result = agents.get(baseline.agent)(variant.mdp, budget=variant.budget, seeds=seeds, **baseline.settings(variant))
    maximal = result.Q == result.Q.max(axis=2, keepdims=True)  # the agents' tie rule: uniform among the maximal
    return [score_run(variant, k, seed, result.rewards[i], maximal[i]) for i, (k, seed) in enumerate(runs)]
