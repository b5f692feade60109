"""The tables every planner, agent and metric reads: an MDP's ``(T, R)`` checked and made contiguous,
its start state, a policy array."""

from __future__ import annotations

import numpy as np

from . import _validate


def tables(mdp) -> tuple[np.ndarray, np.ndarray]:
    """Return contiguous ``(T, R)`` of an object with ``.T`` and ``.R`` (CrawlerMDP, EmpiricalModel)."""
    try:
        T, R = mdp.T, mdp.R
    except AttributeError:
        raise ValueError(f"mdp={mdp!r} is invalid: expected an object with T and R tables (e.g. CrawlerMDP)") from None
    T, R = np.asarray(T), np.asarray(R)
    if not np.issubdtype(T.dtype, np.integer):  # bool is not an integer dtype: a boolean table is refused too
        raise ValueError(f"mdp.T of dtype {T.dtype} is invalid: expected integer next states")
    if not np.issubdtype(R.dtype, np.number) or np.issubdtype(R.dtype, np.complexfloating):
        raise ValueError(f"mdp.R of dtype {R.dtype} is invalid: expected real rewards")
    if T.ndim != 2 or T.shape != R.shape or T.shape[0] < 1 or T.shape[1] < 1:
        raise ValueError(f"mdp tables are invalid: T {T.shape} and R {R.shape} must both be (n_states, n_actions)")
    if T.min() < 0 or T.max() >= T.shape[0]:
        raise ValueError(f"mdp.T is invalid: next states must lie in [0, {T.shape[0] - 1}]")
    if not np.isfinite(R).all():
        raise ValueError("mdp.R is invalid: every reward must be a finite number")
    return np.ascontiguousarray(T, dtype=np.int64), np.ascontiguousarray(R, dtype=np.float64)


def start_state(mdp, start) -> int:
    """``start`` checked as a state of ``mdp``; ``None`` means the model's own ``mdp.start``."""
    n_states = np.shape(mdp.R)[0]
    if start is None:
        start = getattr(mdp, "start", None)
        if start is None:
            raise ValueError("start=None is invalid: this model has no start state, pass start=")
    return _validate.state(start, n_states, "start")


def policy_array(policy, n_states: int, n_actions: int) -> np.ndarray:
    """``policy`` checked as one action in ``0 … n_actions − 1`` for each of ``n_states`` states."""
    p = _validate.int_array("policy", policy, low=0, high=n_actions - 1)
    if p.shape != (n_states,):
        raise ValueError(f"policy of shape {p.shape} is invalid: expected {n_states} integer actions")
    return p
