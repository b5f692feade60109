"""Planning on a known (or learned) deterministic model: the ground truth of the course.

* :func:`value_iteration` and :func:`greedy_policy` solve the discounted problem;
* :func:`max_mean_cycle` (Karp 1978) gives the undiscounted ceiling v*, the best long-run
  reward per step any policy can reach;
* :func:`limit_cycle` and :func:`rollout` say what a fixed policy actually does;
* :func:`determinism_probe` and :func:`empirical_model` rebuild the tables from experience.
"""

from .cycles import LimitCycle, limit_cycle, rollout, steps_to_distance
from .karp import max_mean_cycle
from .model import DeterminismReport, EmpiricalModel, determinism_probe, empirical_model, random_walk
from .value_iteration import ValueIterationResult, greedy_policy, policy_values, value_iteration

__all__ = [
    "DeterminismReport",
    "EmpiricalModel",
    "LimitCycle",
    "ValueIterationResult",
    "determinism_probe",
    "empirical_model",
    "greedy_policy",
    "limit_cycle",
    "max_mean_cycle",
    "policy_values",
    "random_walk",
    "rollout",
    "steps_to_distance",
    "value_iteration",
]
