"""Planning on a known (or learned) deterministic model: the ground truth of the course.

* :func:`value_iteration` and :func:`greedy_policy` solve the discounted problem;
* :func:`max_mean_cycle` (Karp 1978) gives the undiscounted ceiling v*, the best long-run
  reward per step any policy can reach;
* :func:`limit_cycle` and :func:`rollout` say what a fixed policy actually does;
* :func:`determinism_probe` and :func:`empirical_model` rebuild the tables from experience;
* :mod:`.stochastic` plans in expectation when moves can slip (appendix A1):
  :func:`expected_value_iteration`, :func:`policy_values_exact` and :func:`average_reward`.
"""

from . import stochastic
from .cycles import LimitCycle, limit_cycle, rollout, steps_to_distance
from .karp import max_mean_cycle
from .model import DeterminismReport, EmpiricalModel, determinism_probe, empirical_model, random_walk
from .stochastic import average_reward, expected_value_iteration, policy_values_exact
from .value_iteration import ValueIterationResult, greedy_policy, policy_values, value_iteration

__all__ = [
    "DeterminismReport",
    "EmpiricalModel",
    "LimitCycle",
    "average_reward",
    "ValueIterationResult",
    "determinism_probe",
    "empirical_model",
    "expected_value_iteration",
    "greedy_policy",
    "limit_cycle",
    "max_mean_cycle",
    "policy_values",
    "policy_values_exact",
    "random_walk",
    "rollout",
    "steps_to_distance",
    "stochastic",
    "value_iteration",
]
