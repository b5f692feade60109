"""Dyna-Q and Dyna-Q+ (Sutton 1990; Sutton & Barto 2018, §8.2–8.3), for a population of seeds.

Dyna-Q is Q-learning that also keeps a *model* of what it has seen, ``Model(s, a) = (s', r)``,
and after every real step replays ``n`` remembered transitions, chosen uniformly among the
pairs observed so far, as if they were new experience::

    a ← ε-greedy in Q[s];   s', r ← env(s, a)
    Q[s, a] ← Q[s, a] + α (r + γ max Q[s'] − Q[s, a])          # direct RL
    Model[s, a] ← (s', r)                                          # model learning
    repeat n times:                                                # planning
        (ŝ, â) ← a random previously observed pair;   ŝ', r̂ ← Model[ŝ, â]
        Q[ŝ, â] ← Q[ŝ, â] + α (r̂ + κ √τ(ŝ, â) + γ max Q[ŝ'] − Q[ŝ, â])

Dyna-Q+ adds the bonus κ√τ, τ being the number of real steps since (ŝ, â) was last tried,
so pairs not tried for a long time look attractive again; κ = 0 is plain Dyna-Q, and n = 0
is exactly Q-learning (same seed, same trace).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import jit
from ..constraints import Interval
from ..parallel import CHECK_MASK, run_all
from ..rng import randint
from ._core import Population, Runs, exploration_schedule, explores, greedy_action, prepare, row_max, sampled_outcome
from .schedules import schedule_value
from .spec import EpsilonGreedy, agent, hyperparameter


@jit
def dyna_q_run(world, settings, learner, model, rng, stop):
    """One Dyna-Q(+) run (see the module docstring); writes ``learner`` and ``model`` in place.

    The arguments come in groups (tuples), so that two same-dtype arrays cannot be swapped by position unnoticed:

    * ``world`` = (successors, probabilities, rewards): the MDP's outcome tables, each (n_states, n_actions, K),
      from which each real step samples its outcome (:func:`._core.sampled_outcome`);
    * ``settings`` = (start, budget, alpha, gamma, explore, n_planning, kappa): the first state, real steps,
      the encoded schedules of α and ε (:mod:`.schedules`) with the discount between them, planning updates per
      real step and the Dyna-Q+ bonus (0: plain Dyna-Q);
    * ``learner`` = (Q, N, rewards): (n_states, n_actions) values and visit counts, and (budget,) every reward;
    * ``model`` = (model_next, model_reward, last_tried, seen_pairs): (n_states, n_actions) the learned model and
      the step of each pair's last real try; (n_states · n_actions,) scratch, the pairs tried in order;
    * ``rng``: the run's generator state;  ``stop``: the stop flag (Ctrl-C).
    """
    successors, probabilities, outcome_rewards = world
    start, budget, alpha, gamma, explore, n_planning, kappa = settings
    Q, N, rewards = learner
    model_next, model_reward, last_tried, seen_pairs = model
    n_actions = Q.shape[1]
    n_seen = 0
    s = start
    for t in range(budget):
        if stop[0] != 0:  # one load a step: cheap beside the n planning updates
            return
        a = randint(rng, n_actions) if explores(rng, schedule_value(explore, t)) else greedy_action(Q, s, rng)
        k = sampled_outcome(probabilities, s, a, rng)  # on a slippery floor the model keeps the latest outcome
        s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
        step_size = schedule_value(alpha, t)
        Q[s, a] += step_size * (r + gamma * row_max(Q, s_next) - Q[s, a])
        if N[s, a] == 0:
            seen_pairs[n_seen] = s * n_actions + a
            n_seen += 1
        N[s, a] += 1
        model_next[s, a], model_reward[s, a], last_tried[s, a] = s_next, r, t
        for i in range(n_planning):
            if (i & CHECK_MASK) == CHECK_MASK and stop[0] != 0:
                return
            pair = seen_pairs[randint(rng, n_seen)]
            ps, pa = pair // n_actions, pair % n_actions
            bonus = kappa * np.sqrt(t - last_tried[ps, pa]) if kappa > 0.0 else 0.0
            target = model_reward[ps, pa] + bonus + gamma * row_max(Q, model_next[ps, pa])
            Q[ps, pa] += step_size * (target - Q[ps, pa])
        rewards[t] = r
        s = s_next


@dataclass(frozen=True, kw_only=True)
class DynaQ(EpsilonGreedy):
    """Dyna-Q's hyperparameters: :class:`EpsilonGreedy`'s, and

    n_planning : int ≥ 0
        Planning updates per real step, replayed from the learned model.
    kappa : float ≥ 0
        Dyna-Q+ exploration bonus κ√τ in planning updates.
    """

    n_planning: int = hyperparameter(50, Interval(int, 0))
    kappa: float = hyperparameter(0.0, Interval(float, 0.0))


@agent(DynaQ)
def dyna_q(mdp, budget: int, seeds, hp: DynaQ, progress: bool) -> Runs:
    """Train one Dyna-Q (``kappa = 0``) or Dyna-Q+ (``kappa > 0``) agent per seed.

    Parameters
    ----------
    budget : int ≥ 1
        Real environment steps per run.
    **hyperparameters
        Keyword only, see :class:`DynaQ`: n_planning, kappa, and alpha, gamma, eps_start, eps_end,
        eps_decay, epsilon as in :func:`crawlerlib.agents.q_learning` (ε-greedy only).
    mdp, seeds, progress
        As for :func:`crawlerlib.agents.q_learning`.

    Returns
    -------
    Runs
        ``model`` holds each run's learned ``next`` and ``reward`` tables and ``known`` mask.
    """
    pop = Population.create(prepare(mdp, budget, seeds), hp)
    n_planning, kappa = hp.n_planning, hp.kappa
    explore = exploration_schedule(pop.budget, hp)
    model_next, model_reward = pop.empty_model()
    last_tried = np.zeros_like(pop.N)
    seen = np.zeros((pop.n_runs, pop.N[0].size), dtype=np.int64)
    settings = (pop.start, pop.budget, pop.alpha.as_array(), pop.gamma, explore.as_array(), n_planning, kappa)

    def run(k):
        dyna_q_run(pop.outcomes, settings, (pop.Q[k], pop.N[k], pop.rewards[k]),
                   (model_next[k], model_reward[k], last_tried[k], seen[k]), pop.rng[k], pop.stop)

    run_all(run, pop.n_runs, progress=progress and ("Dyna-Q+" if kappa > 0 else "Dyna-Q"), stop=pop.stop)
    config = dict(agent="dyna_q+" if kappa > 0 else "dyna_q", budget=pop.budget, **hp.as_dict(), schedule=explore)
    return pop.result(config, dict(next=model_next, reward=model_reward, known=pop.N > 0))
