"""Value iteration on a deterministic model, and what follows from its values."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._numba import jit
from ..tables import policy_array
from .stochastic import deterministic_tables


@dataclass(frozen=True)
class ValueIterationResult:
    """Outcome of :func:`value_iteration`.

    Attributes
    ----------
    V, Q : ndarray
        Optimal state values (n_states,) and action values (n_states, n_actions).
    policy : ndarray of int64
        Greedy policy, lowest action index on ties.
    iterations : int
        Sweeps until the Bellman residual max|V_{k+1} − V_k| fell below ``tol``.
    residual : float
        The last sweep's Bellman residual.
    seconds : float
        Wall-clock time of the sweeps (excluding compilation).
    gamma, tol : float
        The arguments used.
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int
    residual: float
    seconds: float
    gamma: float
    tol: float


#: table entries a compiled call of value iteration reads, in all its sweeps (2²² entries: a few milliseconds)
SWEEP_WORK = 2**22


@jit
def _bellman_sweeps(T, R, gamma, tol, max_iter, V):
    """Synchronous sweeps V(s) ← max_a [R(s,a) + γ V(T(s,a))] until the residual is below tol."""
    n_states, n_actions = T.shape
    V_new = np.empty_like(V)
    residual = np.inf
    iterations = 0
    while iterations < max_iter:
        residual = 0.0
        for s in range(n_states):
            best = R[s, 0] + gamma * V[T[s, 0]]
            for a in range(1, n_actions):
                q = R[s, a] + gamma * V[T[s, a]]
                if q > best:
                    best = q
            residual = max(residual, abs(best - V[s]))
            V_new[s] = best
        V[:] = V_new
        iterations += 1
        if residual < tol:
            break
    return iterations, residual


def value_iteration(mdp, gamma: float = 0.99, tol: float = 1e-8, max_iter: int = 100_000, V0=None):
    """Solve the discounted control problem by value iteration.

    Parameters
    ----------
    mdp : CrawlerMDP or any object with ``T`` and ``R`` tables
    gamma : float in [0, 1)
        Discount factor.
    tol : float > 0
        Stop once the Bellman residual max|V_{k+1} − V_k| is below ``tol``.
    max_iter : int ≥ 1
        Upper bound on sweeps.
    V0 : array, optional
        Warm start (zeros by default).

    Returns
    -------
    ValueIterationResult
    """
    T, R = deterministic_tables(mdp, "value_iteration")
    gamma = _validate.gamma(gamma)
    tol = _validate.real("tol", tol, low=0.0, low_open=True)
    max_iter = _validate.positive_int("max_iter", max_iter)
    V = np.zeros(T.shape[0]) if V0 is None else _validate.float_array("V0", V0, shape=(T.shape[0],)).copy()
    if not np.isfinite((np.abs(R).max() + np.abs(V).max()) / (1.0 - gamma)):
        raise ValueError(f"gamma={gamma} is invalid for rewards up to {np.abs(R).max():.3g}: the values "
                         "R / (1 − γ) would overflow a float (scale the rewards down or lower gamma)")
    _bellman_sweeps(T, R, gamma, tol, 1, V.copy())  # compile (or load from cache) outside the timing
    started = time.perf_counter()
    # a few milliseconds of sweeps per compiled call, so that Ctrl-C is seen between calls (the same sweeps)
    per_call, iterations, residual = max(1, SWEEP_WORK // T.size), 0, np.inf
    while iterations < max_iter and not residual < tol:
        done, residual = _bellman_sweeps(T, R, gamma, tol, min(per_call, max_iter - iterations), V)
        iterations += done
    seconds = time.perf_counter() - started
    Q = R + gamma * V[T]
    return ValueIterationResult(V, Q, _argmax_lowest(Q), int(iterations), float(residual), seconds, gamma, tol)


def _argmax_lowest(Q: np.ndarray) -> np.ndarray:
    # np.argmax returns the first maximum: the lowest action index on ties
    return np.argmax(Q, axis=1).astype(np.int64)


def greedy_policy(mdp, V, gamma: float = 0.99) -> np.ndarray:
    """Greedy policy π(s) = argmax_a [R(s,a) + γ V(T(s,a))], lowest action index on ties."""
    T, R = deterministic_tables(mdp, "greedy_policy")
    gamma = _validate.gamma(gamma)
    V = _validate.float_array("V", V, shape=(T.shape[0],))
    return _argmax_lowest(R + gamma * V[T])


@jit
def _functional_graph_values(nxt, r, gamma):
    """V = r + γ V[nxt] for a deterministic policy: each state leads to one successor, so every path ends
    in a cycle. On a cycle c_0 → … → c_{L−1} → c_0, V(c_0) = Σ_i γ^i r(c_i) / (1 − γ^L); every other state
    takes its successor's value, backwards along its path. Exact up to rounding, in O(n)."""
    n = nxt.shape[0]
    V = np.zeros(n)
    status = np.zeros(n, dtype=np.int64)  # 0 unseen, 1 on the path being walked, 2 done
    path = np.empty(n, dtype=np.int64)
    for s0 in range(n):
        if status[s0] != 0:
            continue
        length, s = 0, s0
        while status[s] == 0:
            status[s] = 1
            path[length] = s
            length += 1
            s = nxt[s]
        end = length
        if status[s] == 1:  # the path closed a cycle: it starts where s first appeared
            first = 0
            while path[first] != s:
                first += 1
            total, discount = 0.0, 1.0
            for i in range(first, length):
                total += discount * r[path[i]]
                discount *= gamma
            V[s] = total / (1.0 - discount)
            status[s] = 2
            for i in range(length - 1, first, -1):  # around the cycle backwards: V(c_i) = r(c_i) + γ V(c_{i+1})
                c = path[i]
                V[c] = r[c] + gamma * V[nxt[c]]
                status[c] = 2
            end = first
        for i in range(end - 1, -1, -1):  # the path into the cycle (or into states already done)
            c = path[i]
            V[c] = r[c] + gamma * V[nxt[c]]
            status[c] = 2
    return V


def policy_values(mdp, policy, gamma: float = 0.99) -> np.ndarray:
    """Exact discounted values of a fixed deterministic policy, V = R_π + γ V[T_π].

    Each state has one successor under the policy, so the values follow from the cycles its paths
    end in (see :func:`_functional_graph_values`): the solution of (I − γ P_π) V = R_π without a
    dense linear solve, in a fixed order of operations.
    """
    T, R = deterministic_tables(mdp, "policy_values")
    gamma = _validate.gamma(gamma)
    n = T.shape[0]
    policy = policy_array(policy, n, T.shape[1])
    rows = np.arange(n)
    return _functional_graph_values(np.ascontiguousarray(T[rows, policy]), np.ascontiguousarray(R[rows, policy]), gamma)
