"""Scaling-law fits of an optimal hyperparameter against the budget.

* power law:   y = a · B^b        (least squares on log y against log B)
* saturation:  y = T∞ · B / (B + K) (nonlinear least squares in log space): y grows like
  (T∞/K)·B for small budgets and levels off at T∞, the most of it the task ever benefits from.

Both take optional bootstrap replicates of y (resampled over seeds) and return percentile
intervals of their parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares


def _check(B, y):
    B, y = np.asarray(B, dtype=float), np.asarray(y, dtype=float)
    if B.ndim != 1 or B.shape != y.shape[-1:] or len(B) < 2:
        raise ValueError(f"budgets of shape {B.shape} and values of shape {y.shape} are invalid: "
                         "expected at least 2 budgets and matching values")
    if (B <= 0).any() or (y <= 0).any():
        raise ValueError("budgets and values must all be > 0 for a fit in log space")
    return B, y


def _interval(samples, confidence):
    return tuple(np.quantile(samples, [(1 - confidence) / 2, (1 + confidence) / 2], axis=0).T)


@dataclass(frozen=True)
class PowerLaw:
    a: float
    b: float
    a_ci: tuple = (np.nan, np.nan)
    b_ci: tuple = (np.nan, np.nan)

    def __call__(self, B):
        return self.a * np.asarray(B, dtype=float) ** self.b


@dataclass(frozen=True)
class Saturation:
    t_inf: float
    k: float
    t_inf_ci: tuple = (np.nan, np.nan)
    k_ci: tuple = (np.nan, np.nan)

    def __call__(self, B):
        B = np.asarray(B, dtype=float)
        return self.t_inf * B / (B + self.k)


def _power(B, y):
    b, log_a = np.polyfit(np.log(B), np.log(y), 1)
    return np.exp(log_a), b


def _saturation(B, y):
    def residual(p):
        return np.log(np.exp(p[0]) * B / (B + np.exp(p[1]))) - np.log(y)

    start = np.log([2 * y.max(), np.median(B)])
    fit = least_squares(residual, start)
    return float(np.exp(fit.x[0])), float(np.exp(fit.x[1]))


def fit_power_law(B, y, replicates=None, confidence: float = 0.9) -> PowerLaw:
    """Fit y = a·B^b; ``replicates`` (n_boot, len(B)) gives bootstrap intervals."""
    B, y = _check(B, y)
    a, b = _power(B, y)
    if replicates is None:
        return PowerLaw(a, b)
    _, replicates = _check(B, np.asarray(replicates))
    samples = np.array([_power(B, r) for r in replicates])
    a_ci, b_ci = _interval(samples, confidence)
    return PowerLaw(a, b, tuple(a_ci), tuple(b_ci))


def fit_saturation(B, y, replicates=None, confidence: float = 0.9) -> Saturation:
    """Fit y = T∞·B/(B + K); ``replicates`` (n_boot, len(B)) gives bootstrap intervals."""
    B, y = _check(B, y)
    t_inf, k = _saturation(B, y)
    if replicates is None:
        return Saturation(t_inf, k)
    _, replicates = _check(B, np.asarray(replicates))
    samples = np.array([_saturation(B, r) for r in replicates])
    t_ci, k_ci = _interval(samples, confidence)
    return Saturation(t_inf, k, tuple(t_ci), tuple(k_ci))
