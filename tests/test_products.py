"""crawlerlib.products: the textbook sums, in the documented order, bit for bit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import products


def _reference(a, b):
    """out[i, j] = ((0 + a[i,0] b[0,j]) + a[i,1] b[1,j]) + …, in a's own floating type."""
    zero = a.dtype.type(0)
    out = np.empty((a.shape[0], b.shape[1]), dtype=a.dtype)
    for i in range(a.shape[0]):
        for j in range(b.shape[1]):
            total = zero
            for k in range(a.shape[1]):
                total = a.dtype.type(total + a.dtype.type(a[i, k] * b[k, j]))
            out[i, j] = total
    return out


@settings(max_examples=80, deadline=None)
@given(st.integers(1, 12), st.integers(1, 9), st.integers(1, 12), st.sampled_from([np.float32, np.float64]), st.integers(0, 2**32 - 1))
def test_every_product_is_the_textbook_sum_in_order(n, k, m, dtype, seed):
    rng = np.random.default_rng(seed)
    a, b = rng.normal(size=(n, k)).astype(dtype), rng.normal(size=(k, m)).astype(dtype)
    want = _reference(a, b)
    assert np.array_equal(products.matmul(a, b), want)
    assert np.array_equal(products.matmul_tn(np.ascontiguousarray(a.T), b), want)
    assert np.array_equal(products.matmul_nt(a, np.ascontiguousarray(b.T)), want)
    assert products.matmul(a, b).dtype == dtype


def test_batched_products_are_one_product_per_matrix():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(4, 5, 3)), rng.normal(size=(4, 3, 2))
    got = products.matmul(a, b)
    assert got.shape == (4, 5, 2)
    for n in range(4):
        assert np.array_equal(got[n], products.matmul(a[n], b[n]))
    assert np.allclose(got, a @ b, rtol=1e-14, atol=1e-14)


def test_into_writes_over_what_was_there():
    a, b = np.ones((2, 3)), np.ones((3, 2))
    out = np.full((2, 2), 99.0)
    products.matmul_into(a, b, out)
    assert np.array_equal(out, np.full((2, 2), 3.0))


@pytest.mark.parametrize("a, b", [(np.ones((2, 3)), np.ones((2, 3))), (np.ones(3), np.ones(3)),
                                  (np.ones((2, 2, 2)), np.ones((3, 2, 2))), (np.ones((2, 2)), np.ones((1, 2, 2)))])
def test_mismatched_shapes_are_refused(a, b):
    with pytest.raises(ValueError, match="a and b of shapes"):
        products.matmul(a, b)
