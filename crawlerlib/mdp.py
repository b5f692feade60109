"""The discretised crawler as an exact MDP with table lookups.

``CrawlerMDP`` compiles the continuous physics of :mod:`crawlerlib.physics` into two tables:
``T[s, a]``, the next state, and ``R[s, a]``, the reward Δx. Every agent and planner in the
course reads these tables, so a learning step costs two array reads.

``CrawlerMDP(..., slip=p)`` is the slippery floor of appendix A1: with probability p the
commanded move is replaced by the next one in the cycle arm up → hand up → arm down → hand down
(:data:`crawlerlib.physics.SLIP_ACTION`). ``T`` and ``R`` stay the tables of the move carried
out, so each pair has two possible outcomes, given by :attr:`CrawlerMDP.successors`,
:attr:`CrawlerMDP.probabilities` and :attr:`CrawlerMDP.outcome_rewards`; ``slip=0`` is the
deterministic crawler of the acts.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _validate, physics


@dataclass(frozen=True, eq=False)
class CrawlerMDP:
    """The CS188 crawler on an ``n_arm × n_hand`` grid of joint angles.

    Parameters
    ----------
    n_arm, n_hand : int
        Number of arm and hand buckets (≥ 2 each). The study uses 36 × 52; CS188's own
        default is 9 × 13.
    slip : float in [0, 1)
        Probability that a move slips into the next move of the cycle (0: deterministic).

    Attributes
    ----------
    T : ndarray of int64, shape (n_states, 4)
        Next state for each (state, action). A move past the end of a range stays put.
    R : ndarray of float64, shape (n_states, 4)
        Reward (body displacement Δx) for each (state, action).
    start : int
        Start state index, bucket (n_arm // 2, n_hand // 2).
    n_states, n_actions : int
        ``n_arm * n_hand`` and 4.

    Notes
    -----
    States are numbered row by row: all the hand buckets ``j`` of arm bucket ``i`` = 0, then of ``i`` = 1,
    and so on (:meth:`encode`). Actions are 0 = arm up (i+1), 1 = arm down (i−1), 2 = hand up (j+1),
    3 = hand down (j−1).
    """

    n_arm: int = 36
    n_hand: int = 52
    slip: float = 0.0
    T: np.ndarray = field(init=False, repr=False)
    R: np.ndarray = field(init=False, repr=False)

    n_actions = 4

    def __post_init__(self):
        n_arm = _validate.integer("n_arm", self.n_arm, low=2, high=physics.MAX_BUCKETS)
        n_hand = _validate.integer("n_hand", self.n_hand, low=2, high=physics.MAX_BUCKETS)
        object.__setattr__(self, "slip", _validate.real("slip", self.slip, low=0.0, high=1.0, high_open=True))
        _validate.memory(n_arm * n_hand * 4 * 64.0, f"n_arm={n_arm} with n_hand={n_hand}")
        T, R = _compile_tables(n_arm, n_hand)
        T.flags.writeable = False
        R.flags.writeable = False
        object.__setattr__(self, "T", T)
        object.__setattr__(self, "R", R)

    @property
    def successors(self) -> np.ndarray:
        """(n_states, 4, 2): the next state if the move is carried out, and if it slips."""
        return np.stack([self.T, self.T[:, physics.SLIP_ACTION]], axis=2)

    @property
    def probabilities(self) -> np.ndarray:
        """(n_states, 4, 2): the probabilities of the two outcomes of :attr:`successors`, 1 − slip and slip."""
        return np.broadcast_to(np.array([1.0 - self.slip, self.slip]), self.T.shape + (2,)).copy()

    @property
    def outcome_rewards(self) -> np.ndarray:
        """(n_states, 4, 2): the reward of each outcome (the Δx of the move carried out)."""
        return np.stack([self.R, self.R[:, physics.SLIP_ACTION]], axis=2)

    @property
    def expected_rewards(self) -> np.ndarray:
        """(n_states, 4): the expected reward of each pair, (1 − slip)·R[s, a] + slip·R[s, slipped a]."""
        return (self.probabilities * self.outcome_rewards).sum(axis=2)

    @property
    def n_states(self) -> int:
        return self.n_arm * self.n_hand

    @property
    def start(self) -> int:
        return self.encode(self.n_arm // 2, self.n_hand // 2)

    @property
    def arm_angles(self) -> np.ndarray:
        """Arm angle θ of each arm bucket (radians)."""
        return physics.arm_angles(self.n_arm)

    @property
    def hand_angles(self) -> np.ndarray:
        """Hand angle φ of each hand bucket (radians)."""
        return physics.hand_angles(self.n_hand)

    def encode(self, i: int, j: int) -> int:
        """State index of arm bucket ``i`` and hand bucket ``j``."""
        i = _validate.integer("i", i, low=0, high=self.n_arm - 1)
        j = _validate.integer("j", j, low=0, high=self.n_hand - 1)
        return i * self.n_hand + j

    def decode(self, s) -> tuple:
        """(arm bucket, hand bucket) of state ``s``; works elementwise on integer arrays."""
        if np.ndim(s) == 0:
            s = _validate.state(s, self.n_states)
            return divmod(s, self.n_hand)
        s = np.asarray(s)
        if not np.issubdtype(s.dtype, np.integer) or s.min(initial=0) < 0 or s.max(initial=0) >= self.n_states:
            raise ValueError(f"s={s!r} is invalid: expected integer states in [0, {self.n_states - 1}]")
        return s // self.n_hand, s % self.n_hand

    def grid_positions(self) -> np.ndarray:
        """(n_states, 2): each state's arm and hand buckets scaled to [−1, 1], the input by which the
        networks of :mod:`crawlerlib.agents` (the DQN's ``features="angles"``, the world model) see a state."""
        i, j = self.decode(np.arange(self.n_states))
        return np.column_stack([2 * i / (self.n_arm - 1) - 1, 2 * j / (self.n_hand - 1) - 1])

    def angles(self, s) -> tuple:
        """(θ, φ) joint angles of state ``s``."""
        i, j = self.decode(s)
        return self.arm_angles[i], self.hand_angles[j]

    def step(self, s: int, a: int, rng=None) -> tuple[int, float]:
        """One transition: ``(next_state, reward)``, read from the tables.

        On a slippery floor pass a NumPy generator ``rng``: the move slips with probability ``slip``.
        """
        s = _validate.state(s, self.n_states)
        a = _validate.action(a, self.n_actions)
        if self.slip > 0:
            if rng is None:
                raise ValueError(f"rng=None is invalid: a crawler with slip={self.slip} needs a generator to step")
            if _validate.generator("rng", rng).random() < self.slip:
                a = int(physics.SLIP_ACTION[a])
        return int(self.T[s, a]), float(self.R[s, a])

    def simulate(self, s: int, a: int) -> tuple[int, float]:
        """One transition computed from the continuous physics, bypassing the tables.

        Used by the determinism probe to check the tables against the physics they came from.
        """
        s = _validate.state(s, self.n_states)
        a = _validate.action(a, self.n_actions)
        i, j = divmod(s, self.n_hand)
        di, dj = physics.ACTION_DELTAS[a]
        ni, nj = i + di, j + dj
        if not (0 <= ni < self.n_arm and 0 <= nj < self.n_hand):
            return s, 0.0
        th, ph = self.arm_angles, self.hand_angles
        return int(ni * self.n_hand + nj), float(physics.displacement(th[i], ph[j], th[ni], ph[nj]))

    def __repr__(self) -> str:
        slip = f", slip={self.slip:g}" if self.slip else ""
        return f"CrawlerMDP(n_arm={self.n_arm}, n_hand={self.n_hand}{slip})"


def _compile_tables(n_arm: int, n_hand: int) -> tuple[np.ndarray, np.ndarray]:
    theta, phi = physics.arm_angles(n_arm), physics.hand_angles(n_hand)
    i, j = np.meshgrid(np.arange(n_arm), np.arange(n_hand), indexing="ij")
    i, j = i.ravel(), j.ravel()  # row s holds the buckets of state s = i * n_hand + j
    T = np.empty((n_arm * n_hand, 4), dtype=np.int64)
    R = np.empty((n_arm * n_hand, 4), dtype=np.float64)
    for a, (di, dj) in enumerate(physics.ACTION_DELTAS):
        ni, nj = i + di, j + dj
        inside = (ni >= 0) & (ni < n_arm) & (nj >= 0) & (nj < n_hand)
        ni, nj = np.where(inside, ni, i), np.where(inside, nj, j)
        T[:, a] = ni * n_hand + nj
        R[:, a] = np.where(inside, physics.displacement(theta[i], phi[j], theta[ni], phi[nj]), 0.0)
    return T, R
