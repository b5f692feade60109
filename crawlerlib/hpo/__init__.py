"""Hyperparameter search for the learning agents: sweeps over configurations × seeds, finding the
optimum of a noisy sweep, scaling-law fits with bootstrap intervals, and an evolutionary band loop.
"""

from .bayesopt import BayesOptResult, GaussianProcess, bayes_opt, expected_improvement, latin_hypercube
from .evolution import BandTrajectory, evolve_band
from .fits import PowerLaw, Saturation, fit_power_law, fit_saturation
from .pbt import PBTResult, exploit_explore, pbt, pbt_runs
from .sweeps import Optimum, SweepResult, best_config, bootstrap_winners, sweep

__all__ = [
    "BandTrajectory", "BayesOptResult", "GaussianProcess", "Optimum", "PBTResult", "PowerLaw", "Saturation", "SweepResult",
    "bayes_opt", "best_config", "bootstrap_winners", "evolve_band", "expected_improvement", "fit_power_law",
    "exploit_explore", "fit_saturation", "latin_hypercube", "pbt", "pbt_runs", "sweep",
]
