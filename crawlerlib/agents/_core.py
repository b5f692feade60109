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
from ..rng import randint, seed_states, uniform
from ..tables import start_state, tables
from .schedules import Schedule, linear, make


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
def carried_out(a, slip, slip_action, rng):
    """The move the robot actually makes: the commanded ``a``, or with probability ``slip`` the
    next move of the cycle (``slip_action[a]``). No random number is drawn on a firm floor, so a
    run with ``slip = 0`` is exactly the deterministic run."""
    if slip > 0.0 and uniform(rng) < slip:
        return slip_action[a]
    return a


def floor(mdp, n_actions: int) -> tuple[float, np.ndarray]:
    """``(slip, slip_action)`` of ``mdp``: its probability of slipping (0 unless it has ``slip``)."""
    from ..physics import SLIP_ACTION

    slip = getattr(mdp, "slip", 0.0)
    slip = _validate.real("mdp.slip", slip, low=0.0, high=1.0, high_open=True)
    if slip > 0 and n_actions != len(SLIP_ACTION):
        raise ValueError(f"mdp.slip={slip} is invalid for {n_actions} actions: the slip cycle needs the crawler's 4")
    return slip, (SLIP_ACTION.copy() if slip > 0 else np.arange(n_actions, dtype=np.int64))


def firm_floor_only(mdp, agent: str) -> None:
    """Refuse a slippery MDP in an agent whose model assumes one outcome per pair."""
    if getattr(mdp, "slip", 0.0):
        raise ValueError(f"mdp.slip={mdp.slip} is invalid for {agent}: its model stores one outcome per pair, "
                         "so it needs a deterministic MDP (use q_learning, dyna_q or r_max with m > 1)")


@dataclass(frozen=True)
class TabularRuns:
    """A population of training runs.

    Attributes
    ----------
    rewards : ndarray (n_runs, budget)
        Reward of every step of every run.
    Q : ndarray (n_runs, n_states, n_actions)
        Final Q-tables.
    visits : ndarray of int64 (n_runs, n_states, n_actions)
        How often each run tried each pair.
    seeds : ndarray of int64
        The seed of each run, in order.
    values : ndarray (n_runs, n_snapshots, n_states)
        Snapshots of max_a Q(s, a) every ``config['record_every']`` steps (empty unless asked).
    config : dict
        The hyperparameters of the call.
    model : dict
        For model-based agents, the learned model of each run (see the agent's docstring).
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


@dataclass
class Population:
    """What every tabular agent sets up: checked tables and arguments, and one row per run of the
    Q-table, visit counts, reward trace and random generator."""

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
    slip: float = 0.0
    slip_action: np.ndarray = None

    @classmethod
    def create(cls, mdp, budget, seeds, alpha, gamma, extra_bytes_per_step: int = 0) -> Population:
        T, R = tables(mdp)
        start = start_state(mdp, None)
        budget = _validate.positive_int("budget", budget)
        seeds = _validate.seeds(seeds)
        alpha_s = make(alpha, "alpha", low=0.0, high=1.0, low_open=True).check_range("alpha", 0.0, 1.0, low_open=True)
        gamma = _validate.gamma(gamma)
        n = len(seeds)
        check_memory(n * (budget * (8 + extra_bytes_per_step) + T.size * 24), f"budget={budget} with {n} seeds")
        shape = (n,) + T.shape
        slip, slip_action = floor(mdp, T.shape[1])
        return cls(T, R, start, budget, seeds, alpha_s, gamma, np.zeros(shape), np.zeros(shape, dtype=np.int64),
                   np.empty((n, budget)), seed_states(seeds), new_stop_flag(), slip, slip_action)

    @property
    def n_runs(self) -> int:
        return len(self.seeds)

    def empty_model(self):
        """A learned model per run: every pair a self-loop with reward 0 until it is tried."""
        n_states, n_actions = self.T.shape
        model_next = np.repeat(np.arange(n_states)[None, :, None], n_actions, axis=2).repeat(self.n_runs, axis=0)
        return model_next, np.zeros((self.n_runs, n_states, n_actions))

    def result(self, config: dict, model: dict | None = None, values: np.ndarray | None = None) -> TabularRuns:
        """The :class:`TabularRuns` of this population, once its runs have trained."""
        if values is None:
            values = np.zeros((self.n_runs, 0, self.T.shape[0]))
        return TabularRuns(self.rewards, self.Q, self.N, self.seeds, values, config, model or {})


def exploration_schedule(budget: int, hp) -> Schedule:
    """The ε schedule of an ε-greedy agent's checked hyperparameters ``hp``: ``hp.epsilon`` if given, else
    linear ε_start → ε_end over ``eps_decay`` steps (default 60 % of the budget)."""
    if hp.epsilon is not None:
        return hp.epsilon
    return linear(hp.eps_start, hp.eps_end, int(round(0.6 * budget)) if hp.eps_decay is None else hp.eps_decay)
