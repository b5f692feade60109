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
import warnings
from pathlib import Path

import numpy as np


def _writable(folder: Path) -> bool:
    """Whether ``folder`` exists or can be made, and a file can be written in it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder):
            pass
        return True
    except OSError:
        return False


def _cache_setting() -> bool:
    """Choose where numba caches compiled kernels; False means no cache (compile at each start).

    numba caches next to the source when it can write there. For a read-only install it needs
    a per-user folder, set through NUMBA_CACHE_DIR before numba is first imported. A folder is
    used only after a test write succeeds; if none can be written, the kernels still run,
    uncached, and one warning says so. (A shared temporary folder is never used: another user
    could plant compiled code there.)
    """
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if chosen:
        if _writable(Path(chosen)):
            return True
        reason = f"NUMBA_CACHE_DIR={chosen!r} cannot be written"
    else:
        if _writable(Path(__file__).resolve().parent / "__pycache__"):
            return True
        per_user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "crawlerlib-numba"
        if _writable(per_user):
            os.environ["NUMBA_CACHE_DIR"] = str(per_user)
            return True
        reason = f"neither the package folder nor {per_user} can be written"
    warnings.warn(f"crawlerlib: {reason}; numba kernels run without a compile cache (each start compiles them)",
                  RuntimeWarning, stacklevel=3)
    return False


CACHE = _cache_setting()

import numba  # noqa: E402  (must follow the cache set-up)

jit = numba.njit(cache=CACHE, nogil=True)
#: for the small helpers of the hot loops: inlined into the caller at numba's IR level
jit_inline = numba.njit(cache=CACHE, nogil=True, inline="always")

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
