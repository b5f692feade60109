"""The one way the course turns a seed into random streams: ``numpy.random.SeedSequence`` (public: the
evidence, the optimizers and the widgets all spawn their streams here, and so may a student's code).

A seed names a root sequence; every independent stream a computation needs (a tournament's
generator, each member's or run's generator, each restart of an optimizer) is a *spawned* child
of it. Children never collide, whatever the seed or the number of streams, unlike ``seed + k``
or ``seed * 1000 + k`` offsets, where two seeds can share a stream.
"""

from __future__ import annotations

import numpy as np

from . import _validate
from .paths import seed_base


def root(seed, name: str = "seed") -> np.random.SeedSequence:
    """The root sequence of ``seed`` (a non-negative int; bools are refused)."""
    return np.random.SeedSequence(_validate.integer(name, seed, low=0))


def spawn(seed, n: int, name: str = "seed") -> list:
    """``n`` independent child sequences of ``seed``."""
    return root(seed, name).spawn(n)


def generators(seed, n: int, name: str = "seed") -> list:
    """``n`` independent NumPy generators spawned from ``seed``."""
    return [np.random.default_rng(child) for child in spawn(seed, n, name)]


def kernel_states(sequences) -> np.ndarray:
    """One jitted-kernel generator state per sequence (the layout of :func:`crawlerlib.rng.seed_states`)."""
    states = np.zeros((len(sequences), 8), dtype=np.uint64)
    for k, sequence in enumerate(sequences):
        states[k, 0] = sequence.generate_state(1, dtype=np.uint64)[0]
    return states


def seeds(n: int, start: int = 0) -> range:
    """The course's seeds ``start … start + n − 1``, shifted by the seed base of the run.

    Every notebook takes its seeds from here, so that one setting (``CRAWLERLIB_SEED_BASE``)
    re-runs the whole course on a disjoint set and shows which verdicts depend on the seeds.
    """
    n = _validate.positive_int("n", n)
    start = _validate.integer("start", start, low=0)
    base = seed_base()
    return range(base + start, base + start + n)


def seed(k: int = 0) -> int:
    """The course's ``k``-th seed, shifted like :func:`seeds` (for a search's or a figure's own stream)."""
    return seeds(1, k)[0]
