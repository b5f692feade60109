"""The random generator of every jitted kernel: one SplitMix64 word of state per run.

Each run owns a one-word SplitMix64 state, derived from its seed through
``numpy.random.SeedSequence``; a kernel never touches a shared generator, so a run's numbers
depend only on its seed, never on how runs are spread over threads. The states of a population
sit in rows of 64 bytes (one cache line, the word in column 0) so that threads advancing their
own generators never contend for the same line.

>>> states = seed_states([0, 1])   # one generator per seed
>>> u = uniform(states[0])          # a float in [0, 1), from Python or inside a kernel
>>> a = randint(states[0], 4)       # an integer in [0, 4)
"""

from __future__ import annotations

import numpy as np

from ._numba import jit_inline

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_TWO_POW_MINUS_53 = 1.0 / 9007199254740992.0


def seed_states(seeds) -> np.ndarray:
    """One independent generator per seed, spawned with ``SeedSequence``: shape (n_seeds, 8)."""
    states = np.zeros((len(seeds), 8), dtype=np.uint64)
    for k, seed in enumerate(seeds):
        states[k, 0] = np.random.SeedSequence(int(seed)).generate_state(1, dtype=np.uint64)[0]
    return states


@jit_inline
def next_u64(state):
    """Advance the SplitMix64 generator ``state`` (a row of :func:`seed_states`); 64 random bits."""
    state[0] += _GOLDEN
    z = state[0]
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    return z ^ (z >> np.uint64(31))


@jit_inline
def uniform(state):
    """A float in [0, 1)."""
    return float(next_u64(state) >> np.uint64(11)) * _TWO_POW_MINUS_53


@jit_inline
def randint(state, n):
    """An integer in [0, n)."""
    return int(uniform(state) * n)
