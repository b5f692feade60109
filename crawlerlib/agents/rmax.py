"""R-MAX (Brafman & Tennenholtz 2002), for a population of seeds.

R-MAX learns a model and plans in it, and explores by *optimism*: a pair it has tried fewer
than ``m`` times is "unknown" and is valued as if it paid ``R_max`` forever, V_max =
R_max / (1 − γ). A pair becomes known after ``m`` visits; its model is then fixed at the
empirical distribution of those ``m`` next states and their mean reward (so m > 1 is right on
stochastic MDPs too). After each pair becomes known, ``K`` sweeps of value iteration update the
values, warm-started from the previous ones::

    V ← V_max everywhere
    loop:
        a ← argmax_a Q̂(s, a)  (random ties),   Q̂(s, a) = R̂(s,a) + γ Σ P̂(s'|s,a) V(s')  if known,  V_max if not
        s', r ← env(s, a);   record (s', r) if (s, a) is still unknown
        if (s, a) has just become known:  K in-place sweeps  V(x) ← max_a Q̂(x, a)

There is no ε and no schedule: the optimism *is* the exploration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from .._numba import jit, jit_inline
from ..constraints import Interval
from ..parallel import CHECK_MASK, run_all
from ..rng import seed_states
from ..tables import tables
from ._core import Runs, check_memory, greedy_action, prepare, sampled_outcome
from .spec import Hyperparameters, agent, discount, hyperparameter


@jit_inline
def _q_hat(V, known, outcomes, reward_mean, m, gamma, v_max, x, a):
    """R-MAX's optimistic Q̂(x, a): V_max for a pair tried fewer than m times, else its mean reward plus γ times
    the mean value of its m recorded next states (``outcomes`` (n_states, n_actions, m)).
    """
    if not known[x, a]:
        return v_max
    if m == 1:  # the deterministic case: the loop below, without its loop (the same number)
        return reward_mean[x, a] + gamma * V[outcomes[x, a, 0]]
    expected = 0.0
    for k in range(m):
        expected += V[outcomes[x, a, k]]
    return reward_mean[x, a] + gamma * expected / m


@jit
def _sweeps(V, known, outcomes, reward_mean, m, gamma, v_max, n_sweeps, tol, stop, active, n_active, stale,
            first_predecessor, next_predecessor):
    """K in-place sweeps V(x) ← max_a Q̂(x, a) over the states ``active[:n_active]`` (in increasing order).

    The other states have no known pair: every Q̂ there is V_max, so V stays V_max and a sweep
    would leave it, and the residual, as they are. Skipping them is the same computation.

    Nor does a sweep recompute a state none of whose inputs changed since it was last computed:
    the same numbers would give it the same value, and add nothing to the residual. ``stale[x]``
    marks a state that must be recomputed: one with a newly known pair, or one with a known pair
    into a state whose value just changed (its predecessors in the model, linked from
    ``first_predecessor[y]`` through ``next_predecessor``). So each sweep does what a full sweep
    does, in the same order, on the same values; it only leaves out the recomputations that
    would change nothing.
    """
    n_actions = known.shape[1]
    for _ in range(n_sweeps):
        if stop[0] != 0:
            return
        residual = 0.0
        for i in range(n_active):
            x = active[i]
            if not stale[x]:
                continue
            stale[x] = False
            best = _q_hat(V, known, outcomes, reward_mean, m, gamma, v_max, x, 0)
            for a in range(1, n_actions):
                best = max(best, _q_hat(V, known, outcomes, reward_mean, m, gamma, v_max, x, a))
            residual = max(residual, abs(best - V[x]))
            if best != V[x]:
                V[x] = best
                node = first_predecessor[x]
                while node >= 0:  # the states with a known pair into x now read a new value
                    stale[node // (n_actions * m)] = True
                    node = next_predecessor[node]
        if residual < tol:
            break


@jit
def _add_predecessor(first_predecessor, next_predecessor, outcomes, s, a):
    """Record the newly known pair (s, a) as a predecessor of each of its outcome states (see :func:`_sweeps`)."""
    n_actions, m = outcomes.shape[1], outcomes.shape[2]
    for k in range(m):
        node, y = (s * n_actions + a) * m + k, outcomes[s, a, k]
        next_predecessor[node], first_predecessor[y] = first_predecessor[y], node


@jit
def _insert_sorted(values, size, x):
    """Insert ``x`` into the increasing ``values[:size]``; returns the new size."""
    i = size
    while i > 0 and values[i - 1] > x:
        values[i] = values[i - 1]
        i -= 1
    values[i] = x
    return size + 1


@jit
def r_max_run(world, settings, learner, model, rng, stop):
    """One R-MAX run (see the module docstring); writes ``learner`` and ``model`` in place.

    The arguments come in groups (tuples), so that two same-dtype arrays cannot be swapped by position unnoticed:

    * ``world`` = (successors, probabilities, rewards): the MDP's outcome tables, each (n_states, n_actions, K),
      from which each step samples its outcome (:func:`._core.sampled_outcome`; K = 1: deterministic);
    * ``settings`` = (start, budget, gamma, r_max, m, n_sweeps, tol): the first state, real steps, the discount,
      the optimistic reward R_max, visits to know a pair, value-iteration sweeps after each new one, their tolerance;
    * ``learner`` = (V, N, rewards, states): (n_states,) values (start at V_max), (n_states, n_actions) visits, and
      (budget,) each step's reward and state;
    * ``model`` = (outcomes, reward_sum, reward_mean, known, known_at): (n_states, n_actions, m) the first m next
      states of each pair; (n_states, n_actions) the sums and means of their rewards, whether each is known, and
      the step after which it was known (−1: never);
    * ``rng``: the run's generator state;  ``stop``: the stop flag.
    """
    successors, probabilities, outcome_rewards = world
    start, budget, gamma, r_max, m, n_sweeps, tol = settings
    V, N, rewards, states = learner
    outcomes, reward_sum, reward_mean, known, known_at = model
    n_states, n_actions = successors.shape[0], successors.shape[1]
    v_max = r_max / (1.0 - gamma)
    scores = np.empty((1, n_actions))
    active, n_active = np.empty(n_states, dtype=np.int64), 0  # the states with a known pair, in increasing order
    stale = np.zeros(n_states, dtype=np.bool_)  # states the next sweep must recompute (see _sweeps)
    # the model's predecessor lists: node (x · n_actions + a) · m + k stands for outcome k of the known pair (x, a)
    first_predecessor = np.full(n_states, -1, dtype=np.int64)
    next_predecessor = np.full(n_states * n_actions * m, -1, dtype=np.int64)
    s = start
    for t in range(budget):
        if (t & CHECK_MASK) == 0 and stop[0] != 0:
            return
        for a in range(n_actions):
            scores[0, a] = _q_hat(V, known, outcomes, reward_mean, m, gamma, v_max, s, a)
        a = greedy_action(scores, 0, rng)  # the agents' tie rule: uniform among the best
        k = sampled_outcome(probabilities, s, a, rng)  # a slippery floor: the move may not be the one chosen
        s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
        if not known[s, a]:
            outcomes[s, a, N[s, a]] = s_next
            reward_sum[s, a] += r
            N[s, a] += 1
            if N[s, a] == m:
                known[s, a] = True
                known_at[s, a] = t + 1
                reward_mean[s, a] = reward_sum[s, a] / m
                if known[s].sum() == 1:  # s's first known pair: from now on the sweeps visit s
                    n_active = _insert_sorted(active, n_active, s)
                stale[s] = True
                _add_predecessor(first_predecessor, next_predecessor, outcomes, s, a)
                _sweeps(V, known, outcomes, reward_mean, m, gamma, v_max, n_sweeps, tol, stop, active, n_active, stale,
                        first_predecessor, next_predecessor)
        else:
            N[s, a] += 1
        rewards[t] = r
        states[t] = s
        s = s_next


@dataclass(frozen=True, kw_only=True)
class RMax(Hyperparameters):
    """R-MAX's hyperparameters (see :func:`r_max`)."""

    optimistic_reward: float = hyperparameter(1.0, Interval(float, 0.0, None, closed="right"))
    m: int = hyperparameter(1, Interval(int, 1))
    sweeps: int = hyperparameter(20, Interval(int, 1))
    gamma: float = discount()
    tol: float = hyperparameter(1e-10, Interval(float, 0.0))


@agent(RMax)
def r_max(mdp, budget: int, seeds, hp: RMax, progress: bool) -> Runs:
    """Train one R-MAX agent per seed (the hyperparameters are keyword only, declared in :class:`RMax`).

    Parameters
    ----------
    mdp : CrawlerMDP, or any object with ``R`` and ``start`` and either ``T`` (deterministic)
        or ``P`` of shape (n_states, n_actions, n_states) (stochastic)
    budget : int ≥ 1
        Real environment steps per run.
    seeds : iterable of distinct non-negative ints
    optimistic_reward : float > 0
        R_max of Brafman & Tennenholtz: the reward an unknown pair is assumed to pay forever, so it is worth
        R_max / (1 − γ). (Named for what it does: ``r_max=`` would shadow this function's own name.)
    m : int ≥ 1
        Visits after which a pair is known. m = 1 is exact on a deterministic MDP.
    sweeps : int ≥ 1
        K, the value-iteration sweeps after each pair becomes known (they stop early below ``tol``).
    gamma : float in [0, 1)
    tol : float ≥ 0
        The sweeps stop once no value changes by more than ``tol``.
    progress : bool
        Show a progress bar over the runs.

    Returns
    -------
    Runs
        ``Q`` is the optimistic Q̂ at the end; ``model`` holds each run's ``V``, ``known`` mask,
        ``known_at`` (the step after which each pair was known, −1 if never), the ``states``
        visited, visit ``counts``, the first ``m`` ``outcomes`` of every pair, and ``reward``
        (mean of those m rewards). See :func:`learned_transitions` and :func:`model_mismatches`.
    """
    setup = prepare(mdp, budget, seeds, read_tables=False)  # T, or outcome tables, or a dense P
    start, seeds, stop, world = setup.start, setup.seeds, setup.stop, setup.outcomes
    r_max_value, m, sweeps, gamma, tol = hp.optimistic_reward, hp.m, hp.sweeps, hp.gamma, hp.tol
    # V_max = r_max / (1 − γ), and the sums of m values a backup adds, must stay finite floats
    largest = np.finfo(float).max * (1.0 - gamma) / (4.0 * m)
    if r_max_value > largest or np.abs(world[2]).max() > largest:
        raise ValueError(f"optimistic_reward={r_max_value!r} is invalid with gamma={gamma} and m={m}: the optimistic value "
                         f"R_max / (1 − γ) would overflow a float; expected optimistic_reward (and every reward) <= {largest:.3g}")
    n_runs, (n_states, n_actions) = len(seeds), setup.R.shape
    setup.check_memory(budget * 16.0 + n_states * n_actions * (40.0 + 8 * m), f"budget={budget} with {n_runs} seeds and m={m}")
    v_max = r_max_value / (1.0 - gamma)
    V = np.full((n_runs, n_states), v_max)
    N = np.zeros((n_runs, n_states, n_actions), dtype=np.int64)
    rewards = np.empty((n_runs, budget))
    outcomes = np.zeros((n_runs, n_states, n_actions, m), dtype=np.int64)
    reward_sum = np.zeros((n_runs, n_states, n_actions))
    reward_mean = np.zeros((n_runs, n_states, n_actions))
    known = np.zeros((n_runs, n_states, n_actions), dtype=np.bool_)
    known_at = np.full((n_runs, n_states, n_actions), -1, dtype=np.int64)
    states = np.zeros((n_runs, budget), dtype=np.int64)
    rng = seed_states(seeds)

    settings = (start, budget, gamma, r_max_value, m, sweeps, tol)

    def run(k):
        r_max_run(world, settings, (V[k], N[k], rewards[k], states[k]),
                  (outcomes[k], reward_sum[k], reward_mean[k], known[k], known_at[k]), rng[k], stop)

    run_all(run, n_runs, progress=progress and "R-MAX", stop=stop)
    expected_next = np.stack([V[k][outcomes[k]].mean(axis=2) for k in range(n_runs)])
    Q = np.where(known, reward_mean + gamma * expected_next, v_max)
    config = dict(agent="r_max", budget=budget, **hp.as_dict())
    model = dict(V=V, known=known, known_at=known_at, states=states, counts=N, outcomes=outcomes, reward=reward_mean)
    return Runs(rewards, Q, N, seeds, np.zeros((n_runs, 0, n_states)), config, model)


def _run_of(runs, k) -> int:
    """``k`` checked as the index of one of the R-MAX runs ``runs`` (a negative index is refused)."""
    if not isinstance(runs, Runs) or runs.config.get("agent") != "r_max" or "outcomes" not in runs.model:
        raise ValueError(f"runs of agent {getattr(runs, 'config', {}).get('agent')!r} is invalid: expected the result "
                         "of agents.r_max, R-MAX runs)")
    return _validate.integer("k", k, low=0, high=len(runs.seeds) - 1)


def learned_transitions(runs: Runs, k: int = 0) -> np.ndarray:
    """Run ``k``'s estimated P̂(s' | s, a), shape (n_states, n_actions, n_states); zero rows where unknown."""
    k = _run_of(runs, k)
    outcomes, known = runs.model["outcomes"][k], runs.model["known"][k]
    n_states, n_actions, m = outcomes.shape
    check_memory(n_states * n_actions * n_states * 8.0, f"runs with {n_states} states (a dense P̂ of |S| × |A| × |S|)")
    P = np.zeros((n_states, n_actions, n_states))
    s, a = np.nonzero(known)
    for j in range(m):
        np.add.at(P, (s, a, outcomes[s, a, j]), 1.0 / m)
    return P


def model_mismatches(runs: Runs, mdp, k: int = 0) -> int:
    """Known pairs of run ``k`` whose learned next state or reward differs from ``mdp``'s tables.

    For a deterministic ``mdp``: a pair counts if any of its m recorded outcomes differs from
    ``mdp.T`` or its mean reward differs from ``mdp.R``.
    """
    k = _run_of(runs, k)
    known = runs.model["known"][k]
    outcomes = runs.model["outcomes"][k]
    T, R = tables(mdp)
    if T.shape != known.shape:
        raise ValueError(f"mdp with tables of shape {T.shape} is invalid: the runs learned a model of shape {known.shape}")
    wrong_next = (outcomes != T[:, :, None]).any(axis=2)
    wrong_reward = ~np.isclose(runs.model["reward"][k], R, rtol=0, atol=1e-12)
    return int(((wrong_next | wrong_reward) & known).sum())


def optimistic_model(runs: Runs, k: int = 0):
    """Run ``k``'s optimistic model as deterministic tables (m = 1 only).

    Known pairs follow the learned model; every unknown pair leads to an extra absorbing state
    (index ``n_states``) that pays ``optimistic_reward`` forever, so value iteration on these tables gives
    exactly the values R-MAX plans with: an unknown pair is worth r_max / (1 − γ).
    Returns an :class:`crawlerlib.planning.EmpiricalModel` with ``start`` set.
    """
    from ..planning import EmpiricalModel

    k = _run_of(runs, k)
    if runs.config["m"] != 1:
        raise ValueError(f"runs of agent {runs.config.get('agent')!r} with m={runs.config.get('m')!r} are invalid: "
                         "expected R-MAX runs with m = 1")
    known = runs.model["known"][k]
    n_states, n_actions = known.shape
    T = np.full((n_states + 1, n_actions), n_states, dtype=np.int64)
    R = np.full((n_states + 1, n_actions), runs.config["optimistic_reward"])
    T[:n_states][known] = runs.model["outcomes"][k][..., 0][known]
    R[:n_states][known] = runs.model["reward"][k][known]
    counts = np.vstack([runs.model["counts"][k], np.zeros((1, n_actions), dtype=np.int64)])
    return EmpiricalModel(T, R, counts, start=int(runs.model["states"][k][0]))
