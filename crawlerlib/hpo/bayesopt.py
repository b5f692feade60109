"""Bayesian optimization in NumPy/SciPy: a Gaussian-process surrogate and Expected Improvement.

* :class:`GaussianProcess`: Matérn-5/2 kernel with one length scale per dimension (ARD), a signal
  variance and a noise variance, fitted by maximising the log marginal likelihood (analytic
  gradient, L-BFGS-B, several restarts). Inputs live in the unit cube; outputs are standardised.
* :func:`expected_improvement`: EI(x) = (μ − f⁺ − ξ) Φ(z) + σ φ(z), z = (μ − f⁺ − ξ)/σ, for maximisation.
* :func:`latin_hypercube`: n points, exactly one in each of the n strata of every dimension.
* :func:`bayes_opt`: the loop. A Latin-hypercube start, then for each iteration: fit the GP, maximise
  EI over random candidates and local perturbations of the best points, evaluate. Dimensions that
  are scales (α, decay lengths) are searched on a log scale.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dpotrf, dpotrs
from scipy.special import ndtr  # Φ; scipy.stats (whose norm.cdf is this) costs 0.4 s to import

from .. import _seeding, _validate
from .._blas import one_blas_thread
from ..progress import progress_bar

SQRT5 = np.sqrt(5.0)


def _differences(X1, X2):
    """x_d − x'_d for every pair of rows, one (n1, n2) slab per dimension d: shape (d, n1, n2)."""
    return X1.T[:, :, None] - X2.T[:, None, :]


def _scaled_squares(delta, length_scales, out=None):
    """((x_d − x'_d)/ℓ_d)², slab by slab, from the :func:`_differences` ``delta``.

    ``out``, an array of delta's shape, is written instead of allocating one: the likelihood is
    evaluated thousands of times per search, and a fresh array this size costs more than the arithmetic.
    """
    out = np.divide(delta, np.asarray(length_scales)[:, None, None], out=out)
    return np.multiply(out, out, out=out)


def _sum_over_dimensions(slabs):
    """Σ_d slabs[d], bit for bit what ``np.sum(diff ** 2, axis=2)`` gives on the (n1, n2, d) layout.

    NumPy adds fewer than 8 numbers in order, d = 0, 1, …; adding whole slabs in that order gives the
    same floats at a fraction of the cost. From 8 dimensions on it sums pairwise, so we let it.
    """
    if len(slabs) >= 8:
        return np.ascontiguousarray(np.moveaxis(slabs, 0, -1)).sum(axis=-1)
    total = slabs[0].copy()
    for slab in slabs[1:]:
        total += slab
    return total


def _cholesky(K):
    """The lower Cholesky factor L of K (L Lᵀ = K), or None when K is not positive definite.

    LAPACK's ``potrf``, which :func:`scipy.linalg.cho_factor` calls after checks that cost more than
    the factorisation itself at the few dozen points a GP has here; the same routine, the same floats.
    """
    factor, info = dpotrf(K, lower=1, clean=0)
    return factor if info == 0 else None


def _solve(factor, b):
    """K⁻¹ b from K's factor (LAPACK's ``potrs``, what :func:`scipy.linalg.cho_solve` calls)."""
    x, info = dpotrs(factor, b, lower=1)
    if info != 0:
        raise ValueError(f"argument {-info} of LAPACK's potrs is invalid")
    return x


def _add_to_diagonal(K, value):
    """K + value · I, in place (the same floats as adding ``value * np.eye(n)``: off the diagonal x + 0 = x)."""
    K.flat[::K.shape[0] + 1] += value
    return K


#: rows of X1 per block in :func:`matern52`: (d, 256, n) differences stay in a core's cache
KERNEL_BLOCK_ROWS = 256


def _matern52_block(X1, X2, length_scales, variance):
    r = np.sqrt(_sum_over_dimensions(_scaled_squares(_differences(X1, X2), length_scales)))
    return variance * (1 + SQRT5 * r + 5 * r ** 2 / 3) * np.exp(-SQRT5 * r)


def matern52(X1, X2, length_scales, variance):
    """k(x, x') = σ² (1 + √5 r + 5r²/3) exp(−√5 r), r² = Σ_d ((x_d − x'_d)/ℓ_d)².

    Each entry depends only on its own pair of rows, so the matrix is built in blocks of
    :data:`KERNEL_BLOCK_ROWS` rows of ``X1``: the same floats, but the search's 4,000 candidates
    against 70 points in 7 dimensions no longer pass a 16 MB array through memory at every step
    (twice as fast, and less at the mercy of other programs' memory traffic).
    """
    if len(X1) <= KERNEL_BLOCK_ROWS:
        return _matern52_block(X1, X2, length_scales, variance)
    out = np.empty((len(X1), len(X2)))
    for lo in range(0, len(X1), KERNEL_BLOCK_ROWS):
        out[lo:lo + KERNEL_BLOCK_ROWS] = _matern52_block(X1[lo:lo + KERNEL_BLOCK_ROWS], X2, length_scales, variance)
    return out


@dataclass
class GaussianProcess:
    """A GP regression model on inputs in [0, 1]^d (see the module docstring)."""

    length_scales: np.ndarray = None
    variance: float = 1.0
    noise: float = 1e-2
    X: np.ndarray = field(default=None, repr=False)
    y_mean: float = 0.0
    y_std: float = 1.0

    def fit(self, X, y, restarts: int = 4, seed: int = 0, optimize: bool = True):
        X, y = np.atleast_2d(np.asarray(X, dtype=float)), np.asarray(y, dtype=float)
        if X.shape[0] != y.shape[0] or X.shape[0] < 1:
            raise ValueError(f"X of shape {X.shape} and y of shape {y.shape} are invalid: expected n ≥ 1 matching rows")
        self.X = X
        self._delta = _differences(X, X)  # fixed while θ is fitted
        self._eye = np.eye(len(X))
        self._buffer = np.empty(self._delta.shape)  # C order (see the gradient in _nll)
        self.y_mean, self.y_std = float(y.mean()), float(y.std()) or 1.0
        self.z = (y - self.y_mean) / self.y_std
        d = X.shape[1]
        if self.length_scales is None:
            self.length_scales = np.full(d, 0.3)
        if optimize:
            rng = np.random.default_rng(seed)
            starts = [self._theta()] + [np.r_[rng.uniform(np.log(0.05), np.log(2.0), d), rng.uniform(-1, 1),
                                              rng.uniform(np.log(1e-4), np.log(0.5))] for _ in range(restarts)]
            bounds = [(np.log(1e-3), np.log(20.0))] * d + [(np.log(1e-2), np.log(20.0)), (np.log(1e-6), np.log(2.0))]
            from scipy.optimize import minimize  # imported on first fit: it costs 0.2 s

            best = min((minimize(self._nll, t, jac=True, method="L-BFGS-B", bounds=bounds) for t in starts),
                       key=lambda r: r.fun)
            self._set(best.x)
        self._factor()
        return self

    def _theta(self):
        return np.r_[np.log(self.length_scales), np.log(self.variance), np.log(self.noise)]

    def _set(self, theta):
        d = self.X.shape[1]
        self.length_scales, self.variance, self.noise = np.exp(theta[:d]), float(np.exp(theta[d])), float(np.exp(theta[d + 1]))

    def _nll(self, theta):
        """Negative log marginal likelihood of the standardised outputs, and its gradient."""
        d, n = self.X.shape[1], self.X.shape[0]
        ell, var, noise = np.exp(theta[:d]), np.exp(theta[d]), np.exp(theta[d + 1])
        diff2 = _scaled_squares(self._delta, ell, out=self._buffer)
        r = np.sqrt(_sum_over_dimensions(diff2))
        expo = np.exp(-SQRT5 * r)
        K_signal = var * (1 + SQRT5 * r + 5 * r ** 2 / 3) * expo
        factor = _cholesky(_add_to_diagonal(K_signal.copy(), noise + 1e-9))
        if factor is None:
            return 1e10, np.zeros_like(theta)
        alpha = _solve(factor, self.z)
        nll = 0.5 * self.z @ alpha + np.log(np.diag(factor)).sum() + 0.5 * n * np.log(2 * np.pi)
        W = np.outer(alpha, alpha) - _solve(factor, self._eye)  # dNLL/dθ = −½ tr(W ∂K/∂θ)
        common = var * (5.0 / 3.0) * (1 + SQRT5 * r) * expo       # ∂k/∂log ℓ_d = common · (Δ_d/ℓ_d)²
        grad = np.empty_like(theta)
        # on the C-ordered buffer each slab is one row of n² floats, pairwise-summed as np.sum sums a
        # C-ordered (n, n) product; another layout would add the same floats in another order
        grad[:d] = -0.5 * np.multiply(diff2, W * common, out=diff2).reshape(d, n * n).sum(axis=1)
        grad[d] = -0.5 * (W * K_signal).sum()
        grad[d + 1] = -0.5 * np.trace(W) * noise
        return float(nll), grad

    def _factor(self):
        K = _add_to_diagonal(matern52(self.X, self.X, self.length_scales, self.variance), self.noise + 1e-9)
        self._chol = _cholesky(K)
        if self._chol is None:
            raise np.linalg.LinAlgError("the GP's kernel matrix is not positive definite at its fitted hyperparameters")
        self._alpha = _solve(self._chol, self.z)

    def predict(self, Xs):
        """Posterior mean and variance of the latent function at ``Xs`` (in the original y units)."""
        Xs = np.atleast_2d(np.asarray(Xs, dtype=float))
        Ks = matern52(Xs, self.X, self.length_scales, self.variance)
        mean = Ks @ self._alpha
        v = _solve(self._chol, Ks.T)
        var = np.maximum(self.variance - np.sum(Ks * v.T, axis=1), 1e-12)
        return self.y_mean + self.y_std * mean, var * self.y_std ** 2


def normal_pdf(z):
    """φ(z) = exp(−z²/2) / √(2π), the standard normal density (as scipy.stats writes it); Φ is ``scipy.special.ndtr``."""
    return np.exp(-z ** 2 / 2.0) / np.sqrt(2 * np.pi)


def expected_improvement(mean, variance, best: float, xi: float = 0.0):
    """EI of maximisation at posterior ``mean``/``variance`` against the incumbent ``best``."""
    mean = _validate.float_array("mean", mean)
    variance = _validate.float_array("variance", variance)
    if mean.shape != variance.shape:
        raise ValueError(f"variance of shape {variance.shape} is invalid: expected the shape of mean, {mean.shape}")
    if (variance < 0).any():
        raise ValueError("variance is invalid: a variance cannot be negative")
    best = _validate.real("best", best)
    xi = _validate.real("xi", xi, low=0.0)
    sigma = np.sqrt(np.maximum(variance, 1e-18))
    improvement = mean - best - xi
    z = improvement / sigma
    return improvement * ndtr(z) + sigma * normal_pdf(z)


def latin_hypercube(n: int, d: int, seed: int = 0) -> np.ndarray:
    """n points in [0, 1]^d with exactly one point in each of the n equal strata of every dimension.

    For each dimension in turn, a random permutation of the strata and then a uniform offset within
    each. ``scipy.stats.qmc.LatinHypercube`` draws the same design in another order (all the offsets
    first, then the permutations, and its points sit at ``(perm - u) / n``): seeded with the same
    generator it gives other points (by up to 0.93 in a coordinate, at n = 5, d = 1), so every search
    of act 5 would start elsewhere and its numbers would change.
    """
    n, d = _validate.positive_int("n", n), _validate.positive_int("d", d)
    _validate.memory(n * d * 24.0, f"n={n} with d={d}")
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    return np.column_stack([(rng.permutation(n) + rng.uniform(size=n)) / n for _ in range(d)])


@dataclass
class Space:
    """A box of named parameters; ``log`` marks dimensions searched on a log scale."""

    names: list
    low: np.ndarray
    high: np.ndarray
    log: np.ndarray

    @classmethod
    def of(cls, bounds: dict, log=()):
        if not isinstance(bounds, dict) or not bounds:
            raise ValueError(f"bounds={bounds!r} is invalid: expected a dict name → (low, high) with at least one entry")
        if isinstance(log, str) or not isinstance(log, (tuple, list, set, frozenset)) or set(log) - set(bounds):
            raise ValueError(f"log={log!r} is invalid: expected a tuple of names among {list(bounds)}")
        names = list(bounds)
        for k in names:
            box = bounds[k]
            if not isinstance(box, (tuple, list)) or len(box) != 2:
                raise ValueError(f"bounds[{k!r}]={box!r} is invalid: expected a pair (low, high)")
            for end in box:
                _validate.real(f"bounds[{k!r}]", end)
        low = np.array([bounds[k][0] for k in names], dtype=float)
        high = np.array([bounds[k][1] for k in names], dtype=float)
        for k, lo, hi in zip(names, low, high):
            if not lo < hi:
                raise ValueError(f"bounds[{k!r}]=({lo}, {hi}) is invalid: expected low < high")
            if k in log and lo <= 0:
                raise ValueError(f"bounds[{k!r}]=({lo}, {hi}) is invalid: a log-scaled dimension needs low > 0")
        return cls(names, low, high, np.array([k in log for k in names]))

    def to_params(self, u):
        """Unit-cube points → parameter values (rows)."""
        u = np.atleast_2d(u)
        lo = np.where(self.log, np.log(np.where(self.log, self.low, 1.0)), self.low)
        hi = np.where(self.log, np.log(np.where(self.log, self.high, 1.0)), self.high)
        x = lo + u * (hi - lo)
        return np.where(self.log, np.exp(x), x)


@dataclass
class BayesOptResult:
    space: Space
    U: np.ndarray          # evaluated points in the unit cube, in order
    y: np.ndarray          # their objective values
    gps: list              # the GP fitted before each iteration's choice (for plots)
    n_init: int

    @property
    def params(self) -> np.ndarray:
        return self.space.to_params(self.U)

    @property
    def best(self) -> dict:
        k = int(np.argmax(self.y))
        return dict(zip(self.space.names, self.params[k]), value=float(self.y[k]), index=k)


def bayes_opt(objective, bounds: dict, log=(), n_init: int = 10, n_iter: int = 30, seed: int = 0,
              n_candidates: int = 3000, restarts: int = 3, keep_gps: bool = False,
              progress: bool = False) -> BayesOptResult:
    """Maximise ``objective(params: dict) -> float`` over the box ``bounds`` (name → (low, high)).

    ``progress`` shows a bar over the ``n_init + n_iter`` evaluations. The model's step (fit, predict,
    EI) runs with BLAS capped at one thread; ``objective`` runs outside that cap.
    """
    if not callable(objective):
        raise ValueError(f"objective={objective!r} is invalid: expected a function of a dict of parameters")
    space = Space.of(bounds, log)
    # the GP's cost grows as the cube of the points evaluated: a few hundred is what BO is for
    n_init = _validate.integer("n_init", n_init, low=1, high=1000)
    n_iter = _validate.integer("n_iter", n_iter, low=0, high=1000)
    n_candidates = _validate.integer("n_candidates", n_candidates, low=1, high=10**6)
    restarts = _validate.integer("restarts", restarts, low=1, high=100)
    keep_gps = _validate.flag("keep_gps", keep_gps)
    bar = progress_bar(_validate.flag("progress", progress), n_init + n_iter, "Bayesian optimization", "evaluation")
    design_seed, candidate_stream, fit_stream = _seeding.spawn(seed, 3)  # one stream per use, never shared
    rng = np.random.default_rng(candidate_stream)
    fit_seeds = fit_stream.generate_state(max(n_iter, 1), dtype=np.uint32)  # the GP fit of iteration it
    d = len(space.names)
    U = latin_hypercube(n_init, d, int(design_seed.generate_state(1, dtype=np.uint32)[0]))
    y = np.array([objective(dict(zip(space.names, p))) for p in space.to_params(U)], dtype=float)
    bar.update(n_init)
    gps = []
    gp = GaussianProcess()
    for it in range(n_iter):
        with one_blas_thread():  # the model's matrices are a few dozen wide (see crawlerlib._blas); not the objective
            gp = GaussianProcess(length_scales=gp.length_scales, variance=gp.variance, noise=gp.noise)
            gp.fit(U, y, restarts=restarts, seed=int(fit_seeds[it]))
            if keep_gps:
                gps.append(gp)
            top = U[np.argsort(y)[::-1][:5]]
            local = np.clip(top[rng.integers(0, len(top), n_candidates // 3)] + rng.normal(0, 0.05, (n_candidates // 3, d)),
                            0, 1)
            candidates = np.vstack([rng.uniform(size=(n_candidates, d)), local])
            mean, var = gp.predict(candidates)
            best_mean = gp.predict(U)[0].max()  # the incumbent by the model's mean: robust to noise
            u = candidates[np.argmax(expected_improvement(mean, var, best_mean))]
        U = np.vstack([U, u])
        y = np.append(y, objective(dict(zip(space.names, space.to_params(u)[0]))))
        bar.update()
    bar.close()
    return BayesOptResult(space, U, y, gps, n_init)
