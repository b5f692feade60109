"""Bayesian optimization: a Gaussian-process surrogate and Expected Improvement.

* :class:`GaussianProcess`: Matérn-5/2 kernel with one length scale per dimension (ARD), a signal
  variance and a noise variance, fitted by maximising the log marginal likelihood (analytic
  gradient, several restarts). Inputs live in the unit cube; outputs are standardised.
* :func:`expected_improvement`: EI(x) = (μ − f⁺ − ξ) Φ(z) + σ φ(z), z = (μ − f⁺ − ξ)/σ, for maximisation
  (Φ and φ: :func:`normal_cdf` and :func:`normal_pdf`).
* :func:`latin_hypercube`: n points, exactly one in each of the n strata of every dimension.
* :func:`bayes_opt`: the loop. A Latin-hypercube start, then for each iteration: fit the GP, maximise
  EI over random candidates and local perturbations of the best points, evaluate. Dimensions that
  are scales (α, decay lengths) are searched on a log scale.

A search's choices depend only on its seed, bit for bit, on every machine. A search amplifies a
last-bit difference: the likelihood's optimiser walks another path, the GP's mean shifts, EI's argmax
moves to another candidate and the run evaluates other points. So nothing here goes through code whose
arithmetic depends on the CPU (:mod:`._gp_numerics` holds the numerics, in a fixed order):

* the kernel matrix, its Cholesky factor, the solves, the likelihood's gradient and the posterior are
  numba loops, not LAPACK and BLAS, whose blocking and fused multiply-adds change with the kernel
  OpenBLAS picks for the CPU; exp and log are fdlibm's or the correctly rounded ones of
  :mod:`crawlerlib.elementary`, not NumPy's (SIMD code chosen per CPU) or glibc's (another path with FMA);
* the hyperparameters are fitted by a projected L-BFGS of our own (:func:`._gp_numerics.minimize_in_box`),
  not scipy's L-BFGS-B, whose Fortran code takes its inner products and vector updates from BLAS
  (``ddot``, ``daxpy``): its iterates, and so the optimum it stops at, depend on the BLAS kernel
  (measured: on the likelihood computed in a fixed order, its optima still differ in
  their last bits under OpenBLAS's Prescott, Nehalem and Sandybridge kernels from those under Haswell's).
  Both reach the same likelihoods here (tests/test_bayesopt.py);
* Φ is :func:`normal_cdf`, from elementary operations and fdlibm's exp, instead of scipy's ``ndtr``,
  which calls the platform's libm: EI only ranks the candidates, but a last-bit difference can still
  reorder two of them;
* the local candidates' Gaussian perturbations are Box-Muller draws (:func:`_normal_draws`) from the
  generator's uniform numbers, with fdlibm's log and cos: ``Generator.normal``'s ziggurat takes the
  platform's ``log1p`` for its tail draws and its ``exp`` for its rejection tests.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate, elementary, seeding
from ..elementary import fast_cos, fast_log
from ..progress import progress_bar
from ._gp_numerics import (
    JITTER,
    backward_substitute,
    cholesky_into,
    forward_substitute,
    hyperparameters,
    matern52_into,
    minimize_in_box,
    neg_log_likelihood,
    normal_cdf,
    normal_pdf,
    posterior_into,
)


def matern52(X1, X2, length_scales, variance):
    """k(x, x') = σ² (1 + √5 r + 5r²/3) exp(−√5 r), r² = Σ_d ((x_d − x'_d)/ℓ_d)², for every pair of rows."""
    X1, X2 = np.ascontiguousarray(X1, dtype=float), np.ascontiguousarray(X2, dtype=float)
    out = np.empty((len(X1), len(X2)))
    matern52_into(X1, X2, np.ascontiguousarray(length_scales, dtype=float), float(variance), out)
    return out


LOG_LENGTH_SCALE_BOUNDS = (float(elementary.log(1e-3)), float(elementary.log(20.0)))
LOG_VARIANCE_BOUNDS = (float(elementary.log(1e-2)), float(elementary.log(20.0)))
LOG_NOISE_BOUNDS = (float(elementary.log(1e-6)), float(elementary.log(2.0)))
#: where the random restarts begin: log ℓ, log σ² and log σ_n² uniform in these ranges
LOG_LENGTH_SCALE_STARTS = (float(elementary.log(0.05)), float(elementary.log(2.0)))
LOG_VARIANCE_STARTS = (-1.0, 1.0)
LOG_NOISE_STARTS = (float(elementary.log(1e-4)), float(elementary.log(0.5)))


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
        self.X = np.ascontiguousarray(X)
        self.y_mean, self.y_std = float(y.mean()), float(y.std()) or 1.0
        self.z = (y - self.y_mean) / self.y_std
        d = X.shape[1]
        self.length_scales = np.full(d, 0.3) if self.length_scales is None else np.asarray(self.length_scales, dtype=float)
        if self.length_scales.shape != (d,):
            raise ValueError(f"length_scales of shape {self.length_scales.shape} is invalid: expected one per dimension "
                             f"of X, shape ({d},)")
        if optimize:
            rng = np.random.default_rng(seed)
            starts = [self._theta()] + [np.r_[rng.uniform(*LOG_LENGTH_SCALE_STARTS, d), rng.uniform(*LOG_VARIANCE_STARTS),
                                              rng.uniform(*LOG_NOISE_STARTS)] for _ in range(restarts)]
            low, high = np.array([LOG_LENGTH_SCALE_BOUNDS] * d + [LOG_VARIANCE_BOUNDS, LOG_NOISE_BOUNDS]).T
            best = min((minimize_in_box(self._nll, t, low, high) for t in starts), key=lambda r: r[1])
            self._set(best[0])
        self._factor()
        return self

    def _theta(self):
        return elementary.log(np.r_[self.length_scales, self.variance, self.noise])

    def _set(self, theta):
        self.length_scales, self.variance, self.noise = hyperparameters(np.asarray(theta, dtype=float), self.X.shape[1])

    def _nll(self, theta):
        """Negative log marginal likelihood of the standardised outputs, and its gradient in θ (inf where
        the kernel matrix is not positive definite)."""
        grad = np.empty(len(theta))
        return neg_log_likelihood(self.X, self.z, np.asarray(theta, dtype=float), grad), grad

    def _factor(self):
        K = matern52(self.X, self.X, self.length_scales, self.variance)
        K.flat[::len(K) + 1] += self.noise + JITTER
        self._U = np.empty_like(K)  # the Cholesky factor L of K, transposed: K = Uᵀ U
        if not cholesky_into(K, self._U):
            raise np.linalg.LinAlgError("the GP's kernel matrix is not positive definite at its fitted hyperparameters")
        w, self._alpha = np.empty(len(K)), np.empty(len(K))
        forward_substitute(self._U, self.z, w)
        backward_substitute(self._U, w, self._alpha)  # K⁻¹ z

    def predict(self, Xs):
        """Posterior mean and variance of the latent function at ``Xs`` (in the original y units)."""
        Xs = np.ascontiguousarray(np.atleast_2d(np.asarray(Xs, dtype=float)))
        if Xs.ndim != 2 or Xs.shape[1] != self.X.shape[1]:
            raise ValueError(f"Xs of shape {Xs.shape} is invalid: expected rows of {self.X.shape[1]} coordinates")
        mean, var = np.empty(len(Xs)), np.empty(len(Xs))
        posterior_into(Xs, self.X, self.length_scales, self.variance, self._U, self._alpha, mean, var)
        return self.y_mean + self.y_std * mean, np.maximum(var, 1e-12) * (self.y_std * self.y_std)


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
    return improvement * normal_cdf(z) + sigma * normal_pdf(z)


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
        lo = np.where(self.log, elementary.log(np.where(self.log, self.low, 1.0)), self.low)
        hi = np.where(self.log, elementary.log(np.where(self.log, self.high, 1.0)), self.high)
        x = lo + u * (hi - lo)
        return np.where(self.log, elementary.exp(np.where(self.log, x, 0.0)), x)


def _normal_draws(rng, size):
    """Standard normal draws, √(−2 log u₁) cos(2π u₂) for independent uniforms u₁ in (0, 1], u₂ in [0, 1)."""
    u1, u2 = 1.0 - rng.uniform(size=size), rng.uniform(size=size)
    return np.sqrt(-2.0 * fast_log(u1)) * fast_cos(2.0 * np.pi * u2)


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

    ``progress`` shows a bar over the ``n_init + n_iter`` evaluations.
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
    design_seed, candidate_stream, fit_stream = seeding.spawn(seed, 3)  # one stream per use, never shared
    rng = np.random.default_rng(candidate_stream)
    fit_seeds = fit_stream.generate_state(max(n_iter, 1), dtype=np.uint32)  # the GP fit of iteration it
    d = len(space.names)
    U = latin_hypercube(n_init, d, int(design_seed.generate_state(1, dtype=np.uint32)[0]))
    y = np.array([objective(dict(zip(space.names, p))) for p in space.to_params(U)], dtype=float)
    bar.update(n_init)
    gps = []
    gp = GaussianProcess()
    for it in range(n_iter):
        gp = GaussianProcess(length_scales=gp.length_scales, variance=gp.variance, noise=gp.noise)
        gp.fit(U, y, restarts=restarts, seed=int(fit_seeds[it]))
        if keep_gps:
            gps.append(gp)
        top = U[np.argsort(y, kind="stable")[::-1][:5]]  # stable: ties in the same order on every machine
        local = np.clip(top[rng.integers(0, len(top), n_candidates // 3)] + 0.05 * _normal_draws(rng, (n_candidates // 3, d)),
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
