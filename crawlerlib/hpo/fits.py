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

from .. import _validate, stats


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
    from scipy.optimize import least_squares  # imported on first fit: it costs 0.2 s

    fit = least_squares(residual, start)
    return float(np.exp(fit.x[0])), float(np.exp(fit.x[1]))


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
