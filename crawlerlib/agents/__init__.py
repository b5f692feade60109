"""Learning agents. Every agent trains a population of seeds in one call and returns
:class:`Runs` (per-step rewards of every run, final tables, visit counts, the model).

* :func:`q_learning`: tabular Q-learning with ε-greedy, Boltzmann, count-bonus or UCB1
  exploration (:mod:`.exploration`) and any ε/α schedule (:mod:`.schedules`); module :mod:`.qlearning`;
* :func:`dyna_q`: Dyna-Q, and Dyna-Q+ with ``kappa > 0`` (:mod:`.dyna`);
* :func:`prioritized_sweeping` (:mod:`.prioritized`);
* :func:`r_max`: R-MAX (:mod:`.rmax`);
* :func:`dqn`: a deep Q-network, in NumPy (:mod:`.deep_q`) and as a jitted loop (:mod:`._dqn_kernel`);
* :func:`replay_q_learning`: tabular Q-learning with the DQN's replay buffer (:mod:`.replay`);
* :func:`reinforce` and :func:`ppo`: policy gradients with a linear softmax policy (:mod:`.policy_gradient`);
* :func:`model_based`: a learned MLP world model, used to plan or to imagine updates (:mod:`.world_model`).

Every agent has the one signature ``agent(mdp, budget, seeds, *, progress=False, **hyperparameters)``:
its hyperparameters are keyword only, declared once with their defaults and allowed values in its spec
(``q_learning.spec`` is :class:`~.qlearning.QLearning`; see :mod:`.spec`), and checked once per call.
:data:`REGISTRY` maps each name to its function: the command line, :func:`crawlerlib.hpo.sweep`
and the course's line-ups (:mod:`crawlerlib.experiments`) all look agents up there, and read the
hyperparameters from ``REGISTRY[name].spec``.

The MDP has one model, its outcome tables (:func:`crawlerlib.planning.stochastic.outcome_tables`, the
tables the planners read too): the tabular kernels sample each step's outcome from them with
:func:`sampled_outcome`, which draws nothing on a firm floor; the networks and policy gradients, which
need a firm floor, read its one outcome per pair as ``T`` and ``R``.
"""

from ..parallel import map_processes
from . import exploration, schedules, spec
from ._core import Runs, sampled_outcome
from .deep_q import dqn
from .dyna import dyna_q
from .policy_gradient import ppo, reinforce
from .prioritized import prioritized_sweeping
from .qlearning import q_learning
from .replay import replay_q_learning
from .rmax import learned_transitions, model_mismatches, optimistic_model, r_max
from .schedules import Schedule
from .world_model import model_based

#: every agent by name (the one list of them)
REGISTRY = {
    "q_learning": q_learning,
    "dyna_q": dyna_q,
    "prioritized_sweeping": prioritized_sweeping,
    "r_max": r_max,
    "dqn": dqn,
    "replay_q_learning": replay_q_learning,
    "reinforce": reinforce,
    "ppo": ppo,
    "model_based": model_based,
}


def get(agent):
    """The agent function called ``agent`` (a key of :data:`REGISTRY`)."""
    if not isinstance(agent, str) or agent not in REGISTRY:
        raise ValueError(f"agent={agent!r} is invalid: expected one of {sorted(REGISTRY)}")
    return REGISTRY[agent]


__all__ = [
    "REGISTRY",
    "Schedule",
    "Runs",
    "dqn",
    "dyna_q",
    "exploration",
    "get",
    "learned_transitions",
    "map_processes",
    "model_based",
    "model_mismatches",
    "optimistic_model",
    "ppo",
    "prioritized_sweeping",
    "q_learning",
    "replay_q_learning",
    "r_max",
    "reinforce",
    "sampled_outcome",
    "schedules",
    "spec",
]
