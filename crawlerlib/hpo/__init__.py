"""Hyperparameter search for the learning agents: sweeps over configurations × seeds, finding the
optimum of a noisy sweep, scaling-law fits with bootstrap intervals, and an evolutionary band loop.
"""

from .evolution import BandTrajectory, evolve_band
from .fits import PowerLaw, Saturation, fit_power_law, fit_saturation
from .sweeps import Optimum, SweepResult, best_config, bootstrap_winners, sweep

__all__ = ["BandTrajectory", "Optimum", "PowerLaw", "Saturation", "SweepResult", "best_config", "bootstrap_winners", "evolve_band",
           "fit_power_law", "fit_saturation", "sweep"]
