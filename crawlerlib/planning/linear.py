"""The planners' linear systems, solved by banded Gaussian elimination in a fixed order.

Two kinds of system appear in the course: a policy's values, (I − γ P) V = r, and the long-run
behaviour of a Markov chain (its stationary distribution, and the values a transient state inherits
from the closed classes it falls into). Their matrices have a structure that makes them easy:

* **Banded.** A move changes one joint by one bucket, so state s = i · n_hand + j leads only to
  s ± 1 and s ± n_hand: numbered by state index, every nonzero lies within n_hand of the diagonal.
  Gaussian elimination then touches only that band: O(n · bandwidth²), 5 million operations for the
  crawler's 1,872 states, not the 2 billion of a dense solve.
* **Diagonally dominant.** I − γP (γ < 1), and I − P restricted to the transient states or with one
  state of a closed class removed, are M-matrices whose rows (or, transposed, columns) are diagonally
  dominant. Gaussian elimination needs no pivoting on them and is stable (Golub & Van Loan §3.4.10).

Without pivoting, the order of every operation is fixed by the matrix alone, so the solution is the
same, bit for bit, on every machine: unlike a BLAS or SuperLU solve (``np.linalg.solve``,
``scipy.sparse.linalg.spsolve``), whose blocked kernels depend on the CPU. On a matrix that is not
banded it is still correct, at the cost of a dense elimination.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit


@jit
def _solve(n, rows, cols, vals, b):
    """Solve A x = b for a banded (n, n) A given by COO entries (``rows``, ``cols``, ``vals``; repeated entries
    add up in order), by Gaussian elimination without pivoting inside the band; returns (x, ok), ok False
    on a zero pivot.
    """
    lower, upper = 0, 0
    for e in range(rows.shape[0]):
        lower = max(lower, rows[e] - cols[e])
        upper = max(upper, cols[e] - rows[e])
    # A[i, j] is band[i, j − i + lower]; without pivoting the fill-in stays inside the band
    band = np.zeros((n, lower + upper + 1))
    for e in range(rows.shape[0]):  # entries of the same (row, col) add up in the order given
        band[rows[e], cols[e] - rows[e] + lower] += vals[e]
    x = b.copy()
    for k in range(n):
        pivot = band[k, lower]
        if pivot == 0.0:
            return x, False
        for i in range(k + 1, min(k + lower, n - 1) + 1):
            factor = band[i, k - i + lower] / pivot
            if factor != 0.0:
                for j in range(k, min(k + upper, n - 1) + 1):
                    band[i, j - i + lower] -= factor * band[k, j - k + lower]
                x[i] -= factor * x[k]
    for i in range(n - 1, -1, -1):
        total = x[i]
        for j in range(i + 1, min(i + upper, n - 1) + 1):
            total -= band[i, j - i + lower] * x[j]
        x[i] = total / band[i, lower]
    return x, True


def solve(n: int, rows, cols, vals, b) -> np.ndarray:
    """x with A x = b, for the n × n matrix A whose entries are ``vals`` at (``rows``, ``cols``) (summed
    where they repeat). A must need no pivoting (see the module docstring); a zero pivot raises."""
    rows, cols = np.ascontiguousarray(rows, dtype=np.int64), np.ascontiguousarray(cols, dtype=np.int64)
    x, ok = _solve(int(n), rows, cols, np.ascontiguousarray(vals, dtype=np.float64), np.array(b, dtype=np.float64))
    if not ok:
        raise ValueError("the linear system is singular, or needs pivoting: its matrix is not an M-matrix of the "
                         "kinds the planners solve")
    return x


@jit
def _csr_matvec(indptr, indices, data, x):
    """A x for A in CSR form (``indptr``, ``indices``, ``data``), each row summed in the stored order."""
    out = np.zeros(indptr.shape[0] - 1)
    for i in range(out.shape[0]):
        for e in range(indptr[i], indptr[i + 1]):
            out[i] += data[e] * x[indices[e]]
    return out


def matvec(A, x) -> np.ndarray:
    """A x for a scipy sparse matrix A, each row's products added in the order A stores them."""
    A = A.tocsr()
    return _csr_matvec(A.indptr.astype(np.int64), A.indices.astype(np.int64), A.data.astype(np.float64),
                       np.asarray(x, dtype=np.float64))
