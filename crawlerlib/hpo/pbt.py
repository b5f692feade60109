"""Population-based training (Jaderberg et al. 2017) of tabular Q-learners.

A population of members trains in segments of ``interval`` steps. After each segment the members
are ranked by their velocity over that segment; each member of the bottom quarter is replaced by
a randomly chosen member of the top quarter (*exploit*), whose hyperparameters are then perturbed
(*explore*: each multiplied by 0.8 or 1.25; γ through 1 − γ). Every member keeps its own
environment state (its robot's posture), whatever it copies. Variants:

* ``baseline``: exploit copies the winner's Q-table and visit counts *and* its hyperparameters;
* ``pure``: exploit copies the hyperparameters only: the loser keeps what it learned;
* ``multi``: like ``pure``, but each member is ``sub_agents`` independent learners sharing one set
  of hyperparameters, ranked by their mean (less seed noise in the tournament);
* ``long``: like ``pure``, with the budget multiplied by ``long_factor``.

Hyperparameters per member: α, γ, and a constant ε per segment (PBT itself shapes the schedule).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate, elementary, seeding
from ..agents._core import Environment, check_memory
from ..agents.qlearning import q_learning_segments
from ..parallel import new_stop_flag, run_all

VARIANTS = ("baseline", "pure", "multi", "long")
BOUNDS = {"alpha": (0.01, 1.0), "gamma": (0.8, 0.999), "epsilon": (0.01, 1.0)}


@dataclass
class PBTResult:
    """A PBT run. ``velocity[m, k]``: member m's mean reward over segment k (its sub-agents' mean).

    ``hyper[k]``: every member's hyperparameters during segment k. ``lineage``: one dict per exploit
    event (step, loser, winner, hyperparameters before and after, whether the Q-table was copied).
    ``rewards``: every (sub-)agent's per-step rewards, shape (members, sub_agents, budget).
    """

    variant: str
    velocity: np.ndarray
    hyper: list
    lineage: list = field(default_factory=list)
    rewards: np.ndarray = None
    interval: int = 0


def exploit_explore(scores, hyper, rng, quantile: float = 0.25) -> list:
    """One PBT tournament: ``[(loser, winner, the winner's hyperparameters perturbed), ...]``.

    The members are ranked by ``scores``; each of the lowest ``quantile`` picks a random member of
    the highest ``quantile`` (exploit) and takes its hyperparameters, each multiplied by 0.8 or
    1.25, γ through 1 − γ (explore). ``rng`` is a NumPy generator; ``hyper`` a list of dicts.
    """
    order = np.argsort(scores, kind="stable")  # ties in a fixed order: the default sort is SIMD code per CPU
    n_swap = max(1, int(round(quantile * len(scores))))
    moves = []
    for loser in order[:n_swap]:
        winner = int(rng.choice(order[-n_swap:]))
        moves.append((int(loser), winner, _perturb(hyper[winner], rng)))
    return moves


def _perturb(h, rng):
    out = {}
    for k, v in h.items():
        factor = 1.25 if rng.random() < 0.5 else 0.8
        lo, hi = BOUNDS[k]
        out[k] = float(np.clip(1 - (1 - v) * factor, lo, hi)) if k == "gamma" else float(np.clip(v * factor, lo, hi))
    return out


def pbt(mdp, variant: str = "pure", members: int = 16, budget: int = 100_000, interval: int = 5_000, seed: int = 0,
        sub_agents: int = 3, long_factor: int = 3, quantile: float = 0.25, workers: int | None = None,
        stop=None) -> PBTResult:
    """Run population-based training; see the module docstring for the variants.

    ``workers`` threads train the members' segments (default: one per core); ``stop`` is a stop
    flag shared with other runs (see :func:`pbt_runs`). Neither changes any number.
    """
    if not isinstance(variant, str) or variant not in VARIANTS:
        raise ValueError(f"variant={variant!r} is invalid: expected one of {VARIANTS}")
    environment = Environment.of(mdp, firm_floor="pbt")  # the agents' preparation (PBT's seeds are its own)
    T, start = environment.T, environment.start
    members = _validate.integer("members", members, low=4, high=10_000)
    long_factor = _validate.integer("long_factor", long_factor, low=1, high=1000)
    budget = _validate.positive_int("budget", budget) * (long_factor if variant == "long" else 1)
    interval = _validate.positive_int("interval", interval)
    if interval > budget:
        raise ValueError(f"interval={interval} is invalid: it must not exceed the budget {budget}")
    quantile = _validate.real("quantile", quantile, low=0.0, high=0.5, low_open=True)
    if workers is not None:
        workers = _validate.integer("workers", workers, low=1, high=1024)
    subs = _validate.integer("sub_agents", sub_agents, low=1, high=1000)
    subs = subs if variant == "multi" else 1
    n_states, n_actions = T.shape
    n = members * subs
    check_memory(n * (budget * 8.0 + T.size * 16.0), f"budget={budget} with members={members} and sub_agents={subs}")
    tournament, *member_streams = seeding.spawn(seed, n + 1)  # one stream for PBT's choices, one per learner
    rng = np.random.default_rng(tournament)
    Q = np.zeros((n, n_states, n_actions))
    N = np.zeros((n, n_states, n_actions), dtype=np.int64)
    state = np.full(n, start, dtype=np.int64)
    streams = seeding.kernel_states(member_streams)
    stop = new_stop_flag() if stop is None else stop
    n_segments = budget // interval
    rewards = np.zeros((n, n_segments * interval))
    hyper = [{"alpha": float(elementary.exp(rng.uniform(elementary.log(0.05), elementary.log(1.0)))),
              "gamma": float(1 - elementary.exp(rng.uniform(elementary.log(0.002), elementary.log(0.1)))),
              "epsilon": float(elementary.exp(rng.uniform(elementary.log(0.02), elementary.log(1.0))))} for _ in range(members)]
    result = PBTResult(variant, np.zeros((members, n_segments)), [], [], None, interval)
    for k in range(n_segments):
        if stop[0]:
            break
        result.hyper.append([dict(h) for h in hyper])
        lo = k * interval

        learner_hyper = [hyper[j // subs] for j in range(n)]  # a member's sub-agents share its hyperparameters
        q_learning_segments(environment.outcomes, state, interval, alphas=[h["alpha"] for h in learner_hyper],
                            gammas=[h["gamma"] for h in learner_hyper], epsilons=[h["epsilon"] for h in learner_hyper],
                            rng=streams, Q=Q, N=N, rewards=rewards[:, lo:lo + interval], stop=stop, workers=workers)
        result.velocity[:, k] = rewards[:, lo:lo + interval].mean(axis=1).reshape(members, subs).mean(axis=1)
        if k == n_segments - 1:
            break
        for loser, winner, perturbed in exploit_explore(result.velocity[:, k], hyper, rng, quantile):
            before = dict(hyper[loser])
            hyper[loser] = perturbed
            copied = variant == "baseline"
            if copied:  # the winner's table, in the loser's body: its own state is kept
                Q[loser * subs:(loser + 1) * subs] = Q[winner * subs:(winner + 1) * subs]
                N[loser * subs:(loser + 1) * subs] = N[winner * subs:(winner + 1) * subs]
            result.lineage.append(dict(step=(k + 1) * interval, loser=int(loser), winner=winner, before=before,
                                       after=dict(hyper[loser]), copied_q=copied))
    result.rewards = rewards.reshape(members, subs, -1)
    return result


def pbt_runs(mdp, variant: str, seeds, progress: bool = False, **settings) -> list[PBTResult]:
    """``[pbt(mdp, variant, seed=s, **settings) for s in seeds]``, the runs side by side on all cores.

    A PBT run alternates short compiled segments with Python tournaments; running whole runs in
    parallel (each on one thread) keeps the cores busy where splitting each segment would not. The
    runs are independent and seeded, so the results are those of the plain loop.
    """
    seeds = _validate.seeds(seeds)
    progress = _validate.flag("progress", progress)
    if "seed" in settings or "stop" in settings or "workers" in settings:
        raise ValueError(f"settings {sorted(settings)} are invalid: pbt_runs sets seed, workers and stop itself")
    results, stop = [None] * len(seeds), new_stop_flag()

    def run_one(k):
        results[k] = pbt(mdp, variant, seed=seeds[k], workers=1, stop=stop, **settings)

    run_all(run_one, len(seeds), progress=progress and f"PBT {variant}", stop=stop)
    return results
