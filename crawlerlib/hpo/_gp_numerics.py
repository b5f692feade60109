"""The Gaussian process's numerics in one fixed order of operations, so that they give the same bits on
every machine: the kernel, the Cholesky factor and its solves, the likelihood and its gradient, the
posterior, Φ, and the optimiser of the hyperparameters (behind :mod:`crawlerlib.hpo.bayesopt`).

LAPACK's Cholesky factorisation and solves, and BLAS's products, split their work into blocks whose
size and order, and whose use of fused multiply-adds, depend on the CPU they find (OpenBLAS has a kernel
per family: Prescott, Sandybridge, Haswell, ...); NumPy's ``exp`` and ``log`` take a SIMD implementation
per CPU, and glibc's another path with FMA than without. Each of these changes the last bits of a
likelihood, the optimiser then walks another path, and a search picks other points. Here every sum is
added in one stated order (numba never reorders floating-point additions or fuses a multiply and an
add unless asked to with ``fastmath``, which the course never does), and exp and log are fdlibm's or
the correctly rounded ones (:mod:`crawlerlib.elementary`), the same on every machine.

The matrices are small (a few dozen points), so the factorisation is cheap in plain loops; the loops
that matter for speed run over independent sums, innermost and contiguous, so that numba vectorises
them without changing any sum:

* :func:`cholesky_into` stores the factor transposed, U = Lᵀ (row j of U is column j of L), and
  forms each row of U from the rows above it;
* :func:`posterior_into` does its forward substitution for a block of candidates at once.
"""

from __future__ import annotations

import math
from decimal import Decimal, localcontext

import numba
import numpy as np

from .. import elementary
from .._numba import CACHE, jit, jit_inline
from ..elementary import exp, fast_exp, fast_log
from ..products import dot

SQRT5 = math.sqrt(5.0)  # a square root is correctly rounded on every IEEE 754 machine
SQRT_2PI = math.sqrt(2.0 * math.pi)
LOG_2PI = float(elementary.log(2.0 * math.pi))
#: added to the kernel matrix's diagonal besides the noise, so that it stays positive definite in floats
JITTER = 1e-9
#: candidates per block in :func:`posterior_into`: their (n, block) kernel columns stay in a core's cache
POSTERIOR_BLOCK = 256
#: below this argument exp is taken as 0 (exp(−744) ≈ 1.4e-323, three units of the smallest subnormal):
#: elementary.fast_exp returns ~1e308 instead of a subnormal for arguments in [−745.13, −744.79] (its
#: table of powers of two is indexed at 2^−1075 there), which a short length scale or a far tail reaches
EXP_FLOOR = -744.0


@jit_inline
def _exp(x):
    """fdlibm's exp (:func:`crawlerlib.elementary.fast_exp`), 0 below :data:`EXP_FLOOR`."""
    if x < EXP_FLOOR:
        return 0.0
    return fast_exp(x)


@jit_inline
def matern52_of_distance(r, variance):
    """σ² (1 + √5 r + 5r²/3) exp(−√5 r), the Matérn-5/2 covariance at scaled distance r."""
    return variance * (1.0 + SQRT5 * r + 5.0 * (r * r) / 3.0) * _exp(-SQRT5 * r)


@jit_inline
def _scaled_squared_distance(X1, i, X2, j, length_scales):
    """Σ_k ((X1[i, k] − X2[j, k]) / ℓ_k)², added for k = 0, 1, … in order."""
    total = 0.0
    for k in range(X1.shape[1]):
        t = (X1[i, k] - X2[j, k]) / length_scales[k]
        total += t * t
    return total


@jit
def matern52_into(X1, X2, length_scales, variance, out):
    """out[i, j] = k(X1[i], X2[j]) for the Matérn-5/2 kernel with one length scale per dimension."""
    for i in range(X1.shape[0]):
        for j in range(X2.shape[0]):
            out[i, j] = matern52_of_distance(math.sqrt(_scaled_squared_distance(X1, i, X2, j, length_scales)),
                                             variance)


@jit
def cholesky_into(A, U):
    """The Cholesky factor of the symmetric A, transposed: Uᵀ U = A with U upper triangular.

    Returns False (U then partly written) when A is not positive definite in floating point. Entry
    (j, i), i ≥ j, is (A[j, i] − U[0, j] U[0, i] − U[1, j] U[1, i] − … − U[j−1, j] U[j−1, i]) / U[j, j],
    subtracted in that order; the diagonal's is the square root of the same difference. Only A's upper
    triangle is read.
    """
    n = A.shape[0]
    for j in range(n):
        row = U[j]
        for i in range(j):
            row[i] = 0.0
        for i in range(j, n):
            row[i] = A[j, i]
        for k in range(j):
            above, ukj = U[k], U[k, j]
            for i in range(j, n):
                row[i] -= above[i] * ukj
        pivot = row[j]
        if not pivot > 0.0:  # also catches NaN
            return False
        diagonal = math.sqrt(pivot)
        row[j] = diagonal
        for i in range(j + 1, n):
            row[i] /= diagonal
    return True


@jit
def forward_substitute(U, b, out):
    """out = L⁻¹ b for L = Uᵀ (one right-hand side): out[i] = (b[i] − Σ_{k<i} L[i, k] out[k]) / L[i, i]."""
    n = U.shape[0]
    for i in range(n):
        out[i] = b[i]
    for k in range(n):
        out[k] /= U[k, k]
        above, value = U[k], out[k]
        for i in range(k + 1, n):
            out[i] -= above[i] * value


@jit
def backward_substitute(U, b, out):
    """out = U⁻¹ b: out[i] = (b[i] − Σ_{k>i} U[i, k] out[k]) / U[i, i], the sum over k in increasing order."""
    n = U.shape[0]
    for i in range(n - 1, -1, -1):
        total = b[i]
        for k in range(i + 1, n):
            total -= U[i, k] * out[k]
        out[i] = total / U[i, i]


@jit
def _inverse_from_factor(U):
    """K⁻¹ = L⁻ᵀ L⁻¹ from K's factor U = Lᵀ (the whole symmetric matrix)."""
    n = U.shape[0]
    M = np.zeros((n, n))  # M = L⁻¹, lower triangular: row i solves Σ_k L[i, k] M[k, :] = e_i
    for i in range(n):
        row = M[i]
        row[i] = 1.0
        for k in range(i):
            lik, above = U[k, i], M[k]
            for c in range(k + 1):  # M[k, c] = 0 beyond the diagonal
                row[c] -= lik * above[c]
        diagonal = U[i, i]
        for c in range(i + 1):
            row[c] /= diagonal
    inverse = np.zeros((n, n))  # (MᵀM)[i, j] = Σ_{k ≥ max(i, j)} M[k, i] M[k, j], k increasing
    for i in range(n):
        row = inverse[i]
        for k in range(i, n):
            mki, below = M[k, i], M[k]
            for j in range(i, k + 1):
                row[j] += mki * below[j]
        for j in range(i + 1, n):
            inverse[j, i] = row[j]
    return inverse


@jit
def hyperparameters(theta, d):
    """θ = (log ℓ_1, …, log ℓ_d, log σ², log σ_n²) → (ℓ, σ², σ_n²), by the correctly rounded exp."""
    length_scales = np.empty(d)
    for k in range(d):
        length_scales[k] = exp(theta[k])
    return length_scales, exp(theta[d]), exp(theta[d + 1])


@jit
def neg_log_likelihood(X, z, theta, grad):
    """−log p(z | X, θ) of a zero-mean GP with the Matérn-5/2 kernel, and its gradient in ``grad``.

    θ as in :func:`hyperparameters`. With K = k(X, X) + (σ_n² + jitter) I and α = K⁻¹ z,
    NLL = ½ zᵀα + Σ_i log L_ii + ½ n log 2π, and ∂NLL/∂θ_p = −½ tr(W ∂K/∂θ_p) with W = ααᵀ − K⁻¹. Returns
    inf (and a zero gradient) when K is not positive definite at θ.
    """
    n, d = X.shape
    length_scales, variance, noise = hyperparameters(theta, d)
    K = np.empty((n, n))
    common = np.empty((n, n))  # ∂k/∂log ℓ_k = common · ((x_k − x'_k)/ℓ_k)²
    for i in range(n):
        for j in range(i + 1):
            r = math.sqrt(_scaled_squared_distance(X, i, X, j, length_scales))
            decay = _exp(-SQRT5 * r)  # shared by k (matern52_of_distance's expression) and its derivative
            K[i, j] = K[j, i] = variance * (1.0 + SQRT5 * r + 5.0 * (r * r) / 3.0) * decay
            common[i, j] = variance * (5.0 / 3.0) * (1.0 + SQRT5 * r) * decay
    signal_diagonal = K[0, 0]
    for i in range(n):
        K[i, i] += noise + JITTER
    U = np.empty((n, n))
    for p in range(grad.shape[0]):
        grad[p] = 0.0
    if not cholesky_into(K, U):
        return math.inf
    w, alpha = np.empty(n), np.empty(n)
    forward_substitute(U, z, w)
    backward_substitute(U, w, alpha)
    fit, log_det = 0.0, 0.0
    for i in range(n):
        fit += z[i] * alpha[i]
        log_det += fast_log(U[i, i])
    inverse = _inverse_from_factor(U)
    # the sums over all (i, j) of W ∘ (a symmetric matrix): the diagonal, then twice the lower triangle
    trace_w, off_signal = 0.0, 0.0
    for i in range(n):
        trace_w += alpha[i] * alpha[i] - inverse[i, i]
    diagonal_signal = trace_w * signal_diagonal
    for i in range(n):
        for j in range(i):
            w_ij = alpha[i] * alpha[j] - inverse[i, j]
            off_signal += w_ij * K[i, j]
            c = w_ij * common[i, j]
            for k in range(d):
                t = (X[i, k] - X[j, k]) / length_scales[k]
                grad[k] += c * (t * t)  # the diagonal's distances are 0
    for k in range(d):
        grad[k] = -grad[k]  # −½ · 2 · Σ_{i>j}
    grad[d] = -0.5 * (diagonal_signal + 2.0 * off_signal)
    grad[d + 1] = -0.5 * trace_w * noise
    return 0.5 * fit + log_det + 0.5 * n * LOG_2PI


@jit
def posterior_into(Xs, X, length_scales, variance, U, alpha, mean, var):
    """Posterior mean k*ᵀα and variance σ² − |L⁻¹k*|² at each row of Xs (standardised units).

    k* = k(X, x) for a candidate x; L = Uᵀ is the factor of K. The candidates are taken
    :data:`POSTERIOR_BLOCK` at a time: row i of the block holds k(X[i], x) for each of its candidates,
    and the forward substitution runs down the rows, every candidate's sums in the same order as for
    one candidate alone (the block only decides which candidates share a pass).
    """
    m, n = Xs.shape[0], X.shape[0]
    d = X.shape[1]
    columns = np.ascontiguousarray(Xs.T)
    V = np.empty((n, POSTERIOR_BLOCK))
    for lo in range(0, m, POSTERIOR_BLOCK):
        width = min(POSTERIOR_BLOCK, m - lo)
        for i in range(n):
            row = V[i]
            for c in range(width):
                row[c] = 0.0
            for k in range(d):
                xik, scale, xs = X[i, k], length_scales[k], columns[k]
                for c in range(width):
                    t = (xs[lo + c] - xik) / scale
                    row[c] += t * t
            for c in range(width):
                row[c] = matern52_of_distance(math.sqrt(row[c]), variance)
        for c in range(width):
            mean[lo + c] = 0.0
        for i in range(n):
            row, a = V[i], alpha[i]
            for c in range(width):
                mean[lo + c] += row[c] * a
        for i in range(n):  # V ← L⁻¹ V
            row = V[i]
            for k in range(i):
                lik, above = U[k, i], V[k]
                for c in range(width):
                    row[c] -= lik * above[c]
            diagonal = U[i, i]
            for c in range(width):
                row[c] /= diagonal
        for c in range(width):
            var[lo + c] = 0.0
        for i in range(n):
            row = V[i]
            for c in range(width):
                var[lo + c] += row[c] * row[c]
        for c in range(width):
            var[lo + c] = variance - var[lo + c]


# --- Φ, the standard normal distribution function -------------------------------------------------

_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459")


def _mills_ratio_exact(a: int) -> float:
    """R(a) = (1 − Φ(a)) / φ(a), from Φ(a) = ½ + φ(a) Σ_n a^(2n+1) / (1·3·5···(2n+1)) in 60 digits."""
    with localcontext() as context:
        context.prec = 60
        x = Decimal(a)
        density = (-(x * x) / 2).exp() / (2 * _PI).sqrt()
        term = total = x
        n = 0
        while term > Decimal(10) ** -60 * total:
            n += 1
            term = term * x * x / (2 * n + 1)
            total += term
        return float((Decimal("0.5") - density * total) / density)


#: centres of the Taylor series of the Mills ratio, and R there
TAYLOR_CENTRES = 5
_MILLS_AT_CENTRES = np.array([_mills_ratio_exact(a) for a in range(TAYLOR_CENTRES)])
#: terms of the continued fraction beyond the last centre (its error there is below 1e-16)
FRACTION_TERMS = 32


@jit_inline
def _mills_ratio(x):
    """R(x) = (1 − Φ(x)) / φ(x) for x ≥ 0 (about 1e-15 relative error).

    Below TAYLOR_CENTRES − ½: the Taylor series about the nearest integer a, |x − a| ≤ ½. R solves
    R' = xR − 1, so its coefficients c_n = R⁽ⁿ⁾(a)/n! follow from R(a): c_1 = a c_0 − 1 and
    c_{n+1} = (a c_n + c_{n−1}) / (n + 1). Beyond: Laplace's continued fraction
    R(x) = 1/(x + 1/(x + 2/(x + 3/(x + …)))), FRACTION_TERMS deep, evaluated from the inside out.
    """
    if x >= TAYLOR_CENTRES - 0.5:
        t = x
        for k in range(FRACTION_TERMS, 0, -1):
            t = x + k / t
        return 1.0 / t
    centre = int(x + 0.5)
    a = float(centre)
    h = x - a
    previous = _MILLS_AT_CENTRES[centre]
    current = a * previous - 1.0
    total = previous + h * current
    power = h
    for n in range(1, 60):
        previous, current = current, (a * current + previous) / (n + 1)
        power *= h
        updated = total + power * current
        if updated == total:
            break
        total = updated
    return total


@jit_inline
def _density(z):
    """The standard normal density at ``z``."""
    return _exp(-(z * z) / 2.0) / SQRT_2PI


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def normal_pdf(z):
    """φ(z) = exp(−z²/2) / √(2π), the standard normal density, with fdlibm's exp."""
    return _density(z)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def normal_cdf(z):
    """Φ(z), the standard normal distribution function, from elementary operations and fdlibm's exp.

    1 − Φ(x) = φ(x) R(x) for x = |z|, R the Mills ratio. Against 60-digit decimals its relative error
    is below 1.2e-15 for |z| < 5 and grows with z² (the rounding of z² in exp(−z²/2)) to 6e-14 near
    z = −38, where scipy's ``ndtr`` errs by 3.5e-15 and 1.8e-13; 0 below z = −38.57 (:data:`EXP_FLOOR`).
    """
    if z != z:
        return z
    x = abs(z)
    tail = _density(x) * _mills_ratio(x)
    return tail if z < 0.0 else 1.0 - tail


# --- the optimiser of the hyperparameters ---------------------------------------------------------

@jit
def lbfgs_direction(g, held, S, Y, count, out):
    """out = −H g on the coordinates not ``held`` (0 on those), H the L-BFGS estimate of the inverse
    Hessian from the last ``count`` steps s and their changes of gradient y (the last rows of S and Y,
    the newest last); with ``count`` 0, the steepest descent. Nocedal's two-loop recursion."""
    p, last = g.shape[0], S.shape[0] - 1
    q = np.empty(p)
    for i in range(p):
        q[i] = 0.0 if held[i] else g[i]
    weights = np.empty(count)
    for back in range(count):  # newest to oldest
        s, y = S[last - back], Y[last - back]
        weights[back] = dot(s, q) / dot(s, y)
        for i in range(p):
            q[i] -= weights[back] * y[i]
    if count > 0:  # the initial inverse Hessian: sᵀy / yᵀy of the newest step, times I
        scale = dot(S[last], Y[last]) / dot(Y[last], Y[last])
        for i in range(p):
            q[i] *= scale
    for back in range(count - 1, -1, -1):  # oldest to newest
        s, y = S[last - back], Y[last - back]
        b = dot(y, q) / dot(s, y)
        for i in range(p):
            q[i] += (weights[back] - b) * s[i]
    for i in range(p):
        out[i] = 0.0 if held[i] else -q[i]


def minimize_in_box(f, x0, low, high, *, memory: int = 10, max_evaluations: int = 1000,
                    gradient_tolerance: float = 1e-5, relative_tolerance: float = 2.2e-9):
    """Minimise ``f(x) -> (value, gradient)`` over the box ``low ≤ x ≤ high``; returns (x, f(x)).

    Projected L-BFGS: a coordinate at a bound whose gradient pushes outwards is held there; the others
    move along the L-BFGS direction (:func:`lbfgs_direction`, from the last ``memory`` steps), and the
    step is projected back into the box. The step length is the first of 1, ½, ¼, … that lowers f by at
    least 10⁻⁴ of what the gradient promises (Armijo's rule); ``f`` may return inf where it is not
    defined, and the step is then halved. The first step, and any after the curvature pairs are dropped
    because they no longer point downhill, is steepest descent, at most 1 long. As scipy's L-BFGS-B
    with its defaults, it stops when no free component of the gradient exceeds ``gradient_tolerance``,
    when a step lowers f by no more than ``relative_tolerance`` of max(|f|, 1), or after
    ``max_evaluations`` calls of f.
    """
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    x = np.clip(np.asarray(x0, dtype=float), low, high)
    fx, g = f(x)
    evaluations = 1
    S, Y = np.zeros((memory, len(x))), np.zeros((memory, len(x)))  # the last steps and changes of gradient
    count = 0
    direction = np.empty(len(x))
    while evaluations < max_evaluations:
        held = ((x <= low) & (g > 0)) | ((x >= high) & (g < 0))
        if not np.max(np.abs(np.where(held, 0.0, g))) > gradient_tolerance:
            break
        lbfgs_direction(g, held, S, Y, count, direction)
        slope = dot(direction, g)
        if not slope < 0.0:
            count = 0
            lbfgs_direction(g, held, S, Y, count, direction)
            slope = dot(direction, g)
        step = 1.0 if count else min(1.0, 1.0 / math.sqrt(-slope))
        while True:
            trial = np.clip(x + step * direction, low, high)
            f_trial, g_trial = f(trial)
            evaluations += 1
            if f_trial <= fx + 1e-4 * dot(g, trial - x):
                break
            step *= 0.5
            if evaluations >= max_evaluations or step < 1e-12:
                return x, fx
        s, y = trial - x, g_trial - g
        if dot(s, y) > 1e-10 * dot(y, y):  # a pair with positive curvature keeps H positive definite
            S[:-1], Y[:-1] = S[1:], Y[1:]
            S[-1], Y[-1] = s, y
            count = min(count + 1, memory)
        f_before = fx
        x, fx, g = trial, f_trial, g_trial
        if f_before - fx <= relative_tolerance * max(abs(f_before), abs(fx), 1.0):
            break
    return x, fx
