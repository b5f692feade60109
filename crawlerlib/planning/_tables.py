"""Accept either an MDP object or a bare (T, R) pair, and check the tables' shapes."""

from __future__ import annotations

import numpy as np


def tables(mdp) -> tuple[np.ndarray, np.ndarray]:
    """Return contiguous ``(T, R)`` of an object with ``.T`` and ``.R`` (CrawlerMDP, EmpiricalModel)."""
    try:
        T, R = mdp.T, mdp.R
    except AttributeError:
        raise ValueError(f"mdp={mdp!r} is invalid: expected an object with T and R tables (e.g. CrawlerMDP)") from None
    T = np.ascontiguousarray(T, dtype=np.int64)
    R = np.ascontiguousarray(R, dtype=np.float64)
    if T.ndim != 2 or T.shape != R.shape or T.shape[0] < 1:
        raise ValueError(f"mdp tables are invalid: T {T.shape} and R {R.shape} must both be (n_states, n_actions)")
    if T.min() < 0 or T.max() >= T.shape[0]:
        raise ValueError(f"mdp.T is invalid: next states must lie in [0, {T.shape[0] - 1}]")
    return T, R


def start_state(mdp, start) -> int:
    from .. import _validate

    n_states = np.shape(mdp.R)[0]
    if start is None:
        start = getattr(mdp, "start", None)
        if start is None:
            raise ValueError("start=None is invalid: this model has no start state, pass start=")
    return _validate.state(start, n_states, "start")


def policy_array(policy, n_states: int, n_actions: int) -> np.ndarray:
    p = np.asarray(policy)
    if p.shape != (n_states,) or not np.issubdtype(p.dtype, np.integer):
        raise ValueError(f"policy of shape {p.shape} is invalid: expected {n_states} integer actions")
    if p.min() < 0 or p.max() >= n_actions:
        raise ValueError(f"policy is invalid: actions must lie in [0, {n_actions - 1}]")
    return p.astype(np.int64)
