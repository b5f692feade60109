"""Scaling-law fits of an optimal hyperparameter against the budget.

* power law:   y = a · B^b        (least squares on log y against log B)
* saturation:  y = T∞ · B / (B + K) (nonlinear least squares in log space): y grows like
  (T∞/K)·B for small budgets and levels off at T∞, the most of it the task ever benefits from.

Both take optional bootstrap replicates of y (resampled over seeds) and return percentile
intervals of their parameters.

Both fits are computed here in a fixed order of operations, with the course's own log and exp
(:mod:`crawlerlib.elementary`), instead of LAPACK's least squares (``np.polyfit``, scipy's
``least_squares``), whose last bits depend on the CPU's BLAS kernel: the straight line has its closed
form, and the saturation law, for a fixed K, has a closed-form best log T∞ (the mean residual), so
its fit is a search over log K alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate, elementary, stats
from .._numba import jit
from ..elementary import fast_exp, fast_log


def _check(B, y, y_name="y"):
    B = _validate.float_array("B", B, ndim=1)
    y = _validate.float_array(y_name, y, ndim=(1, 2))
    if B.shape != y.shape[-1:] or len(B) < 2:
        raise ValueError(f"B of shape {B.shape} and {y_name} of shape {y.shape} are invalid: "
                         "expected at least 2 budgets and a value for each")
    if (B <= 0).any():
        raise ValueError("B is invalid: budgets must all be > 0 for a fit in log space")
    if (y <= 0).any():
        raise ValueError(f"{y_name} is invalid: values must all be > 0 for a fit in log space")
    return B, y


@dataclass(frozen=True)
class PowerLaw:
    a: float
    b: float
    a_ci: tuple = (np.nan, np.nan)
    b_ci: tuple = (np.nan, np.nan)

    def __call__(self, B):
        return self.a * elementary.power(np.asarray(B, dtype=float), self.b)


@dataclass(frozen=True)
class Saturation:
    t_inf: float
    k: float
    t_inf_ci: tuple = (np.nan, np.nan)
    k_ci: tuple = (np.nan, np.nan)

    def __call__(self, B):
        B = np.asarray(B, dtype=float)
        return self.t_inf * B / (B + self.k)


def _line(x, y):
    """Least-squares slope and intercept of y against x, from the centred sums (the closed form)."""
    n = len(x)
    x_mean, y_mean = sum(x) / n, sum(y) / n
    sxy = sum((xi - x_mean) * (yi - y_mean) for xi, yi in zip(x, y))
    sxx = sum((xi - x_mean) ** 2 for xi in x)
    slope = sxy / sxx
    return slope, y_mean - slope * x_mean


def _power(B, y):
    b, log_a = _line(elementary.log(B).tolist(), elementary.log(y).tolist())
    return float(elementary.exp(log_a)), float(b)


#: the search over log K: a grid from 10 e-folds below the smallest budget to 10 above the largest,
#: then golden-section steps on the best grid cell until it is narrower than 1e-12
_GRID, _GOLDEN = 400, (5 ** 0.5 - 1) / 2


@jit
def _profile(log_B, B, log_y, log_k):
    """For this K: the best log T∞ (the mean residual) and the sum of squares left."""
    n = log_B.shape[0]
    k = fast_exp(log_k)
    r = np.empty(n)
    total = 0.0
    for i in range(n):
        r[i] = log_y[i] - log_B[i] + fast_log(B[i] + k)
        total += r[i]
    log_t = total / n
    squares = 0.0
    for i in range(n):
        squares += (r[i] - log_t) ** 2
    return log_t, squares


@jit
def _saturation_search(B, log_B, log_y):
    """The saturation fit's best log-scale: a grid over log B ± 10, then a golden-section search between the
    grid's best point's neighbours on the profiled squared error (:func:`_profile`).
    """
    low, high = log_B.min() - 10.0, log_B.max() + 10.0
    best, best_loss = 0, np.inf
    for i in range(_GRID + 1):
        loss = _profile(log_B, B, log_y, low + (high - low) * i / _GRID)[1]
        if loss < best_loss:
            best, best_loss = i, loss
    a = low + (high - low) * max(best - 1, 0) / _GRID
    b = low + (high - low) * min(best + 1, _GRID) / _GRID
    c, d = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    fc, fd = _profile(log_B, B, log_y, c)[1], _profile(log_B, B, log_y, d)[1]
    while b - a > 1e-12:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - _GOLDEN * (b - a)
            fc = _profile(log_B, B, log_y, c)[1]
        else:
            a, c, fc = c, d, fd
            d = a + _GOLDEN * (b - a)
            fd = _profile(log_B, B, log_y, d)[1]
    log_k = (a + b) / 2
    return _profile(log_B, B, log_y, log_k)[0], log_k


def _saturation(B, y):
    log_t, log_k = _saturation_search(B, elementary.log(B), elementary.log(y))
    return float(elementary.exp(log_t)), float(elementary.exp(log_k))


def _fit(law, estimate, B, y, replicates, confidence):
    """The law's parameters fitted to ``y``, with percentile intervals over the bootstrap replicates."""
    B, y = _check(B, y)
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    point = estimate(B, y)
    if replicates is None:
        return law(*point)
    _, replicates = _check(B, replicates, "replicates")
    intervals = stats.percentile_interval(np.array([estimate(B, r) for r in replicates]), confidence, axis=0).T
    return law(*point, *(tuple(ci) for ci in intervals))


def fit_power_law(B, y, replicates=None, confidence: float = stats.CONFIDENCE) -> PowerLaw:
    """Fit y = a·B^b; ``replicates`` (n_boot, len(B)) gives bootstrap intervals."""
    return _fit(PowerLaw, _power, B, y, replicates, confidence)


def fit_saturation(B, y, replicates=None, confidence: float = stats.CONFIDENCE) -> Saturation:
    """Fit y = T∞·B/(B + K); ``replicates`` (n_boot, len(B)) gives bootstrap intervals."""
    return _fit(Saturation, _saturation, B, y, replicates, confidence)
