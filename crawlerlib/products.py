"""Matrix products in one fixed order of operations, so that they give the same bits on every machine.

A BLAS library multiplies matrices in blocks whose size, order and use of fused multiply-adds depend on
the CPU it finds (OpenBLAS has a kernel for each family: Prescott, Nehalem, Sandybridge, Haswell,
SkylakeX, Zen, ...), so ``a @ b`` can differ in its last bits from one machine to the next; a learning
run that multiplies small matrices a million times amplifies that into other rewards. The course's
products are small (minibatches of 32 to 128, layers of tens of units), where a plain loop is as fast
as BLAS, so every product here is the textbook sum

    out[i, j] = ((0 + a[i, 0] b[0, j]) + a[i, 1] b[1, j]) + … + a[i, K−1] b[K−1, j],

added in that order. The loops run over j innermost, where the sums are independent of each other, so
numba vectorises them without reordering any sum (it never reorders floating-point additions, and the
course never asks it to with ``fastmath``).

Each product comes in two forms: ``*_into(…, out)`` writes into an existing array (for the kernels'
hot loops), and the plain function allocates its result. They take 2-D arrays, or 3-D arrays with a
leading batch axis (one product per network of a population), of float32 or float64.
"""

from __future__ import annotations

import numpy as np

from ._numba import jit


@jit
def matmul_into(a, b, out):
    """out = a b for a (n, k) and b (k, m), summing over k in increasing order."""
    n, k_size = a.shape
    m = b.shape[1]
    for i in range(n):
        row = out[i]
        for j in range(m):
            row[j] = 0
        for k in range(k_size):
            aik = a[i, k]
            weights = b[k]
            for j in range(m):
                row[j] += aik * weights[j]


@jit
def matmul_tn_into(a, b, out):
    """out = aᵀ b for a (r, n) and b (r, m), summing over the rows r in increasing order."""
    r_size, n = a.shape
    m = b.shape[1]
    for i in range(n):
        for j in range(m):
            out[i, j] = 0
    for r in range(r_size):
        right = b[r]
        for i in range(n):
            ari = a[r, i]
            row = out[i]
            for j in range(m):
                row[j] += ari * right[j]


@jit
def matmul_nt_into(a, b, out):
    """out = a bᵀ for a (n, k) and b (m, k), summing over k in increasing order."""
    n, k_size = a.shape
    m = b.shape[0]
    for i in range(n):
        for j in range(m):
            out[i, j] = 0  # the sum is kept in out's own type (float32 stays float32)
            for k in range(k_size):
                out[i, j] += a[i, k] * b[j, k]


@jit
def _batched(kind, a, b, out):
    for n in range(a.shape[0]):
        if kind == 0:
            matmul_into(a[n], b[n], out[n])
        elif kind == 1:
            matmul_tn_into(a[n], b[n], out[n])
        else:
            matmul_nt_into(a[n], b[n], out[n])


def _product(kind: int, a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.ndim != b.ndim or a.ndim not in (2, 3) or (a.ndim == 3 and a.shape[0] != b.shape[0]):
        raise ValueError(f"a and b of shapes {a.shape} and {b.shape} are invalid: expected two 2-D arrays, or two 3-D "
                         "arrays with the same leading (batch) size")
    inner_a = a.shape[-1] if kind in (0, 2) else a.shape[-2]
    inner_b = b.shape[-2] if kind in (0, 1) else b.shape[-1]
    if inner_a != inner_b:
        raise ValueError(f"a and b of shapes {a.shape} and {b.shape} are invalid: their inner sizes differ "
                         f"({inner_a} against {inner_b})")
    rows = a.shape[-2] if kind in (0, 2) else a.shape[-1]
    cols = b.shape[-1] if kind in (0, 1) else b.shape[-2]
    dtype = np.result_type(a, b)
    if dtype not in (np.float32, np.float64):
        dtype = np.dtype(np.float64)
    a, b = np.ascontiguousarray(a, dtype=dtype), np.ascontiguousarray(b, dtype=dtype)
    out = np.empty(a.shape[:-2] + (rows, cols), dtype=dtype)
    if a.ndim == 2:
        _batched(kind, a[None], b[None], out[None])
    else:
        _batched(kind, a, b, out)
    return out


def matmul(a, b) -> np.ndarray:
    """a b, in the fixed order of :func:`matmul_into` (2-D, or 3-D batched over the first axis)."""
    return _product(0, a, b)


def matmul_tn(a, b) -> np.ndarray:
    """aᵀ b (the transpose of each matrix of a batch), in the fixed order of :func:`matmul_tn_into`."""
    return _product(1, a, b)


def matmul_nt(a, b) -> np.ndarray:
    """a bᵀ, in the fixed order of :func:`matmul_nt_into`."""
    return _product(2, a, b)
