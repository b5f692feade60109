"""The numbers every act reports, computed from per-step reward traces.

A trace is the reward of each step of one run, r_1 … r_B; most functions accept one trace
(shape (B,)) or a population of them (shape (n_runs, B)) and answer per run.

* :func:`max_velocity`: the best trailing ``window``-step mean (the study's "peak", max_v)
* :func:`mean_velocity`: the mean of the whole trace (mean_v)
* :func:`percent_of_optimum`: max_v / v* × 100
* :func:`steps_to_fraction`: the first step whose trailing mean reaches ``fraction`` · v* (t85)
* :func:`steps_or_never`: those first-passage steps with "never" counted as after the budget
* :func:`greedy_velocity`: the exact long-run velocity of the greedy policy of a Q-table
* :func:`summarize`: median, quartiles and a bootstrap CI of the median over seeds
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate, stats
from ._numba import jit
from .parallel import run_chunks
from .planning import stochastic
from .planning.chains import policy_velocity, tied_greedy_velocity
from .tables import start_state, tables

#: the window of every trailing mean the course reports (max_v, t85, learning curves): 1,000 steps
WINDOW = 1000


def _traces(rewards, window: int | None = None) -> tuple[np.ndarray, bool]:
    r = _validate.float_array("rewards", rewards, ndim=(1, 2))
    if r.shape[-1] == 0 or r.size == 0:
        raise ValueError(f"rewards of shape {r.shape} is invalid: expected (B,) or (n_runs, B) with B >= 1")
    if window is not None and r.shape[-1] < window:
        raise ValueError(f"window={window} is invalid: it must not exceed the trace length {r.shape[-1]}")
    return np.atleast_2d(r), r.ndim == 1


def trailing_mean(rewards, window: int = WINDOW) -> np.ndarray:
    """Trailing ``window``-step mean at every step t ≥ window: shape (n_runs, B − window + 1).

    Column ``c`` is the mean of steps c+1 … c+window (1-indexed), i.e. the velocity at step
    t = c + window.
    """
    window = _validate.positive_int("window", window)
    r, single = _traces(rewards, window)
    out = np.empty((r.shape[0], r.shape[1] - window + 1))
    _by_rows(_trailing_means, r, (window,), (out,))
    return out[0] if single else out


#: traces of at least this many rewards in all are scanned on every core, a share of the runs each
PARALLEL_SCAN = 1_000_000


def _by_rows(kernel, r, args, outputs):
    """``kernel(r, *args, *outputs)`` for a 2-D ``r`` whose rows the kernel treats one by one.

    Large arrays are split into one share of rows per core (the kernels release the GIL), each
    share writing its rows of ``outputs``: the same numbers as one call over all rows.
    """
    r = np.ascontiguousarray(r)
    if r.shape[0] < 2 or r.size < PARALLEL_SCAN:
        kernel(r, *args, *outputs)
        return

    def share(rows):
        part = slice(rows[0], rows[-1] + 1)
        kernel(r[part], *args, *(out[part] for out in outputs))

    run_chunks(share, r.shape[0])


@jit
def _running_sum(row, x):
    """x[0] = 0, x[t + 1] = x[t] + row[t]: what ``np.cumsum`` adds, left to right."""
    x[0] = 0.0
    for t in range(row.shape[0]):
        x[t + 1] = x[t] + row[t]


@jit
def _trailing_means(r, window, out):
    """out[i, c] = (x[c + window] − x[c]) / window with x the running sum of row i: the NumPy formula's floats
    without its three temporary arrays (for 10 runs of 1,000,000 steps, 240 MB of memory to fault in)."""
    n, B = r.shape
    x = np.empty(B + 1)
    for i in range(n):
        _running_sum(r[i], x)
        for c in range(B - window + 1):
            out[i, c] = (x[c + window] - x[c]) / window


@jit
def _trailing_scan(r, window, threshold, out_max, out_first):
    """Per row of ``r``: the largest trailing ``window``-step mean, and the first column at which it reaches
    ``threshold`` (−1 if never), without the (n_runs, B) array of means: the same arithmetic as
    :func:`trailing_mean` (a running sum, left to right as ``np.cumsum`` adds, then (x[c + w] − x[c]) / w)."""
    n, B = r.shape
    x = np.empty(B + 1)
    for i in range(n):
        _running_sum(r[i], x)
        best, first = -np.inf, -1
        for c in range(B - window + 1):
            m = (x[c + window] - x[c]) / window
            if m > best:
                best = m
            if first < 0 and m >= threshold:
                first = c
        out_max[i], out_first[i] = best, first


def _scan_rows(r, window, threshold=np.inf):
    """(best trailing mean, first column reaching ``threshold``) of every row of the 2-D float array ``r``."""
    best, first = np.empty(r.shape[0]), np.empty(r.shape[0], np.int64)
    _by_rows(_trailing_scan, r, (window, threshold), (best, first))
    return best, first


def _scan(rewards, window, threshold=np.inf):
    window = _validate.positive_int("window", window)
    r, single = _traces(rewards, window)
    return (*_scan_rows(r, window, threshold), single)


def max_velocity(rewards, window: int = WINDOW):
    """max_v: the maximum over t ≥ ``window`` of the trailing ``window``-step mean reward."""
    best, _, single = _scan(rewards, window)
    return float(best[0]) if single else best


def median_over_runs(values) -> np.ndarray:
    """``np.median(values, axis=0)`` for (n_runs, B) curves, the same numbers, by sorting each column.

    NumPy partitions each column of a C-ordered array with a stride of B; for a few runs and a long
    trace (10 × 1,000,000 points) sorting the short columns is several times faster.
    """
    v = _validate.float_array("values", values, ndim=2, min_size=1)
    ordered = np.sort(v, axis=0)
    n = v.shape[0]
    return ordered[n // 2].copy() if n % 2 else (ordered[n // 2 - 1] + ordered[n // 2]) / 2


def population_velocities(rewards, window: int = WINDOW) -> tuple[np.ndarray, np.ndarray]:
    """(max_v, mean_v) of every run of a population, for the (n_runs, B) rewards an agent returned.

    The same numbers as :func:`max_velocity` and :func:`mean_velocity`, without checking the array
    twice: a sweep calls this for every configuration, on arrays the library itself produced.
    """
    r = np.asarray(rewards, dtype=np.float64)
    if r.ndim != 2 or r.shape[1] < window:
        raise ValueError(f"rewards of shape {r.shape} is invalid: expected (n_runs, B) with B >= {window}")
    return _scan_rows(r, window)[0], r.mean(axis=1)


def mean_velocity(rewards):
    """mean_v: the mean reward per step over the whole trace."""
    r, single = _traces(rewards)
    m = r.mean(axis=1)
    return float(m[0]) if single else m


def percent_of_optimum(value, v_star: float):
    """``value`` as a percentage of the optimum ``v_star`` (> 0)."""
    v_star = _validate.real("v_star", v_star, low=0.0, low_open=True)
    return 100.0 * _validate.float_array("value", value) / v_star


def steps_to_fraction(rewards, ceiling: float, fraction: float = 0.85, window: int = WINDOW):
    """t85: first step t at which the trailing ``window``-step mean reaches ``fraction · ceiling``.

    Returns an int (or ``None`` where never) for one trace, a list of those for a population.
    """
    ceiling = _validate.real("ceiling", ceiling, low=0.0, low_open=True)
    fraction = _validate.real("fraction", fraction, low=0.0, high=1.0, low_open=True)
    _, first, single = _scan(rewards, window, fraction * ceiling)
    out = [int(c) + window if c >= 0 else None for c in first]
    return out[0] if single else out


def steps_or_never(steps, budget: int) -> np.ndarray:
    """First-passage steps per seed (from :func:`steps_to_fraction`), a seed that never got there
    (``None``) counted as one step after the ``budget``: an int array ready for a median or a bootstrap."""
    budget = _validate.positive_int("budget", budget)
    return np.array([budget + 1 if t is None else t for t in np.atleast_1d(np.asarray(steps, dtype=object))], dtype=np.int64)


def greedy_velocity(mdp, Q):
    """greedy_v: exact long-run velocity from ``mdp.start`` of the greedy policy of ``Q``.

    The policy breaks ties as every agent of the course does, uniformly at random among the
    maximal actions, so it is a Markov chain over states; greedy_v is the probability of
    reaching each of its closed classes times the class's mean reward (exact and seed-free,
    see :mod:`crawlerlib.planning.chains`). With no ties it is the mean reward of the one
    cycle the policy falls into. ``Q`` may be (n_states, n_actions) or (n_runs, n_states, n_actions).
    On a slippery floor the chain also takes each outcome of a move with its probability
    (:func:`crawlerlib.planning.chains.policy_velocity` on the outcome tables).
    """
    T, R = tables(mdp)
    slippery = stochastic.is_stochastic(mdp)  # (which checks the outcome tables)
    Q = _validate.float_array("Q", Q, ndim=(2, 3))
    if Q.shape[-2:] != T.shape:
        raise ValueError(f"Q of shape {Q.shape} is invalid: expected {T.shape} or (n_runs,) + {T.shape}")
    start = start_state(mdp, None)
    tables_of_Q = np.reshape(Q, (-1,) + Q.shape[-2:])
    if slippery:
        nxt, prob, rew = stochastic.outcome_tables(mdp)
        maximal = [q == q.max(axis=1, keepdims=True) for q in tables_of_Q]
        values = [policy_velocity(nxt, prob, rew, m / m.sum(axis=1, keepdims=True), start) for m in maximal]
    else:
        values = [tied_greedy_velocity(T, R, q, start) for q in tables_of_Q]
    return values[0] if Q.ndim == 2 else np.array(values)


@dataclass(frozen=True)
class Summary:
    """Median and spread of one quantity over seeds."""

    median: float
    q25: float
    q75: float
    ci_low: float
    ci_high: float
    minimum: float
    maximum: float
    n: int

    def __str__(self) -> str:
        return f"{self.median:.3f} [IQR {self.q25:.3f}–{self.q75:.3f}, n={self.n}]"


def summarize(values, confidence: float = stats.CONFIDENCE, n_boot: int = 2000, seed: int = 0) -> Summary:
    """Median, interquartile range and a percentile-bootstrap CI of the median over seeds."""
    v = _validate.float_array("values", values, min_size=1).ravel()
    _validate.memory(_validate.positive_int("n_boot", n_boot) * v.size * 16.0, f"n_boot={n_boot} with {v.size} values")
    _, lo, hi = stats.bootstrap_interval(v, np.median, confidence, n_boot, seed)
    q25, med, q75 = np.quantile(v, [0.25, 0.5, 0.75])
    return Summary(float(med), float(q25), float(q75), float(lo), float(hi), float(v.min()), float(v.max()), int(v.size))
