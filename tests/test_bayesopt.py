import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib.hpo import GaussianProcess, _gp_numerics, bayes_opt, expected_improvement, latin_hypercube
from crawlerlib.hpo.bayesopt import matern52


def test_gp_posterior_matches_scikit_learn_for_a_fixed_kernel():
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern

    rng = np.random.default_rng(0)
    X = rng.uniform(size=(15, 2))
    y = np.sin(6 * X[:, 0]) + X[:, 1] ** 2
    ell, variance, noise = np.array([0.3, 0.7]), 1.7, 1e-3
    gp = GaussianProcess(length_scales=ell, variance=variance, noise=noise)
    gp.fit(X, y, optimize=False)
    # sklearn on the same standardised targets, with the same kernel and noise (alpha)
    z = (y - y.mean()) / y.std()
    kernel = ConstantKernel(variance, "fixed") * Matern(length_scale=ell, length_scale_bounds="fixed", nu=2.5)
    reference = GaussianProcessRegressor(kernel, alpha=noise + 1e-9, optimizer=None, normalize_y=False).fit(X, z)
    Xs = rng.uniform(size=(20, 2))
    mean, var = gp.predict(Xs)
    ref_mean, ref_std = reference.predict(Xs, return_std=True)
    assert np.allclose(mean, y.mean() + y.std() * ref_mean, atol=1e-8)
    assert np.allclose(var, (y.std() * ref_std) ** 2, rtol=1e-6, atol=1e-10)


def test_marginal_likelihood_gradient_matches_finite_differences():
    rng = np.random.default_rng(1)
    X = rng.uniform(size=(12, 3))
    gp = GaussianProcess().fit(X, rng.normal(size=12), optimize=False)
    theta = np.log(np.r_[0.4, 0.2, 0.9, 1.3, 0.05])
    _, grad = gp._nll(theta)
    h = 1e-6
    numeric = [(gp._nll(theta + h * e)[0] - gp._nll(theta - h * e)[0]) / (2 * h) for e in np.eye(len(theta))]
    assert np.allclose(grad, numeric, rtol=1e-5, atol=1e-7)


def test_fitting_raises_the_marginal_likelihood():
    rng = np.random.default_rng(2)
    X = rng.uniform(size=(25, 2))
    y = np.sin(8 * X[:, 0]) + 0.05 * rng.normal(size=25)
    fixed = GaussianProcess(length_scales=np.array([2.0, 2.0])).fit(X, y, optimize=False)
    fitted = GaussianProcess().fit(X, y)
    assert fitted._nll(fitted._theta())[0] < fixed._nll(fixed._theta())[0]
    assert fitted.length_scales[0] < fitted.length_scales[1]  # x0 matters, x1 does not


@settings(max_examples=20, deadline=None)
@given(st.floats(-2, 2), st.floats(0.01, 4), st.floats(-2, 2))
def test_expected_improvement_agrees_with_monte_carlo(mean, variance, best):
    samples = np.random.default_rng(0).normal(mean, np.sqrt(variance), 400_000)
    mc = np.maximum(samples - best, 0).mean()
    assert expected_improvement(mean, variance, best) == pytest.approx(mc, rel=0.02, abs=2e-3)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 40), st.integers(1, 7), st.integers(0, 1000))
def test_latin_hypercube_has_one_point_per_stratum(n, d, seed):
    U = latin_hypercube(n, d, seed)
    assert U.shape == (n, d) and ((U >= 0) & (U < 1)).all()
    for column in U.T:
        assert sorted(np.floor(column * n).astype(int)) == list(range(n))


def branin(x1, x2):
    a, b, c, r, s, t = 1, 5.1 / (4 * np.pi ** 2), 5 / np.pi, 6, 10, 1 / (8 * np.pi)
    return a * (x2 - b * x1 ** 2 + c * x1 - r) ** 2 + s * (1 - t) * np.cos(x1) + s


def test_bayes_opt_finds_the_branin_minimum_within_40_evaluations():
    result = bayes_opt(lambda p: -branin(p["x1"], p["x2"]), {"x1": (-5, 10), "x2": (0, 15)}, n_init=10, n_iter=30, seed=0)
    assert len(result.y) == 40
    assert -result.best["value"] < 0.397887 + 0.1  # the global minimum is 0.397887


def test_log_dimensions_are_searched_on_a_log_scale():
    result = bayes_opt(lambda p: -abs(np.log10(p["decay"]) - 4), {"decay": (1e2, 1e6)}, log=("decay",), n_init=5, n_iter=5)
    assert ((result.params[:, 0] >= 1e2) & (result.params[:, 0] <= 1e6)).all()
    assert result.best["decay"] == pytest.approx(1e4, rel=0.5)


def test_bad_bounds_raise():
    with pytest.raises(ValueError, match="low < high"):
        bayes_opt(lambda p: 0.0, {"x": (1.0, 1.0)})
    with pytest.raises(ValueError, match="log-scaled"):
        bayes_opt(lambda p: 0.0, {"x": (0.0, 1.0)}, log=("x",))
    with pytest.raises(ValueError, match="n_init"):
        bayes_opt(lambda p: 0.0, {"x": (0.0, 1.0)}, n_init=0)


def test_a_progress_bar_leaves_the_search_unchanged():
    objective = lambda p: -(p["x"] - 0.3) ** 2  # noqa: E731
    plain = bayes_opt(objective, {"x": (0.0, 1.0)}, n_init=4, n_iter=3, seed=2)
    with_bar = bayes_opt(objective, {"x": (0.0, 1.0)}, n_init=4, n_iter=3, seed=2, progress=True)
    assert np.array_equal(plain.U, with_bar.U) and np.array_equal(plain.y, with_bar.y)
    with pytest.raises(ValueError, match="progress"):
        bayes_opt(objective, {"x": (0.0, 1.0)}, n_init=2, n_iter=0, progress="yes")


# --- the numerics in a fixed order (crawlerlib.hpo._gp_numerics) against LAPACK, scipy and exact values ---


def _matern(X1, X2, length_scales, variance):
    out = np.empty((len(X1), len(X2)))
    _gp_numerics.matern52_into(X1, X2, np.asarray(length_scales, dtype=float), variance, out)
    return out


def _kernel_matrix(rng, n, d, noise):
    X = rng.uniform(size=(n, d))
    return _matern(X, X, rng.uniform(0.1, 1.0, d), 1.3) + (noise + _gp_numerics.JITTER) * np.eye(n)


def _factor(K):
    U = np.empty_like(K)
    assert _gp_numerics.cholesky_into(K, U)
    return U


@pytest.mark.parametrize("n, d, noise", [(1, 1, 1e-2), (2, 1, 1e-2), (10, 1, 1e-3), (25, 3, 1e-2), (40, 2, 1e-3),
                                         (70, 7, 1e-3), (130, 4, 1e-2)])
def test_the_cholesky_factor_and_the_solves_agree_with_lapack(n, d, noise):
    from scipy.linalg import cho_solve, cholesky

    rng = np.random.default_rng(n + d)
    K = _kernel_matrix(rng, n, d, noise)
    U, reference = _factor(K), cholesky(K, lower=False)
    assert np.array_equal(U, np.triu(U))  # the strict lower triangle is written as zeros
    assert np.abs(U - reference).max() <= 1e-12 * np.abs(reference).max()
    b = rng.normal(size=n)
    w, x = np.empty(n), np.empty(n)
    _gp_numerics.forward_substitute(U, b, w)
    _gp_numerics.backward_substitute(U, w, x)
    expected = cho_solve((reference, False), b)
    assert np.abs(x - expected).max() <= 1e-12 * np.abs(expected).max()


@pytest.mark.parametrize("noise", [1e-6, 1e-9])
def test_an_ill_conditioned_kernel_matrix_is_solved_as_accurately_as_by_lapack(noise):
    """At a condition number of 1e7 or more, two correct solvers differ by cond · ε; what must hold is the
    backward error: the residual of our solution is no larger than LAPACK's (within a factor 4)."""
    from scipy.linalg import cho_factor, cho_solve

    rng = np.random.default_rng(7)
    X = rng.uniform(size=(60, 2))
    K = _matern(X, X, [1.5, 1.5], 1.3) + (noise + _gp_numerics.JITTER) * np.eye(60)  # long length scales
    assert np.linalg.cond(K) > 1e6
    b = rng.normal(size=60)
    w, x = np.empty(60), np.empty(60)
    U = _factor(K)
    _gp_numerics.forward_substitute(U, b, w)
    _gp_numerics.backward_substitute(U, w, x)
    ours, theirs = np.abs(K @ x - b).max(), np.abs(K @ cho_solve(cho_factor(K), b) - b).max()
    assert ours <= 4 * theirs + 1e-15


def test_a_matrix_that_is_not_positive_definite_is_reported_not_factored():
    U = np.empty((2, 2))
    assert not _gp_numerics.cholesky_into(np.array([[1.0, 2.0], [2.0, 1.0]]), U)
    assert not _gp_numerics.cholesky_into(np.array([[0.0, 0.0], [0.0, 1.0]]), U)
    assert not _gp_numerics.cholesky_into(np.array([[np.nan, 0.0], [0.0, 1.0]]), U)
    assert _gp_numerics.cholesky_into(np.array([[4.0, 2.0], [2.0, 3.0]]), U)
    assert np.array_equal(U, [[2.0, 1.0], [0.0, np.sqrt(2.0)]])  # every step exact here


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 30), st.integers(0, 2**32 - 1))
def test_the_factor_reproduces_its_matrix(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    K = A @ A.T / n + 0.1 * np.eye(n)
    U = _factor(K)
    assert np.allclose(U.T @ U, K, rtol=0, atol=1e-12 * np.abs(K).max())
    assert (np.diag(U) > 0).all()


def _reference_nll(X, z, theta):
    """The marginal likelihood and its gradient as first written, with LAPACK, NumPy's exp and log."""
    from scipy.linalg import cho_factor, cho_solve

    d, n = X.shape[1], X.shape[0]
    ell, var, noise = np.exp(theta[:d]), np.exp(theta[d]), np.exp(theta[d + 1])
    diff2 = ((X[:, None, :] - X[None, :, :]) / ell) ** 2
    r = np.sqrt(diff2.sum(axis=2))
    expo = np.exp(-np.sqrt(5.0) * r)
    K_signal = var * (1 + np.sqrt(5.0) * r + 5 * r ** 2 / 3) * expo
    factor = cho_factor(K_signal + (noise + 1e-9) * np.eye(n), lower=True)
    alpha = cho_solve(factor, z)
    nll = 0.5 * z @ alpha + np.sum(np.log(np.diag(factor[0]))) + 0.5 * n * np.log(2 * np.pi)
    W = np.outer(alpha, alpha) - cho_solve(factor, np.eye(n))
    common = var * (5.0 / 3.0) * (1 + np.sqrt(5.0) * r) * expo
    grad = np.array([-0.5 * np.sum(W * common * diff2[:, :, j]) for j in range(d)]
                    + [-0.5 * np.sum(W * K_signal), -0.5 * np.trace(W) * noise])
    return float(nll), grad


@pytest.mark.parametrize("d, n", [(1, 5), (1, 40), (2, 40), (7, 40), (9, 40), (7, 70)])
def test_the_likelihood_and_its_gradient_agree_with_the_plain_formulas(d, n):
    rng = np.random.default_rng(d + n)
    X, y = rng.random((n, d)), rng.normal(size=n)
    z = (y - y.mean()) / y.std()
    grad = np.empty(d + 2)
    for _ in range(4):
        theta = np.r_[rng.uniform(-2, 1, d), rng.uniform(-1, 1), rng.uniform(-6, -1)]
        nll = _gp_numerics.neg_log_likelihood(X, z, theta, grad)
        plain_nll, plain_grad = _reference_nll(X, z, theta)
        assert nll == pytest.approx(plain_nll, rel=1e-12, abs=1e-12)
        assert np.abs(grad - plain_grad).max() <= 1e-9 * max(1.0, np.abs(plain_grad).max())


def test_the_likelihood_is_infinite_where_the_kernel_matrix_is_not_positive_definite():
    X = np.array([[0.2], [0.2], [0.7]])  # two equal rows: singular without noise
    grad = np.full(3, 7.0)
    # σ² = 1e12: the noise and the jitter vanish in the rounding of the diagonal, and K is singular in floats
    theta = np.array([np.log(0.3), np.log(1e12), np.log(1e-300)])
    nll = _gp_numerics.neg_log_likelihood(X, np.array([1.0, -1.0, 0.5]), theta, grad)
    assert nll == np.inf and np.array_equal(grad, np.zeros(3))


def test_the_kernel_is_the_documented_formula_bit_for_bit():
    """r² summed over the dimensions in order, then σ² (1 + √5 r + 5r²/3) · fdlibm's exp(−√5 r)."""
    import math

    from crawlerlib.elementary import fast_exp

    rng = np.random.default_rng(4)
    A, B, ls = rng.random((9, 3)), rng.random((6, 3)), rng.uniform(0.1, 2, 3)
    expected = np.empty((9, 6))
    for i in range(9):
        for j in range(6):
            r2 = 0.0
            for k in range(3):
                t = (A[i, k] - B[j, k]) / ls[k]
                r2 += t * t
            r = math.sqrt(r2)
            expected[i, j] = 1.7 * (1.0 + math.sqrt(5.0) * r + 5.0 * (r * r) / 3.0) * float(fast_exp(-math.sqrt(5.0) * r))
    assert np.array_equal(_matern(A, B, ls, 1.7), expected)
    r = np.sqrt((((A[:, None, :] - B[None, :, :]) / ls) ** 2).sum(axis=2))
    assert np.allclose(expected, 1.7 * (1 + np.sqrt(5) * r + 5 * r ** 2 / 3) * np.exp(-np.sqrt(5) * r), rtol=1e-15, atol=0)


def test_the_posterior_agrees_with_scipys_cholesky_solve():
    from scipy.linalg import cho_factor, cho_solve

    rng = np.random.default_rng(3)
    X, y, Xs = rng.random((25, 3)), rng.normal(size=25), rng.random((50, 3))
    gp = GaussianProcess(length_scales=np.array([0.3, 0.5, 0.8]), variance=1.3, noise=0.05).fit(X, y, optimize=False)
    factor = cho_factor(matern52(X, X, gp.length_scales, gp.variance) + (gp.noise + 1e-9) * np.eye(25), lower=True)
    Ks = matern52(Xs, X, gp.length_scales, gp.variance)
    mean = gp.y_mean + gp.y_std * (Ks @ cho_solve(factor, gp.z))
    var = np.maximum(gp.variance - np.sum(Ks * cho_solve(factor, Ks.T).T, axis=1), 1e-12) * gp.y_std ** 2
    got_mean, got_var = gp.predict(Xs)
    assert np.abs(got_mean - mean).max() <= 1e-12 * np.abs(mean).max()
    assert np.abs(got_var - var).max() <= 1e-12 * np.abs(var).max()


def test_the_posterior_of_a_candidate_does_not_depend_on_the_others():
    """predict works on blocks of candidates; every candidate's floats are those it gets alone, in the
    first block, the middle ones and the last, shorter one."""
    rng = np.random.default_rng(5)
    X, y = rng.random((30, 4)), rng.normal(size=30)
    gp = GaussianProcess(length_scales=np.array([0.3, 0.5, 0.8, 0.2]), noise=0.01).fit(X, y, optimize=False)
    Xs = rng.random((3 * _gp_numerics.POSTERIOR_BLOCK + 17, 4))
    mean, var = gp.predict(Xs)
    for i in (0, 1, _gp_numerics.POSTERIOR_BLOCK - 1, _gp_numerics.POSTERIOR_BLOCK, 2 * _gp_numerics.POSTERIOR_BLOCK + 5,
              len(Xs) - 1):
        alone_mean, alone_var = gp.predict(Xs[i])
        assert alone_mean[0] == mean[i] and alone_var[0] == var[i]
    with pytest.raises(ValueError, match="Xs"):
        gp.predict(rng.random((3, 5)))
    with pytest.raises(ValueError, match="length_scales"):
        GaussianProcess(length_scales=[0.3, 0.5]).fit(X, y, optimize=False)


# --- the optimiser of the hyperparameters ------------------------------------------------------------


def _problems():
    """(X, y) of GP fits like act 5's: 1 to 7 dimensions, 10 to 70 points, smooth to noisy outputs."""
    for seed, (n, d, noise) in enumerate([(10, 1, 0.01), (25, 2, 0.1), (40, 3, 0.5), (70, 7, 0.1), (15, 7, 0.01),
                                          (40, 2, 0.0), (60, 5, 0.3)]):
        rng = np.random.default_rng(seed)
        X = rng.uniform(size=(n, d))
        yield X, np.sin(6 * X[:, 0]) + (X[:, 1:] ** 2).sum(axis=1) + noise * rng.normal(size=n)


@pytest.mark.parametrize("problem", list(_problems()), ids=lambda p: f"n{p[0].shape[0]}-d{p[0].shape[1]}")
def test_the_fit_reaches_a_likelihood_as_good_as_scipys_lbfgsb(problem):
    """From the same starting points, the best of our projected L-BFGS's optima is no worse than the
    best of scipy's L-BFGS-B (given the same likelihood, with 1e10 where it is undefined, as scipy needs)."""
    from scipy.optimize import minimize

    from crawlerlib.hpo.bayesopt import LOG_LENGTH_SCALE_BOUNDS, LOG_NOISE_BOUNDS, LOG_VARIANCE_BOUNDS

    X, y = problem
    d = X.shape[1]
    gp = GaussianProcess().fit(X, y, restarts=4, seed=11)
    ours = gp._nll(gp._theta())[0]
    rng = np.random.default_rng(11)  # the fit's own starting points
    starts = [np.log(np.r_[np.full(d, 0.3), 1.0, 1e-2])] + [
        np.r_[rng.uniform(np.log(0.05), np.log(2.0), d), rng.uniform(-1, 1), rng.uniform(np.log(1e-4), np.log(0.5))]
        for _ in range(4)]
    bounds = [LOG_LENGTH_SCALE_BOUNDS] * d + [LOG_VARIANCE_BOUNDS, LOG_NOISE_BOUNDS]

    def finite(theta):
        value, grad = gp._nll(theta)
        return (value, grad) if np.isfinite(value) else (1e10, np.zeros_like(grad))

    theirs = min(minimize(finite, t, jac=True, method="L-BFGS-B", bounds=bounds).fun for t in starts)
    assert ours <= theirs + 1e-7 * max(1.0, abs(theirs))


def test_the_optimiser_finds_a_minimum_on_the_boundary_and_one_inside():
    from crawlerlib.hpo._gp_numerics import minimize_in_box

    target, weights = np.array([2.0, -0.5, 0.3, -3.0]), np.array([1.0, 10.0, 0.1, 3.0])

    def bowl(x):  # minimum at target; in the box [-1, 1]^4 at clip(target)
        return float(np.sum(weights * (x - target) ** 2)), 2 * weights * (x - target)

    x, fx = minimize_in_box(bowl, np.zeros(4), -np.ones(4), np.ones(4))  # stops at a gradient below 1e-5
    assert np.allclose(x, np.clip(target, -1, 1), atol=1e-5 / (2 * weights))
    assert x[0] == 1.0 and x[3] == -1.0  # held exactly on the bounds
    x, fx = minimize_in_box(bowl, np.zeros(4), -np.ones(4), np.ones(4), gradient_tolerance=1e-12, relative_tolerance=0.0)
    assert np.allclose(x, np.clip(target, -1, 1), atol=1e-12)

    def rosenbrock(x):
        a, b = x
        return (1 - a) ** 2 + 100 * (b - a * a) ** 2, np.array([-2 * (1 - a) - 400 * a * (b - a * a), 200 * (b - a * a)])

    x, fx = minimize_in_box(rosenbrock, np.array([-1.2, 1.0]), np.array([-2.0, -2.0]), np.array([2.0, 2.0]))
    assert np.allclose(x, [1.0, 1.0], atol=1e-4) and fx < 1e-8


def test_the_optimiser_halves_its_step_where_the_function_is_undefined():
    from crawlerlib.hpo._gp_numerics import minimize_in_box

    def wall(x):  # defined for x < 0.5 only, decreasing towards the wall
        return (np.inf, np.zeros(1)) if x[0] >= 0.5 else (float(-x[0]), np.array([-1.0]))

    x, fx = minimize_in_box(wall, np.array([0.0]), np.array([-1.0]), np.array([1.0]))
    assert 0.49 < x[0] < 0.5 and fx == -x[0]


# --- Φ, φ, EI and the candidates' draws ------------------------------------------------------------------


def _upper_tail(x: float):
    """1 − Φ(x) for x ≥ 0 in decimal arithmetic, φ(x) R(x) with R, the Mills ratio, from the series of Φ
    (with digits to spare for its cancellation) below 6 and from Laplace's continued fraction, 3000
    terms deep, above."""
    from decimal import Decimal, localcontext

    with localcontext() as context:
        context.prec = 60
        pi = Decimal("3.14159265358979323846264338327950288419716939937510582097494459230781640628620899863")
        d = Decimal(x)
        density = (-(d * d) / 2).exp() / (2 * pi).sqrt()
        if x >= 6:
            t = d
            for k in range(3000, 0, -1):
                t = d + k / t
            return density / t
        term = total = d
        n = 0
        while term > Decimal(10) ** -60 * total:
            n += 1
            term = term * d * d / (2 * n + 1)
            total += term
        return Decimal("0.5") - density * total


def test_the_normal_distribution_function_is_accurate_in_both_tails():
    from decimal import Decimal

    from crawlerlib.hpo._gp_numerics import normal_cdf

    rng = np.random.default_rng(8)
    for z in np.r_[-rng.uniform(0, 6, 60), -rng.uniform(6, 38, 30), [0.0, -0.5, -4.5, -4.49, -37.5]]:
        exact = _upper_tail(-z)
        tolerance = 2.2e-16 * (8 + z * z / 2)  # exp(−z²/2) carries the rounding of z²
        assert abs(Decimal(float(normal_cdf(z))) - exact) <= Decimal(tolerance) * exact, z
        assert abs(Decimal(float(normal_cdf(-z))) - (1 - exact)) <= Decimal(4.5e-16), -z
    assert normal_cdf(-40.0) == 0.0 and normal_cdf(40.0) == 1.0 and np.isnan(normal_cdf(np.nan))
    assert normal_cdf(-np.inf) == 0.0 and normal_cdf(np.inf) == 1.0


def test_ei_agrees_with_scipys_normal_distribution():
    from scipy.special import ndtr

    from crawlerlib.hpo.bayesopt import normal_pdf

    rng = np.random.default_rng(9)
    mean, variance = rng.normal(0, 1, 5000), rng.uniform(1e-6, 2, 5000)
    sigma = np.sqrt(variance)
    z = (mean - 0.8) / sigma
    expected = (mean - 0.8) * ndtr(z) + sigma * np.exp(-z ** 2 / 2) / np.sqrt(2 * np.pi)
    assert np.allclose(expected_improvement(mean, variance, 0.8), expected, rtol=1e-11, atol=1e-13)
    assert np.allclose(normal_pdf(z), np.exp(-z ** 2 / 2) / np.sqrt(2 * np.pi), rtol=1e-15, atol=0)


def test_the_local_candidates_perturbations_are_standard_normal():
    from scipy import stats

    from crawlerlib.hpo.bayesopt import _normal_draws

    draws = _normal_draws(np.random.default_rng(10), (200_000,))
    assert stats.kstest(draws, "norm").pvalue > 0.01
    assert abs(draws.mean()) < 0.01 and abs(draws.std() - 1) < 0.01


def test_parameters_map_from_the_unit_cube_on_linear_and_log_scales():
    from crawlerlib.hpo.bayesopt import Space

    space = Space.of({"a": (-2.0, 3.0), "b": (1e2, 1e6)}, log=("b",))
    u = np.array([[0.0, 0.0], [0.5, 0.5], [1.0, 1.0], [0.2, 0.25]])
    params = space.to_params(u)
    assert np.array_equal(params[:, 0], -2.0 + u[:, 0] * 5.0)
    assert np.allclose(params[:, 1], 10 ** (2 + 4 * u[:, 1]), rtol=1e-14)


def test_far_tails_and_far_points_give_zero_not_a_huge_number():
    """exp's argument reaches −745 at a scaled distance of 333 (a length scale of 0.003 does it) and at
    |z| = 38.6; there elementary.fast_exp returned ~1e308 (its power of two 2^−1075 read out of its
    table's bounds), so the GP takes exp as 0 below −744."""
    from crawlerlib.hpo.bayesopt import normal_pdf

    r = np.array([[744.9 / np.sqrt(5.0)]])
    assert _matern(np.zeros((1, 1)), r, [1.0], 1.0)[0, 0] == 0.0
    z = np.sqrt(2 * 744.9)
    assert normal_pdf(z) == 0.0 and normal_pdf(-z) == 0.0
    assert _gp_numerics.normal_cdf(-z) == 0.0 and _gp_numerics.normal_cdf(z) == 1.0
    assert expected_improvement(np.array([0.0]), np.array([1.0]), z)[0] == 0.0
    X = np.array([[0.0], [1.0]])  # ℓ = 0.002: the two points 500 length scales apart
    gp = GaussianProcess(length_scales=np.array([0.002]), noise=1e-4).fit(X, np.array([0.0, 1.0]), optimize=False)
    mean, var = gp.predict(np.array([[0.5], [0.999]]))
    assert np.isfinite(mean).all() and np.isfinite(var).all() and mean[0] == gp.y_mean
