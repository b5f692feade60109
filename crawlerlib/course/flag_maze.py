"""Appendix A1's worked example: the source's flag maze on a slippery floor, and its episodic Q-learner.

The source describes a 4 × 5 grid with obstacles, three flags, a start and a goal; moves are up, right,
down, left; with probability ``slip`` a move slips to the next one clockwise (up → right); a move into an
obstacle or the border bounces back. It gives neither the layout nor the rewards, so :data:`LAYOUT` and
the rewards are the course's design: +1 for each flag the first time it is reached, +10 on reaching the
goal, which ends the episode. A state is a (cell, flags collected) pair, plus one absorbing end state.

The appendix's page writes the Q-learner in plain Python, as it reads in a textbook, and checks that
:func:`q_learning_episodes` (the same steps, jitted) gives the same returns bit for bit; the build
(:mod:`crawlerlib.course.evidence.a1`) uses the jitted one to train thousands of seeds.
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from .._numba import jit
from ..agents import sampled_outcome
from ..parallel import run_all
from ..rng import randint, seed_states, uniform

#: the course's layout: S start, G goal, F flag, # obstacle
LAYOUT = ("S..#F",
          ".#F..",
          "....#",
          "F#..G")
#: up, right, down, left, as (row, column) steps; a slip takes the next one
MOVES = ((-1, 0), (0, 1), (1, 0), (0, -1))
ROWS, COLUMNS = len(LAYOUT), len(LAYOUT[0])
CELLS = [(r, c) for r in range(ROWS) for c in range(COLUMNS)]
FLAGS = [(r, c) for r, c in CELLS if LAYOUT[r][c] == "F"]
START_CELL = next((r, c) for r, c in CELLS if LAYOUT[r][c] == "S")
GOAL_CELL = next((r, c) for r, c in CELLS if LAYOUT[r][c] == "G")
#: (cell, flags collected) states, and one absorbing state after the goal
N_STATES = len(CELLS) * 2 ** len(FLAGS) + 1
END = N_STATES - 1
#: an episode's longest run of steps
MAX_STEPS = 200
#: the appendix's experiment: a small and a large ε, a small and a large α (name: (α, ε)); episodes of
#: training, the discount, and the last episodes whose spread measures how much an episode still swings
SETTINGS = {"ε 0.05, α 0.1": (0.1, 0.05), "ε 0.5, α 0.1": (0.1, 0.5), "ε 0.05, α 0.6": (0.6, 0.05)}
EPISODES, GAMMA, LAST = 1_500, 0.99, 300


def state_index(cell, got: int) -> int:
    """The state of standing in ``cell`` having collected the flags of bit mask ``got``."""
    return (cell[0] * COLUMNS + cell[1]) * 2 ** len(FLAGS) + got


def move(cell, got: int, action: int):
    """(next cell, flags collected after, reward) of moving ``action`` from ``cell`` having collected ``got``."""
    r, c = cell[0] + MOVES[action][0], cell[1] + MOVES[action][1]
    if not (0 <= r < ROWS and 0 <= c < COLUMNS) or LAYOUT[r][c] == "#":
        r, c = cell  # bounce back
    reward = 0.0
    if (r, c) in FLAGS and not got >> FLAGS.index((r, c)) & 1:
        got, reward = got | 1 << FLAGS.index((r, c)), 1.0
    if (r, c) == GOAL_CELL:
        reward += 10.0
    return (r, c), got, reward


class FlagMaze:
    """The maze as outcome tables (:func:`crawlerlib.planning.stochastic.outcome_tables`): two outcomes per
    pair, the move or its clockwise slip, of probabilities 1 − ``slip`` and ``slip``."""

    def __init__(self, slip: float = 0.1):
        slip = _validate.real("slip", slip, low=0.0, high=1.0, high_open=True)
        self.successors = np.full((N_STATES, 4, 2), END)
        self.outcome_rewards = np.zeros((N_STATES, 4, 2))
        self.probabilities = np.broadcast_to([1 - slip, slip], (N_STATES, 4, 2)).copy()
        for cell in CELLS:
            if cell == GOAL_CELL or LAYOUT[cell[0]][cell[1]] == "#":
                continue  # the goal and the walls lead to the end state, paying nothing
            for got in range(2 ** len(FLAGS)):
                s = state_index(cell, got)
                for a in range(4):
                    for k, made in enumerate((a, (a + 1) % 4)):
                        next_cell, next_got, reward = move(cell, got, made)
                        self.successors[s, a, k] = END if next_cell == GOAL_CELL else state_index(next_cell, next_got)
                        self.outcome_rewards[s, a, k] = reward
        self.T, self.R = self.successors[:, :, 0], self.outcome_rewards[:, :, 0]
        self.start = state_index(START_CELL, 0)
        self.flag_count = np.array([bin(i % 2 ** len(FLAGS)).count("1") for i in range(N_STATES)])

    @property
    def world(self) -> tuple:
        """The ``world`` argument of :func:`q_learning_episodes`: the outcome tables, the start, the end state."""
        return self.successors, self.probabilities, self.outcome_rewards, self.start, END


@jit
def q_learning_episodes(world, settings, rng):
    """Episodic ε-greedy Q-learning with random ties on a maze's outcome tables; ``(returns, lengths)`` of
    every episode (the appendix's plain-Python learner, jitted: the same draws in the same order).

    * ``world`` = (successors, probabilities, rewards, start, end): a :class:`FlagMaze`'s outcome tables, its
      start state and its absorbing end state;
    * ``settings`` = (episodes, alpha, epsilon, gamma);  ``rng``: a generator row of ``crawlerlib.rng.seed_states``.

    An episode ends at ``end`` or after :data:`MAX_STEPS` steps; the tie among the best moves is the j-th of
    them, j drawn uniformly, found by a loop instead of an array of them.
    """
    successors, probabilities, outcome_rewards, start, end = world
    n_episodes, alpha, epsilon, gamma = settings
    Q, returns, lengths = np.zeros((successors.shape[0], 4)), np.zeros(n_episodes), np.zeros(n_episodes)
    for e in range(n_episodes):
        s, total, steps = start, 0.0, 0
        while s != end and steps < MAX_STEPS:
            if uniform(rng) < epsilon:
                a = randint(rng, 4)
            else:
                top, ties = Q[s].max(), 0
                for b in range(4):
                    ties += Q[s, b] == top
                j, a = randint(rng, ties), 0
                while Q[s, a] != top or j > 0:
                    j -= Q[s, a] == top
                    a += 1
            k = sampled_outcome(probabilities, s, a, rng)
            s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
            td_error = r + (0.0 if s_next == end else gamma * Q[s_next].max()) - Q[s, a]
            Q[s, a] += alpha * td_error
            s, total, steps = s_next, total + r, steps + 1
        returns[e], lengths[e] = total, steps
    return returns, lengths


def late_spreads(maze: FlagMaze, seeds, *, alpha: float, epsilon: float, episodes: int = EPISODES,
                 gamma: float = GAMMA, last: int = LAST) -> tuple[np.ndarray, np.ndarray]:
    """Per seed, the standard deviation over the last ``last`` episodes of the return and of the number of
    steps: how much an episode still swings at the end of training (the source's two measures).

    Checked before any run starts: ``maze`` a :class:`FlagMaze`, ``seeds`` distinct non-negative integers,
    α in (0, 1], ε in [0, 1], γ in [0, 1), 1 ≤ ``last`` ≤ ``episodes`` ≤ 10⁶.
    """
    if not isinstance(maze, FlagMaze):
        raise ValueError(f"maze={maze!r} is invalid: expected a FlagMaze")
    seeds = _validate.seeds(seeds)
    alpha = _validate.real("alpha", alpha, low=0.0, high=1.0, low_open=True)
    epsilon = _validate.real("epsilon", epsilon, low=0.0, high=1.0)
    gamma = _validate.real("gamma", gamma, low=0.0, high=1.0, high_open=True)
    episodes = _validate.integer("episodes", episodes, low=1, high=10**6)
    last = _validate.integer("last", last, low=1, high=episodes)
    world = maze.world
    settings = (episodes, alpha, epsilon, gamma)
    rngs = seed_states(seeds)
    returns_spread, steps_spread = np.empty(len(rngs)), np.empty(len(rngs))

    def one(i):  # a seed's run is a few milliseconds: the threads share the seeds, the numbers do not depend on it
        returns, lengths = q_learning_episodes(world, settings, rngs[i])
        returns_spread[i], steps_spread[i] = returns[-last:].std(), lengths[-last:].std()

    run_all(one, len(rngs))
    return returns_spread, steps_spread
