"""What a fixed policy does: its rollout, and the cycle it settles into."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._numba import jit
from ..tables import policy_array, start_state
from .stochastic import deterministic_tables


@dataclass(frozen=True)
class LimitCycle:
    """The cycle a deterministic policy falls into from a start state.

    Attributes
    ----------
    states, actions : ndarray of int64
        The cycle's states and the actions taken in them, in order (``len`` = cycle length).
    rewards : ndarray
        Reward of each step round the cycle.
    mean_reward : float
        Exact long-run velocity of the policy: the cycle's mean reward.
    transient : ndarray of int64
        States visited before the cycle is first entered.
    """

    states: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    mean_reward: float
    transient: np.ndarray

    def __len__(self) -> int:
        return len(self.states)


def limit_cycle(mdp, policy, start=None) -> LimitCycle:
    """Follow ``policy`` from ``start`` (default ``mdp.start``) until a state repeats.

    Exact, because the model is deterministic: the policy's long-run velocity is the mean
    reward of the cycle found.
    """
    T, R = deterministic_tables(mdp, "limit_cycle")
    policy = policy_array(policy, *T.shape)
    s = start_state(mdp, start)
    first_seen = {}
    path = []
    while s not in first_seen:
        first_seen[s] = len(path)
        path.append(s)
        s = int(T[s, policy[s]])
    entry = first_seen[s]
    states = np.array(path[entry:], dtype=np.int64)
    actions = policy[states]
    rewards = R[states, actions]
    return LimitCycle(states, actions, rewards, float(rewards.mean()), np.array(path[:entry], dtype=np.int64))


@jit
def _rollout(T, R, policy, start, rewards):
    """Fill ``rewards`` with the steps of ``policy`` from ``start``; returns the state reached."""
    s = start
    for t in range(rewards.shape[0]):
        a = policy[s]
        rewards[t] = R[s, a]
        s = T[s, a]
    return s


#: steps of a rollout per compiled call (a few milliseconds), so that Ctrl-C is seen between calls
ROLLOUT_CHUNK = 2**22


def rollout(mdp, policy, steps: int = 2000, start=None) -> np.ndarray:
    """Per-step rewards of ``steps`` steps of ``policy`` from ``start`` (default ``mdp.start``)."""
    T, R = deterministic_tables(mdp, "rollout")
    policy = policy_array(policy, *T.shape)
    steps = _validate.positive_int("steps", steps)
    _validate.memory(steps * 8.0, f"steps={steps}")
    s, rewards = start_state(mdp, start), np.empty(steps)
    for lo in range(0, steps, ROLLOUT_CHUNK):
        s = _rollout(T, R, policy, s, rewards[lo:lo + ROLLOUT_CHUNK])
    return rewards


def steps_to_distance(rewards, distance: float):
    """Number of steps until the cumulative reward (the body's x) first reaches ``distance``.

    ``rewards`` may be one trace (returns an int or None) or (n_runs, B) (returns a list).
    """
    distance = _validate.real("distance", distance, low=0.0, low_open=True)
    r = _validate.float_array("rewards", rewards, ndim=(1, 2), min_size=1)
    if r.shape[-1] == 0:
        raise ValueError(f"rewards of shape {r.shape} is invalid: expected (B,) or (n_runs, B) with B >= 1")
    x = np.cumsum(np.atleast_2d(r), axis=1)
    reached = x >= distance
    out = [int(np.argmax(row)) + 1 if row.any() else None for row in reached]
    return out[0] if r.ndim == 1 else out
