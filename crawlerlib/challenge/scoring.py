"""Scores against the exact optimum: per seed, per variant, and the one number a board ranks by.

Per seed (the course's definitions, :mod:`crawlerlib.metrics`):

* ``t85``: the first step at which the trailing 1,000-step mean reward reaches 85 % of the variant's
  optimum (None: never within the budget). No agent can score below 1,000: the window must fill.
* ``max_v_pct``: max_v, the best trailing 1,000-step mean, as % of the optimum.
* ``greedy_pct``: greedy_v as % of the optimum: the exact long-run velocity from the start state of
  the policy the agent reports with ``greedy(s)`` after its last step (None without ``greedy``).

Per variant: the median of each over the seeds with the course's 90 % percentile-bootstrap interval
(a seed that never reaches 85 % counts as one step after the budget).

**The ranking score** is conservative: for each variant, the *upper* end of the interval of the
median t85, and then the worst (largest) of these over the split's variants. "Never" is worse than
any number of steps. So an agent ranks high only if it is fast on most seeds (one lucky seed moves a
median little and its interval less), and, on the held-out split, on every variant: the score
says "with 90 % confidence the median agent of this kind gets to 85 % of v* within this many steps,
on its weakest variant". Ties (two "never"s) are broken by the worst variant's median max_v %.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, dataclass

import numpy as np

from .. import metrics, stats
from ..planning.chains import policy_velocity
from .splits import Variant

#: the confidence of every interval: the course's one default
CONFIDENCE = stats.CONFIDENCE
#: bootstrap resamples of a median, and the resampling's fixed seed (the same interval every time)
N_BOOT, BOOT_SEED = 2000, 0
#: the fraction of the optimum t85 measures the steps to
FRACTION = 0.85


@dataclass(frozen=True)
class SeedScore:
    """What one run (a variant and a seed) scored, or why it failed."""

    variant: str
    run: int
    seed: int
    ok: bool
    kind: str | None
    reason: str | None
    step: int | None
    t85: int | None
    max_v_pct: float
    greedy_pct: float | None
    rewards_sha256: str
    seconds: float
    loop_seconds: float | None = None

    def row(self, public: bool) -> dict:
        """The board's record of this run; a held-out run's seed is left out (its index stays)."""
        out = asdict(self)
        if not public:
            out.pop("seed")
        return out


def rewards_digest(rewards) -> str:
    """SHA-256 of a reward trace's float64 bytes: two runs hash the same only if every reward agrees."""
    return hashlib.sha256(np.ascontiguousarray(rewards, dtype="<f8").tobytes()).hexdigest()


def greedy_velocity(variant: Variant, mask) -> float:
    """greedy_v of the policy that takes, in each state, one of the actions marked in ``mask``
    (n_states, n_actions), uniformly: exact, from the start state, on the variant's floor."""
    mask = np.asarray(mask, dtype=bool)
    mdp = variant.mdp
    if mask.shape != mdp.T.shape or not mask.any(axis=1).all():
        raise ValueError(f"mask of shape {mask.shape} is invalid: expected {mdp.T.shape} with an action in every state")
    if variant.slip == 0:
        return float(metrics.greedy_velocity(mdp, mask.astype(np.float64)))  # the course's greedy_v, its tie rule
    weights = mask / mask.sum(axis=1, keepdims=True)
    return policy_velocity(mdp.successors, mdp.probabilities, mdp.outcome_rewards, weights, mdp.start)


def score_run(variant: Variant, run: int, seed: int, rewards, greedy_mask, seconds: float = 0.0,
              loop_seconds: float | None = None) -> SeedScore:
    """The scores of one complete run from its reward trace and greedy mask (None: no greedy)."""
    v_star = variant.v_star
    t85 = metrics.steps_to_fraction(rewards, v_star, FRACTION)
    max_v = metrics.max_velocity(rewards)
    greedy = None if greedy_mask is None else 100.0 * greedy_velocity(variant, greedy_mask) / v_star
    return SeedScore(variant.name, run, seed, True, None, None, None, t85, 100.0 * max_v / v_star, greedy,
                     rewards_digest(rewards), seconds, loop_seconds)


def failed_run(variant: Variant, run: int, seed: int, kind: str, reason: str, step, rewards, seconds: float) -> SeedScore:
    """A run that did not finish: it counts as never reaching 85 %, with max_v 0."""
    return SeedScore(variant.name, run, seed, False, kind, reason, step, None, 0.0, None, rewards_digest(rewards), seconds)


@dataclass(frozen=True)
class Interval:
    """A median over seeds with its 90 % bootstrap interval."""

    median: float
    low: float
    high: float

    @classmethod
    def of(cls, values) -> Interval:
        s = metrics.summarize(values, confidence=CONFIDENCE, n_boot=N_BOOT, seed=BOOT_SEED)
        return cls(s.median, s.ci_low, s.ci_high)


@dataclass(frozen=True)
class VariantSummary:
    """One variant's medians and intervals; t85's are in steps, "never" counted as ``budget + 1``."""

    variant: str
    v_star: float
    budget: int
    n: int
    failed: int
    t85: Interval
    max_v_pct: Interval
    greedy_pct: Interval | None

    @property
    def score(self) -> float:
        """The upper end of the median t85's interval; infinity if it reaches past the budget ("never")."""
        return float("inf") if self.t85.high > self.budget else self.t85.high

    def row(self) -> dict:
        out = asdict(self)
        out["score"] = None if self.score == float("inf") else self.score
        return out


def summarize(variant: Variant, scores: list[SeedScore]) -> VariantSummary:
    """Medians and intervals of ``scores`` (this variant's runs) over their seeds."""
    if not scores:
        raise ValueError(f"scores=[] is invalid: variant {variant.name!r} has no runs")
    t85 = metrics.steps_or_never([s.t85 for s in scores], variant.budget)
    greedy = [s.greedy_pct for s in scores]
    greedy_interval = Interval.of(greedy) if all(g is not None for g in greedy) else None
    return VariantSummary(variant.name, variant.v_star, variant.budget, len(scores), sum(not s.ok for s in scores),
                          Interval.of(t85), Interval.of([s.max_v_pct for s in scores]), greedy_interval)


def ranking_key(summaries) -> tuple:
    """Sort key of a grading (smaller ranks higher): the worst variant's score, then its median max_v %."""
    summaries = list(summaries)
    return (max(s.score for s in summaries), -min(s.max_v_pct.median for s in summaries))


def never_text(steps, budget: int) -> str:
    """A t85 (or a score) for people: "never" past the budget, otherwise whole steps with thousands separators."""
    return "never" if steps is None or steps > budget else f"{steps:,.0f}"
