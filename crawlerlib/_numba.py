"""Numba set-up shared by every jitted kernel: the compile cache and a seedable RNG.

Each run owns a one-word SplitMix64 state, derived from its seed through
``numpy.random.SeedSequence``; a kernel never touches a shared generator, so a run's numbers
depend only on its seed, never on how runs are spread over threads. The states of a population
sit in rows of 64 bytes (one cache line, the word in column 0) so that threads advancing their
own generators never contend for the same line.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np


def _ensure_cache_dir() -> None:
    # numba caches next to the source when it can write there; for a read-only install it
    # needs somewhere else, and NUMBA_CACHE_DIR must be set before numba is first imported.
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    package_dir = Path(__file__).resolve().parent
    if not os.access(package_dir, os.W_OK):
        cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "crawlerlib-numba"
        try:
            cache.mkdir(parents=True, exist_ok=True)
        except OSError:
            cache = Path(tempfile.gettempdir()) / "crawlerlib-numba"
            cache.mkdir(parents=True, exist_ok=True)
        os.environ["NUMBA_CACHE_DIR"] = str(cache)


_ensure_cache_dir()

import numba  # noqa: E402  (must follow the cache set-up)

jit = numba.njit(cache=True, nogil=True)
#: for the small helpers of the hot loops: inlined into the caller at numba's IR level
jit_inline = numba.njit(cache=True, nogil=True, inline="always")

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
