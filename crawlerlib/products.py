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
course never asks it to with ``fastmath``; nor does it fuse a multiply and an add).

Each product comes in two forms: ``*_into(…, out)`` writes into an existing array (for the kernels'
hot loops), and the plain function allocates its result. They take 2-D arrays, or 3-D arrays with a
leading batch axis (one product per network of a population), of float32 or float64.
"""

from __future__ import annotations

import numpy as np

from ._numba import jit


@jit
def dot(a, b):
    """Σ_i a[i] b[i] of two vectors, added for i = 0, 1, … in order (NumPy's ``a @ b`` on vectors is a BLAS call)."""
    total = 0.0
    for i in range(a.shape[0]):
        total += a[i] * b[i]
    return total


@jit
def _left(a, transposed, i, k):
    """Element (i, k) of the left factor: ``a[i, k]``, or ``a[k, i]`` when it enters transposed."""
    return a[k, i] if transposed else a[i, k]


@jit
def _rows_times(a, transposed, b, out):
    """out = A b, A = a (or aᵀ when ``transposed``), summing over k in increasing order.

    Four rows of out at a time and two values of k per pass, so each row of b is loaded once per four
    rows and each row of out once per two terms: the sums are those of the plain loop, term by term,
    and it runs within 1.5× of OpenBLAS at these sizes (32 × 64 × 64: 5-7 µs against 4.3 µs).
    """
    n, m = out.shape
    k_size = b.shape[0]
    i0 = 0
    while i0 + 4 <= n:
        r0, r1, r2, r3 = out[i0], out[i0 + 1], out[i0 + 2], out[i0 + 3]
        for j in range(m):
            r0[j] = 0
            r1[j] = 0
            r2[j] = 0
            r3[j] = 0
        k = 0
        while k + 2 <= k_size:
            a0, a1 = _left(a, transposed, i0, k), _left(a, transposed, i0 + 1, k)
            a2, a3 = _left(a, transposed, i0 + 2, k), _left(a, transposed, i0 + 3, k)
            c0, c1 = _left(a, transposed, i0, k + 1), _left(a, transposed, i0 + 1, k + 1)
            c2, c3 = _left(a, transposed, i0 + 2, k + 1), _left(a, transposed, i0 + 3, k + 1)
            w, u = b[k], b[k + 1]
            for j in range(m):
                wj, uj = w[j], u[j]
                r0[j] = (r0[j] + a0 * wj) + c0 * uj
                r1[j] = (r1[j] + a1 * wj) + c1 * uj
                r2[j] = (r2[j] + a2 * wj) + c2 * uj
                r3[j] = (r3[j] + a3 * wj) + c3 * uj
            k += 2
        if k < k_size:
            a0, a1 = _left(a, transposed, i0, k), _left(a, transposed, i0 + 1, k)
            a2, a3 = _left(a, transposed, i0 + 2, k), _left(a, transposed, i0 + 3, k)
            w = b[k]
            for j in range(m):
                wj = w[j]
                r0[j] += a0 * wj
                r1[j] += a1 * wj
                r2[j] += a2 * wj
                r3[j] += a3 * wj
        i0 += 4
    for i in range(i0, n):
        row = out[i]
        for j in range(m):
            row[j] = 0
        for k in range(k_size):
            aik = _left(a, transposed, i, k)
            w = b[k]
            for j in range(m):
                row[j] += aik * w[j]


#: below this many columns (a network's output layer has one per action), the product is computed
#: transposed, so that its inner loop runs along the rows instead: the same sums, twice as fast there
NARROW = 8


@jit
def _transpose_into(tmp, out):
    """``out`` ← ``tmp``ᵀ."""
    for i in range(out.shape[0]):
        for j in range(out.shape[1]):
            out[i, j] = tmp[j, i]


@jit
def _row_dots(a, b, out):
    """out = a b for one column b (k, 1): each row's dot product, summed over k in increasing order, four
    rows at a time so that their four sums (independent of each other) overlap in the pipeline."""
    n, k_size = a.shape
    i0 = 0
    while i0 + 4 <= n:
        out[i0, 0] = 0  # the zero of out's dtype, so that the sums below stay in it
        s0 = s1 = s2 = s3 = out[i0, 0]
        r0, r1, r2, r3 = a[i0], a[i0 + 1], a[i0 + 2], a[i0 + 3]
        for k in range(k_size):
            x = b[k, 0]
            s0 += r0[k] * x
            s1 += r1[k] * x
            s2 += r2[k] * x
            s3 += r3[k] * x
        out[i0, 0], out[i0 + 1, 0], out[i0 + 2, 0], out[i0 + 3, 0] = s0, s1, s2, s3
        i0 += 4
    for i in range(i0, n):
        out[i, 0] = 0
        total = out[i, 0]
        for k in range(k_size):
            total += a[i, k] * b[k, 0]
        out[i, 0] = total


@jit
def matmul_into(a, b, out):
    """out = a b for a (n, k) and b (k, m), summing over k in increasing order."""
    n, m = out.shape
    if m == 1:  # a matrix times a vector: no transposed copy of a (the sums are the same)
        _row_dots(a, b, out)
    elif m < NARROW <= n:  # outᵀ[j, i] = Σ_k b[k, j] a[i, k]
        tmp = np.empty((m, n), dtype=out.dtype)
        _rows_times(b, True, np.ascontiguousarray(a.T), tmp)
        _transpose_into(tmp, out)
    else:
        _rows_times(a, False, b, out)


@jit
def matmul_tn_into(a, b, out):
    """out = aᵀ b for a (r, n) and b (r, m), summing over the rows r in increasing order."""
    n, m = out.shape
    if m < NARROW <= n:  # outᵀ[j, i] = Σ_r b[r, j] a[r, i]
        tmp = np.empty((m, n), dtype=out.dtype)
        _rows_times(b, True, a, tmp)
        _transpose_into(tmp, out)
    else:
        _rows_times(a, True, b, out)


@jit
def matmul_nt_into(a, b, out):
    """out = a bᵀ for a (n, k) and b (m, k), summing over k in increasing order (a transposed copy of one
    factor is made first, so that the inner loop runs along contiguous memory)."""
    n, m = out.shape
    if m < NARROW <= n:  # outᵀ[j, i] = Σ_k b[j, k] a[i, k]
        tmp = np.empty((m, n), dtype=out.dtype)
        _rows_times(b, False, np.ascontiguousarray(a.T), tmp)
        _transpose_into(tmp, out)
    else:
        _rows_times(a, False, np.ascontiguousarray(b.T), out)


@jit
def _batched(kind, a, b, out):
    """The fixed-order product of each pair ``a[n]``, ``b[n]`` into ``out[n]``: kind 0 is a·b, 1 aᵀ·b, 2 a·bᵀ."""
    for n in range(a.shape[0]):
        if kind == 0:
            matmul_into(a[n], b[n], out[n])
        elif kind == 1:
            matmul_tn_into(a[n], b[n], out[n])
        else:
            matmul_nt_into(a[n], b[n], out[n])


_INTO = (matmul_into, matmul_tn_into, matmul_nt_into)


def _product(kind: int, a, b):
    a, b = np.asarray(a), np.asarray(b)
    if a.ndim != b.ndim or a.ndim not in (2, 3) or (a.ndim == 3 and a.shape[0] != b.shape[0]):
        raise ValueError(f"a and b of shapes {a.shape} and {b.shape} are invalid: expected two 2-D arrays, or two 3-D "
                         "arrays with the same leading (batch) size")
    inner_a = a.shape[-1] if kind != 1 else a.shape[-2]
    inner_b = b.shape[-2] if kind != 2 else b.shape[-1]
    if inner_a != inner_b:
        raise ValueError(f"a and b of shapes {a.shape} and {b.shape} are invalid: their inner sizes differ "
                         f"({inner_a} against {inner_b})")
    rows = a.shape[-2] if kind != 1 else a.shape[-1]
    cols = b.shape[-1] if kind != 2 else b.shape[-2]
    dtype = np.float32 if a.dtype == b.dtype == np.float32 else np.float64
    if a.dtype != dtype or not a.flags.c_contiguous:
        a = np.ascontiguousarray(a, dtype=dtype)
    if b.dtype != dtype or not b.flags.c_contiguous:
        b = np.ascontiguousarray(b, dtype=dtype)
    out = np.empty(a.shape[:-2] + (rows, cols), dtype=dtype)
    if a.ndim == 2:
        _INTO[kind](a, b, out)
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
