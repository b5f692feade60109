"""The challenge's splits: a public one to practise on, and a held-out one to grade with.

* :func:`public_split`: the study's crawler (36 × 52), ten published seeds, 30,000 steps a seed.
* :func:`heldout_split`: seeds spawned (``SeedSequence``) from an instructor's secret, on variants
  an agent has not been tuned on: the standard crawler with unseen seeds, CS188's own 9 × 13
  resolution, and the slippery floor of appendix A1 (p = 0.1). Without the secret its seeds cannot
  be recomputed; its name carries a commitment (a hash of the secret), so two gradings can be seen
  to use the same secret without revealing it.

Every variant knows its optimum: v* by Karp's maximum mean cycle on a firm floor, the optimal gain
(relative value iteration, :func:`crawlerlib.planning.average_reward`) on a slippery one.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .. import _validate, planning
from ..mdp import CrawlerMDP
from ..metrics import WINDOW

#: steps per seed in both splits: R-MAX's t85 (the study's 7,595) and Dyna-Q's (23,460) fall inside it
BUDGET = 30_000
#: the public split's seeds, published
PUBLIC_SEEDS = tuple(range(10))
#: seeds per variant of the held-out split
HELDOUT_SEEDS = 5
#: the held-out slippery floor: appendix A1's main setting
HELDOUT_SLIP = 0.1
#: the shortest secret accepted (a guessable secret makes the held-out seeds guessable)
MIN_SECRET = 8


@dataclass(frozen=True)
class Variant:
    """One crawler of a split, with the seeds and budget every agent is run on."""

    name: str
    n_arm: int
    n_hand: int
    slip: float
    budget: int
    seeds: tuple

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name={self.name!r} is invalid: expected a non-empty string")
        _validate.integer("budget", self.budget, low=WINDOW)  # t85 and max_v need a full window
        object.__setattr__(self, "seeds", tuple(int(s) for s in _validate.seeds(self.seeds)))
        _ = self.mdp  # checks n_arm, n_hand and slip

    @cached_property
    def mdp(self) -> CrawlerMDP:
        return CrawlerMDP(self.n_arm, self.n_hand, slip=self.slip)

    @cached_property
    def v_star(self) -> float:
        """The optimum a run is scored against: Karp's v* (firm floor) or the optimal gain (slippery)."""
        if self.slip == 0:
            return planning.max_mean_cycle(self.mdp)
        return planning.average_reward(self.mdp, tol=1e-10).gain


@dataclass(frozen=True)
class Split:
    """A named set of variants. ``secret_commitment`` is None for a public split."""

    name: str
    variants: tuple
    secret_commitment: str | None = None

    @property
    def runs(self) -> list[tuple[Variant, int, int]]:
        """Every (variant, run index, seed) of the split, in grading order."""
        return [(v, k, seed) for v in self.variants for k, seed in enumerate(v.seeds)]

    @property
    def public(self) -> bool:
        return self.secret_commitment is None


def public_split(seeds=PUBLIC_SEEDS, budget: int = BUDGET) -> Split:
    """The split to practise on: the study's crawler, the published ``seeds``, ``budget`` steps each.

    With other seeds or budget than the published ones the split is named after them, so that a board
    never ranks it beside the official one.
    """
    variant = Variant("standard 36x52", 36, 52, 0.0, budget, tuple(seeds))
    official = variant.seeds == PUBLIC_SEEDS and variant.budget == BUDGET
    name = "public" if official else f"public-{variant.seeds[0]}+{len(variant.seeds)}-{variant.budget}"
    return Split(name, (variant,))


def commitment(secret: str) -> str:
    """A public fingerprint of ``secret`` (16 hex digits of a SHA-256): it names the held-out split."""
    return hashlib.sha256(b"crawlerlib-challenge-commitment\0" + _secret(secret).encode()).hexdigest()[:16]


def _secret(secret) -> str:
    if not isinstance(secret, str) or len(secret) < MIN_SECRET:
        shown = "<hidden>" if isinstance(secret, str) else repr(secret)
        raise ValueError(f"secret={shown} is invalid: expected a string of at least {MIN_SECRET} characters")
    return secret


def heldout_split(secret: str, seeds_per_variant: int = HELDOUT_SEEDS, budget: int = BUDGET) -> Split:
    """The grading split of ``secret``: its seeds are spawned from the secret with ``SeedSequence``.

    Variants: the standard crawler (unseen seeds), CS188's 9 × 13, and the slippery floor
    (p = :data:`HELDOUT_SLIP`), each with ``seeds_per_variant`` seeds of ``budget`` steps.
    """
    secret = _secret(secret)
    n = _validate.integer("seeds_per_variant", seeds_per_variant, low=1, high=1000)
    entropy = int.from_bytes(hashlib.sha256(b"crawlerlib-challenge-seeds\0" + secret.encode()).digest(), "big")
    streams = np.random.SeedSequence(entropy).spawn(3)
    # 63-bit seeds: what every agent of the library accepts
    seeds = [tuple(int(x) >> 1 for x in stream.generate_state(n, dtype=np.uint64)) for stream in streams]
    variants = (Variant("standard 36x52", 36, 52, 0.0, budget, seeds[0]),
                Variant("CS188 9x13", 9, 13, 0.0, budget, seeds[1]),
                Variant(f"slippery 36x52 p={HELDOUT_SLIP:g}", 36, 52, HELDOUT_SLIP, budget, seeds[2]))
    tag = commitment(secret)
    suffix = "" if (n, budget) == (HELDOUT_SEEDS, BUDGET) else f"-{n}x{budget}"
    return Split(f"heldout-{tag}{suffix}", variants, tag)
