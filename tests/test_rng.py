"""The agents' random generator (crawlerlib._numba): SplitMix64, one word of state per run.

The plain-Python agents of acts 3, 12, 13 and A1 call ``uniform`` and ``randint`` from Python and must
draw exactly the numbers the compiled kernels draw, so the helpers are tested here as those notebooks
call them, against a reference written with Python integers.
"""

import numpy as np
import pytest

from crawlerlib._numba import jit
from crawlerlib.rng import randint, seed_states, uniform

MASK = (1 << 64) - 1


def splitmix64(word):
    """The reference: (next state, 64 output bits), from the published SplitMix64 constants."""
    word = (word + 0x9E3779B97F4A7C15) & MASK
    z = word
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return word, z ^ (z >> 31)


@pytest.mark.parametrize("seed", [0, 1, 12345])
def test_uniform_called_from_python_is_splitmix64(seed):
    state = seed_states([seed])[0]
    word = int(state[0])
    for _ in range(200):
        word, bits = splitmix64(word)
        assert uniform(state) == (bits >> 11) / 2.0 ** 53
        assert int(state[0]) == word


def test_randint_is_the_integer_part_of_uniform_times_n_and_stays_in_range():
    a, b = seed_states([7])[0], seed_states([7])[0]
    for n in [1, 2, 3, 4, 52, 1872] * 50:
        k = randint(a, n)
        assert 0 <= k < n and k == int(uniform(b) * n)


@jit
def _draws_in_a_kernel(state, n):
    out = np.empty(n)
    for i in range(n):
        out[i] = uniform(state)
    return out


def test_the_helpers_draw_from_python_what_a_kernel_draws():
    in_kernel, from_python = seed_states([3])[0], seed_states([3])[0]
    expected = _draws_in_a_kernel(in_kernel, 500)
    assert np.array_equal([uniform(from_python) for _ in range(500)], expected)
    assert in_kernel[0] == from_python[0]


def test_every_seed_gets_its_own_cache_line_and_its_own_stream():
    states = seed_states(range(64))
    assert states.shape == (64, 8) and states.dtype == np.uint64 and states.strides[0] == 64
    assert len(set(states[:, 0].tolist())) == 64 and not states[:, 1:].any()
    assert np.array_equal(seed_states([5, 9])[1], seed_states([9])[0])  # a run's stream depends on its seed only
