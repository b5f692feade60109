"""Learning agents. Every agent trains a population of seeds in one call.

* :func:`q_learning`: tabular Q-learning with ε-greedy, Boltzmann, count-bonus or UCB1
  exploration (:mod:`.exploration`) and any ε/α schedule (:mod:`.schedules`).
"""

from . import exploration, schedules
from .q_learning import TabularRuns, q_learning
from .schedules import Schedule

__all__ = ["Schedule", "TabularRuns", "exploration", "q_learning", "schedules"]
