"""What every tabular agent shares: the population of runs it trains, the result it returns, the
ε schedule, and the small pieces of every learning loop (max of a row, the greedy action with
random ties, the ε-greedy coin).

The loop helpers are inlined into each agent's kernel at numba's IR level
(``inline="always"``), so writing them once costs nothing in speed: the benchmark's
crawlerlib / C ratio is the same as with the lines written out in each loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate
from .._numba import jit_inline
from ..parallel import new_stop_flag
from ..planning.stochastic import is_stochastic, sampled_outcomes
from ..rng import randint, seed_states, uniform
from ..tables import start_state, tables
from .schedules import Schedule, linear


@jit_inline
def row_max(Q, s):
    """max_a Q[s, a]."""
    best = Q[s, 0]
    for a in range(1, Q.shape[1]):
        if Q[s, a] > best:
            best = Q[s, a]
    return best


@jit_inline
def greedy_action(Q, s, rng):
    """argmax_a Q[s, a] with ties broken uniformly at random (reservoir sampling).

    The one tie rule of every agent: R-MAX and UCB1 call it on a one-row table of their scores.
    """
    best_action, best, ties = 0, Q[s, 0], 1
    for a in range(1, Q.shape[1]):
        v = Q[s, a]
        if v > best:
            best_action, best, ties = a, v, 1
        elif v == best:
            ties += 1
            if randint(rng, ties) == 0:
                best_action = a
    return best_action


@jit_inline
def explores(rng, epsilon):
    """The ε-greedy coin: True, with probability ε, when the agent should take a random action.

    Every ε-greedy kernel chooses its action in one line with the two helpers::

        a = randint(rng, n_actions) if explores(rng, eps) else greedy_action(Q, s, rng)

    (A single helper taking the table and returning the action would be tidier, but numba
    inlines a helper that passes the table on to another inlined helper into a loop that runs
    at half the speed: measured, 37 against 81 M steps/s.)
    """
    return uniform(rng) < epsilon


@jit_inline
def sampled_outcome(probabilities, s, a, rng):
    """Which outcome k of the pair (s, a) happens, by the probabilities of the MDP's outcome tables
    (:func:`crawlerlib.planning.stochastic.outcome_tables`): 0, with no random number drawn, when a pair has
    one outcome (K = 1, a firm floor, so a deterministic run is the run without the tables' dice); else one
    uniform u, found among the probabilities summed from the last outcome down. On a slippery crawler
    (outcome 1, of probability ``slip``, is the slip) the move slips exactly when u < slip."""
    n_outcomes = probabilities.shape[2]
    if n_outcomes == 1:
        return 0
    u = uniform(rng)
    below = 0.0
    for k in range(n_outcomes - 1, 0, -1):
        below += probabilities[s, a, k]
        if u < below:
            return k
    return 0


def firm_floor_only(mdp, agent: str) -> None:
    """Refuse a stochastic MDP in an agent whose model assumes one outcome per pair."""
    if is_stochastic(mdp):
        what = f"mdp.slip={mdp.slip}" if getattr(mdp, "slip", 0.0) else "mdp (its outcome tables)"
        raise ValueError(f"{what} is invalid for {agent}: its moves can slip (more than one outcome per pair), "
                         "and its model stores one outcome per pair, so it needs a deterministic MDP "
                         "(use q_learning, dyna_q or r_max with m > 1)")


@dataclass(frozen=True)
class Runs:
    """A population of training runs, as every agent of :data:`crawlerlib.agents.REGISTRY` returns it.

    Attributes
    ----------
    rewards : ndarray (n_runs, budget)
        Reward of every step of every run.
    Q : ndarray (n_runs, n_states, n_actions)
        The final state-action table whose argmax is the learned greedy policy: Q-values for the
        value-based agents (for DQN, its network's output on every state), the policy's logits for
        REINFORCE and PPO.
    visits : ndarray of int64 (n_runs, n_states, n_actions)
        How often each run tried each pair (zeros for the agents that do not count: DQN, REINFORCE, PPO).
    seeds : ndarray of int64
        The seed of each run, in order.
    values : ndarray (n_runs, n_snapshots, n_states)
        Snapshots of max_a Q(s, a) every ``config['record_every']`` steps (empty unless asked).
    config : dict
        The hyperparameters of the call.
    model : dict
        For model-based agents, the learned model of each run; for the world-model agent, its training
        history (see each agent's docstring).
    """

    rewards: np.ndarray
    Q: np.ndarray
    visits: np.ndarray
    seeds: np.ndarray
    values: np.ndarray
    config: dict = field(default_factory=dict)
    model: dict = field(default_factory=dict)

    @property
    def policies(self) -> np.ndarray:
        """Greedy policy of each final Q-table (lowest action index on ties), (n_runs, n_states)."""
        return np.argmax(self.Q, axis=2)


check_memory = _validate.memory


@dataclass(frozen=True)
class Environment:
    """An MDP as the learners read it: its checked tables (``T`` is None and ``R`` the expected rewards for a
    learner that reads only the outcome tables, R-MAX), its start state, and its ``outcomes``, the one stochastic model
    (``(successors, probabilities, rewards)``, each (n_states, n_actions, K), as
    :func:`crawlerlib.planning.stochastic.sampled_outcomes` gives them: K = 1 on a firm floor) from which the
    tabular kernels sample their steps with :func:`sampled_outcome`. ``slip`` is the floor's slip probability, recorded
    in the runs' configs."""

    T: np.ndarray | None
    R: np.ndarray
    start: int
    outcomes: tuple
    slip: float

    @classmethod
    def of(cls, mdp, *, firm_floor: str | None = None, read_tables: bool = True) -> Environment:
        """``mdp`` checked; ``firm_floor`` names the learner that refuses a stochastic one (its model keeps one
        outcome per pair), ``read_tables=False`` leaves ``T`` out for a learner that reads only the outcomes."""
        if firm_floor is not None:
            firm_floor_only(mdp, firm_floor)
        outcomes = sampled_outcomes(mdp)
        successors, probabilities, rewards = outcomes
        T, R = tables(mdp) if read_tables else (None, (probabilities * rewards).sum(axis=2))  # (expected rewards)
        return cls(T, R, start_state(mdp, None), outcomes, float(getattr(mdp, "slip", 0.0)))


@dataclass(frozen=True)
class Setup(Environment):
    """What every agent prepares from its call before it allocates (:func:`prepare`): the :class:`Environment`,
    the checked ``budget`` and ``seeds``, and the ``stop`` flag its runs poll (Ctrl-C)."""

    budget: int = 1
    seeds: np.ndarray = None
    stop: np.ndarray = None

    @property
    def n_runs(self) -> int:
        return len(self.seeds)

    def check_memory(self, bytes_per_run: float, what: str | None = None, shared: float = 0.0) -> None:
        """Refuse, before allocating, ``n_runs × bytes_per_run + shared`` bytes that would not fit;
        ``what`` names the arguments to blame (by default the budget and the seeds)."""
        check_memory(self.n_runs * bytes_per_run + shared, what or f"budget={self.budget} with {self.n_runs} seeds")


def prepare(mdp, budget: int, seeds, *, firm_floor: str | None = None, read_tables: bool = True) -> Setup:
    """The one preparation step of every agent: ``mdp`` read as an :class:`Environment`, ``budget``
    and ``seeds`` checked, a fresh stop flag."""
    environment = Environment.of(mdp, firm_floor=firm_floor, read_tables=read_tables)
    return Setup(**vars(environment), budget=_validate.positive_int("budget", budget), seeds=_validate.seeds(seeds),
                 stop=new_stop_flag())


@dataclass
class Population:
    """What every tabular agent sets up: its :class:`Setup` (``outcomes``: the world its kernels step in,
    see :class:`Environment`), and one row per run of the Q-table, visit
    counts, reward trace and random generator."""

    T: np.ndarray
    R: np.ndarray
    start: int
    budget: int
    seeds: np.ndarray
    alpha: Schedule
    gamma: float
    Q: np.ndarray
    N: np.ndarray
    rewards: np.ndarray
    rng: np.ndarray
    stop: np.ndarray
    outcomes: tuple
    slip: float = 0.0

    @classmethod
    def create(cls, setup: Setup, hp, extra_bytes_per_step: int = 0) -> Population:
        """The population of ``setup``'s runs, learning with the checked ``hp.alpha`` and ``hp.gamma``."""
        T, n = setup.T, setup.n_runs
        setup.check_memory(setup.budget * (8 + extra_bytes_per_step) + T.size * 24)
        shape = (n,) + T.shape
        return cls(T, setup.R, setup.start, setup.budget, setup.seeds, hp.alpha, hp.gamma, np.zeros(shape),
                   np.zeros(shape, dtype=np.int64), np.empty((n, setup.budget)), seed_states(setup.seeds), setup.stop,
                   setup.outcomes, setup.slip)

    @property
    def n_runs(self) -> int:
        return len(self.seeds)

    def empty_model(self):
        """A learned model per run: every pair a self-loop with reward 0 until it is tried."""
        n_states, n_actions = self.T.shape
        model_next = np.repeat(np.arange(n_states)[None, :, None], n_actions, axis=2).repeat(self.n_runs, axis=0)
        return model_next, np.zeros((self.n_runs, n_states, n_actions))

    def result(self, config: dict, model: dict | None = None, values: np.ndarray | None = None) -> Runs:
        """The :class:`Runs` of this population, once its runs have trained."""
        if values is None:
            values = np.zeros((self.n_runs, 0, self.T.shape[0]))
        return Runs(self.rewards, self.Q, self.N, self.seeds, values, config, model or {})


def exploration_schedule(budget: int, hp) -> Schedule:
    """The ε schedule of an ε-greedy agent's checked hyperparameters ``hp``: ``hp.epsilon`` if given, else
    linear ε_start → ε_end over ``eps_decay`` steps (default 60 % of the budget)."""
    if hp.epsilon is not None:
        return hp.epsilon
    return linear(hp.eps_start, hp.eps_end, int(round(0.6 * budget)) if hp.eps_decay is None else hp.eps_decay)
