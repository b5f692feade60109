"""Learning agents. Every agent trains a population of seeds in one call and returns
:class:`TabularRuns` (per-step rewards of every run, final tables, visit counts, the model).

* :func:`q_learning`: tabular Q-learning with ε-greedy, Boltzmann, count-bonus or UCB1
  exploration (:mod:`.exploration`) and any ε/α schedule (:mod:`.schedules`);
* :func:`dyna_q`: Dyna-Q, and Dyna-Q+ with ``kappa > 0`` (:mod:`.dyna`);
* :func:`prioritized_sweeping` (:mod:`.prioritized`);
* :func:`r_max`: R-MAX (:mod:`.r_max`);
* :func:`dqn`: a deep Q-network in NumPy (:mod:`.dqn`).
"""

from . import exploration, schedules
from .dqn import dqn
from .dyna import dyna_q
from .prioritized import prioritized_sweeping
from .q_learning import TabularRuns, q_learning
from .r_max import learned_transitions, model_mismatches, optimistic_model, r_max
from .schedules import Schedule

__all__ = [
    "Schedule",
    "TabularRuns",
    "dqn",
    "dyna_q",
    "exploration",
    "learned_transitions",
    "model_mismatches",
    "optimistic_model",
    "prioritized_sweeping",
    "q_learning",
    "r_max",
    "schedules",
]
