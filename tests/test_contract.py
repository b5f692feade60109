"""The API contract, tried as a careless user would: every public function answers a bad argument
with a ``ValueError`` that names it, never another exception, a crash, a hang or a result.

For each public function the table below gives a valid call and, for each argument, what is
wrong with it: hypothesis draws wrong types, NaN and infinities, negative, zero and huge values,
out-of-range indices and malformed tables, and every draw must raise ``ValueError`` naming the
argument (or, for a table, the table).
"""

from __future__ import annotations

import signal

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, agents, classic, hpo, metrics, physics, planning, seeds, stats, widgets
from crawlerlib.agents import schedules, world_model
from crawlerlib.agents.spec import ScheduleIn
from crawlerlib.constraints import Interval, Optional
from crawlerlib.course import ACT_NUMBERS, claims

SMALL = CrawlerMDP(3, 3)
SLIPPERY = CrawlerMDP(3, 3, slip=0.1)
HUGE = 10**13


class Tables:
    """An MDP-like object with arbitrary tables (for malformed-table draws)."""

    def __init__(self, T, R, start=0):
        self.T, self.R, self.start = T, R, start

    def __repr__(self):
        return f"Tables(T={np.shape(self.T)}, R={np.shape(self.R)})"


n, m = SMALL.n_states, SMALL.n_actions
#: malformed tables: every function that reads an MDP refuses these
BAD_TABLES = st.sampled_from([
    None, "crawler", 3, object(),
    Tables(np.full((n, m), n), SMALL.R),            # next state outside the states
    Tables(np.full((n, m), -1), SMALL.R),
    Tables(SMALL.T, np.full((n, m), np.nan)),       # NaN rewards
    Tables(SMALL.T, np.full((n, m), np.inf)),
    Tables(SMALL.T[:, :2], SMALL.R),                # shapes disagree
    Tables(SMALL.T.astype(float) + 0.5, SMALL.R),   # fractional next states
    Tables(SMALL.T.astype(bool), SMALL.R),
    Tables(np.zeros((0, 4), dtype=int), np.zeros((0, 4))),
])
#: ... and those that start somewhere also refuse a start outside the states
BAD_MDPS = st.one_of(BAD_TABLES, st.sampled_from([Tables(SMALL.T, SMALL.R, start=n), Tables(SMALL.T, SMALL.R, start=-1),
                                                  Tables(SMALL.T, SMALL.R, start=True), Tables(SMALL.T, SMALL.R, start=0.5)]))
NOT_NUMBERS = st.sampled_from([None, "1", [1], {}, True, False, object()])
NON_FINITE = st.sampled_from([np.nan, np.inf, -np.inf])


def bad_int(low=1, high=None):
    """Not an integer in [low, high]: wrong types, floats, bools, out of range."""
    options = [NOT_NUMBERS, NON_FINITE, st.floats(-1e6, 1e6).filter(lambda x: x != int(x)),
               st.integers(max_value=low - 1)]
    if high is not None:
        options.append(st.integers(min_value=high + 1))
    return st.one_of(options)


def bad_real(low=None, high=None, low_open=False, high_open=False):
    options = [NOT_NUMBERS, NON_FINITE]
    if low is not None:
        options.append(st.floats(max_value=low, exclude_max=not low_open, allow_nan=False, allow_infinity=False,
                                 min_value=low - 1e6))
    if high is not None:
        options.append(st.floats(min_value=high, exclude_min=not high_open, allow_nan=False, allow_infinity=False,
                                 max_value=high + 1e6))
    return st.one_of(options)


BAD_SEEDS = st.sampled_from([5, True, [], [-1], [0, True], [1, 1], [0.5], [[0]], "ab", None, [np.nan], [HUGE * HUGE]])
BAD_GAMMA = bad_real(0.0, 1.0, high_open=True)
BAD_ALPHA = bad_real(0.0, 1.0, low_open=True)
BAD_PROB = bad_real(0.0, 1.0)
BAD_TRACE = st.sampled_from([None, "r", [], [[]], np.zeros((2, 2, 2)), np.full(2000, np.nan), np.array(["a"] * 2000),
                             np.full(2000, np.inf), object()])
BAD_POLICY = st.sampled_from([None, "p", np.zeros(n + 1, dtype=int), np.full(n, 4), np.full(n, -1), np.full(n, 0.5),
                              np.zeros((n, 2), dtype=int), [True] * n])
BAD_Q = st.sampled_from([None, "Q", np.zeros((n, m + 1)), np.full((n, m), np.nan), np.zeros((2, 2, 2, 2)), np.zeros(n)])
BAD_V = st.sampled_from([None, "V", np.zeros(n + 1), np.full(n, np.nan), np.full(n, np.inf), np.zeros((n, 2))])
BAD_BOOL = st.sampled_from([None, "yes", 1, 0, 2.0, [True]])


def _tiny_sweep():
    return hpo.sweep(SMALL, [dict(budget=1000, eps_decay=500)], seeds=[0, 1], progress=False)


def _tiny_rmax():
    return agents.r_max(SMALL, 200, seeds=[0, 1])


#: valid values too costly to build at import: computed once, by a fixture (the key of the call's dict)
LAZY = {"result": _tiny_sweep, "runs": _tiny_rmax}

#: a slippery MDP as outcome tables (K = 2) with no slip attribute: the stochastic planners' valid input
nxt_ok, prob_ok, rew_ok = planning.stochastic.outcome_tables(SLIPPERY)


class Outcomes:
    """An MDP given by outcome tables (for malformed-outcome draws)."""

    def __init__(self, successors, probabilities, outcome_rewards, label=""):
        self.successors, self.probabilities, self.outcome_rewards = successors, probabilities, outcome_rewards
        self.T, self.R = SMALL.T, SMALL.R
        self.label = label

    def __repr__(self):
        return f"Outcomes({self.label})"


def _with(table, index, value):
    out = np.array(table, dtype=np.result_type(table, type(value)))
    out[index] = value
    return out


#: outcome tables every stochastic planner refuses (in outcome_tables, before any solver starts)
BAD_OUTCOMES = st.sampled_from([
    Outcomes(nxt_ok, prob_ok, _with(rew_ok, (0, 0, 1), np.nan), "a NaN reward"),
    Outcomes(nxt_ok, prob_ok, _with(rew_ok, (n - 1, 3, 0), np.inf), "an infinite reward"),
    Outcomes(nxt_ok, prob_ok, _with(rew_ok, (2, 1, 1), -np.inf), "a reward of -inf"),
    Outcomes(nxt_ok + 0.7, prob_ok, rew_ok, "successors of 1.7"),
    Outcomes(nxt_ok.astype(bool), prob_ok, rew_ok, "boolean successors"),
    Outcomes(_with(nxt_ok, (0, 0, 0), n), prob_ok, rew_ok, "a successor outside the states"),
    Outcomes(nxt_ok[:, :, :0], prob_ok[:, :, :0], rew_ok[:, :, :0], "K = 0"),
    Outcomes(nxt_ok, prob_ok * 2, rew_ok, "probabilities summing to 2"),
    Outcomes(nxt_ok, _with(prob_ok, (0, 0, 0), np.nan), rew_ok, "a NaN probability"),
    Outcomes(nxt_ok, np.stack([np.full((n, m), 1.5), np.full((n, m), -0.5)], axis=2), rew_ok, "a negative probability"),
    Outcomes(nxt_ok, prob_ok, rew_ok[:, :2], "shapes disagree"),
    Outcomes(nxt_ok, prob_ok, rew_ok.astype(complex), "complex rewards"),
])
def _one_outcome(successors, rewards, label):
    """A deterministic MDP of ``n`` states and ``m`` actions as outcome tables (K = 1)."""
    successors, rewards = np.asarray(successors)[:, :, None], np.asarray(rewards, dtype=float)[:, :, None]
    return Outcomes(successors, np.ones(successors.shape), rewards, label)


_states = np.arange(n)[:, None].repeat(m, axis=1)
#: MDPs whose optimal gain differs between states: average_reward refuses them before iterating
MULTICHAIN = st.sampled_from([
    _one_outcome(_states, _states, "every state absorbing, each paying its index"),
    # states 0 and 1 absorbing (paying 0 and 1); every other state moves into one of them
    _one_outcome(np.where(_states < 2, _states, np.r_[0, 1, 1, 1][None, :]), (_states == 1), "two closed classes"),
    # state 0 absorbing, paying 0; any other state can stay put (action 0, paying 1) for ever, or fall into 0
    _one_outcome(np.where(np.arange(m)[None, :] == 0, _states, 0), np.where(np.arange(m)[None, :] == 0, 1.0, 0.0) * (_states > 0),
                 "states that can stay outside the closed class"),
])


#: the deterministic planners also refuse a slippery floor (use planning.stochastic there)
BAD_FIRM = st.one_of(BAD_TABLES, st.sampled_from([SLIPPERY, Outcomes(nxt_ok, prob_ok, rew_ok, "a slip as outcome tables")]))
BAD_STATISTIC = st.sampled_from([None, 3, "median", lambda v, axis=None: np.full(np.shape(v)[:-1], np.nan),
                                 lambda *g, axis=None: np.inf])
#: a model with tables but no joint geometry: the world model cannot take its angles
EMPIRICAL = planning.empirical_model([0], [0], [1], [0.0], n_states=n, start=0)
PART = claims.at_least("v", 0.4, 0.1)


def _add_row(claim_id="C3.1", claim="a claim", reported="0.38", parts=PART, setup="10 seeds", measured=None, note="",
             quote="the study's words", course_reading=False, settle="more seeds"):
    return claims.ClaimCheck(3, "First contact").add(claim_id, claim, reported, parts, setup=setup, measured=measured, note=note,
                                                     quote=quote, course_reading=course_reading, settle=settle)


def _construction_row(holds=True, quote="1,872 states"):
    return claims.ClaimCheck(2, "The setup").by_construction("C2.1", "1,872 states", "1872", "1872", holds=holds, setup="s",
                                                             quote=quote)


def _expect(verdicts):
    check = claims.ClaimCheck(3, "First contact")
    check.add("C3.1", "a claim", "0.38", PART, setup="10 seeds", quote="the study's words")
    check.expect(verdicts)


def _settled_row(act):
    return claims.ClaimCheck(1, "Cold open").settled("C1.2", "R-MAX", "100 %", act, quote="R-MAX reaches 100 %")


FIT_PAIRS, FIT_TARGETS = np.zeros((1, 4), int), np.zeros((1, 4, 3))


def _fit(pairs=FIT_PAIRS, targets=FIT_TARGETS, counts=(4,)):
    model = world_model.WorldModel(SMALL, [0], hidden=(4,))
    return model.fit(pairs, targets, counts, 2, 4, [np.random.default_rng(0)])


def _schedule_at(t):
    return schedules.linear(1.0, 0.1, 10)(t)


def _slippery_step(rng):
    return SLIPPERY.step(0, 0, rng)


def _nan_score(x):
    return np.full(len(x), np.nan)


def _short_score(x):
    return -x[:-1]


def _scalar_score(x):
    return 3.0


def _text_score(x):
    return ["a"] * len(x)


BAD_RUNS = st.sampled_from([None, "runs", 3, agents.q_learning(SMALL, 20, seeds=[0, 1])])

AGENT_COMMON = dict(mdp=BAD_MDPS, budget=st.one_of(bad_int(1), st.just(HUGE)), seeds=BAD_SEEDS, progress=BAD_BOOL)


def _number_constraint(constraint):
    """The interval inside a constraint (through Optional and ScheduleIn), or None."""
    while isinstance(constraint, (Optional, ScheduleIn)):
        constraint = constraint.inner if isinstance(constraint, Optional) else constraint.interval
    return constraint if isinstance(constraint, Interval) else None


def bad_values(constraint, context):
    """What ``constraint`` refuses: its own list of invalid values, and for an interval hypothesis's draws
    beyond its ends (of the right type or not); never None where None is allowed."""
    options = [st.sampled_from(constraint.invalid(context))]
    interval = _number_constraint(constraint)
    if interval is not None:
        low, high = interval.bounds(context)
        options.append(bad_int(low, high) if interval.kind is int else bad_real(low, high, interval.low_open, interval.high_open))
    strategy = st.one_of(options)
    return strategy.filter(lambda v: v is not None) if isinstance(constraint, Optional) else strategy


def agent_case(function, valid, **beyond):
    """An agent's row of the table: every hyperparameter's bad values from its spec's constraint (the bounds
    that name another argument read the valid call's), the common arguments', and ``beyond`` what the spec
    declares (values refused by a later check: an overflow, a divergence, an MDP the agent cannot read)."""
    spec = function.spec
    context = {**spec.defaults(), **{key: value for key, value in valid.items() if key in spec.constraints()},
               "budget": valid["budget"]}
    bad = {**AGENT_COMMON, **{name: bad_values(c, context) for name, c in spec.constraints().items()}}
    for name, extra in beyond.items():
        bad[name] = st.one_of(bad[name], extra)
    return function, valid, bad


#: (function, a valid call, {argument: strategy of bad values})
CASES = [
    agent_case(agents.q_learning, dict(mdp=SMALL, budget=50, seeds=[0])),
    agent_case(agents.dyna_q, dict(mdp=SMALL, budget=50, seeds=[0])),
    agent_case(agents.prioritized_sweeping, dict(mdp=SMALL, budget=50, seeds=[0])),
    agent_case(agents.r_max, dict(mdp=SMALL, budget=50, seeds=[0]),  # beyond the spec: a value R_max / (1 − γ) overflows
               optimistic_reward=st.sampled_from([1e307, 1e306, 1e300 * 1e8]), m=st.just(HUGE)),
    agent_case(agents.dqn, dict(mdp=SMALL, budget=50, seeds=[0], hidden=(4,), warmup=10)),
    agent_case(agents.replay_q_learning, dict(mdp=SMALL, budget=50, seeds=[0], warmup=10)),
    (claims.near, dict(label="v", measured=0.4, reported=0.41, rel=0.1),
     dict(label=st.sampled_from(["", None, 3]), measured=st.sampled_from([None, "a", np.nan, [], (1.0, 2.0, 0.0), (np.inf, 0, 1)]),
          reported=bad_real(), rel=bad_real(0.0, low_open=True), tol=st.just(0.1))),
    (claims.between, dict(label="v", measured=0.4, low=0.0, high=1.0),
     dict(measured=st.sampled_from([None, [np.nan, 1.0], "x"]), low=st.sampled_from([None, "a", np.nan, 2.0]),
          high=st.sampled_from([None, "a", np.nan, -1.0]))),
    (stats.bootstrap_interval, dict(values=[1.0, 2.0]),
     dict(values=st.sampled_from([[], None, "ab", [np.nan]]), confidence=bad_real(0.0, 1.0, low_open=True, high_open=True),
          n_boot=st.one_of(bad_int(1, stats.MAX_BOOT), st.just(10**9)), seed=bad_int(0), statistic=BAD_STATISTIC)),
    (stats.bootstrap_groups, dict(groups=[[1.0, 2.0]], statistic=np.median),
     dict(groups=st.sampled_from([[], [[]], [[np.nan]], [["a"]], None, "ab", 3]),
          confidence=bad_real(0.0, 1.0, low_open=True, high_open=True), n_boot=st.one_of(bad_int(1, stats.MAX_BOOT), st.just(10**9)),
          seed=bad_int(0), statistic=BAD_STATISTIC)),
    (stats.grid_optimum, dict(grid=[1.0, 2.0, 3.0], index=1, ci=(1.5, 2.5)),
     dict(grid=st.sampled_from([None, [], [3.0, 2.0, 1.0], [1.0, np.nan, 3.0], "abc"]), index=bad_int(0, 2),
          ci=st.sampled_from([(5.0, 0.5), (0, 1, 2), (1.0,), None, "ab", (np.nan, 1.0), (1.0, np.inf), 3.0]))),
    (stats.ratio_of, dict(a=(2.0, 1.0, 3.0), b=(1.0, 0.5, 2.0)),
     dict(a=st.sampled_from([None, "a", np.nan, (1.0, 2.0, 0.5)]), b=st.sampled_from([1e-320, 5e-324, 0.0, -1.0, np.nan, None,
                                                                                       (1.0, 0.0, 2.0)]))),
    (claims.at_least, dict(label="v", measured=0.4, threshold=0.1),
     dict(label=st.sampled_from(["", None, 3]), threshold=st.sampled_from(["0", None, np.nan, np.inf, -np.inf, [1.0], True]),
          criterion=st.sampled_from([3, "", ["≥ 0"]]), measured=st.sampled_from([None, "x", np.nan]))),
    (claims.at_most, dict(label="v", measured=0.4, threshold=1.0),
     dict(threshold=st.sampled_from(["0", None, np.nan, np.inf, -np.inf, [1.0], False]), criterion=st.sampled_from([3, ""]))),
    (claims.ClaimCheck, dict(act=3, title="First contact"),
     dict(act=st.sampled_from(["three", -1, np.nan, 0, ACT_NUMBERS[-1] + 1, None, True, 3.0, "A9", "3", [3]]),
          title=st.sampled_from(["", None, 3, " "]))),
    (_add_row, dict(), dict(claim_id=st.sampled_from([None, 31, "", " C3.1", 3.1]), claim=st.sampled_from(["", None, 3]),
                            parts=st.sampled_from([None, "holds", ["holds"], [], 3, (None,)]),
                            setup=st.sampled_from(["", None, 3, " "]), measured=st.sampled_from([3, "", [1]]),
                            note=st.sampled_from([None, 3]), quote=st.sampled_from(["", " ", None, 3]),
                            course_reading=st.sampled_from(["yes", 1, None]), settle=st.sampled_from([None, 3]))),
    (_construction_row, dict(), dict(holds=st.sampled_from(["False", "True", 1, 0, None, np.array([True]), [True]]),
                                     quote=st.sampled_from(["", None, 3]))),
    (_expect, dict(verdicts={"C3.1": "holds"}),
     dict(verdicts=st.sampled_from([None, ["holds"], "holds", {"C3.1": "maybe"}, {"C3.1": None}, {"C3.1": 3}]))),
    (_settled_row, dict(act=14), dict(act=bad_int(ACT_NUMBERS[0], ACT_NUMBERS[-1]))),
    (claims.settled_in, dict(act=14), dict(act=bad_int(ACT_NUMBERS[0], ACT_NUMBERS[-1]))),
    (seeds, dict(n=3), dict(n=bad_int(1), start=bad_int(0))),
    agent_case(agents.model_based, dict(mdp=SMALL, budget=50, seeds=[0], round_steps=25, fit_steps=2),
               mdp=st.sampled_from([EMPIRICAL, SLIPPERY])),
    (world_model.WorldModel, dict(mdp=SMALL, seeds=[0]),
     dict(mdp=st.one_of(BAD_TABLES, st.just(EMPIRICAL)), seeds=BAD_SEEDS, hidden=st.sampled_from([16, (0,), ("a",), None, (HUGE,), ()]),
          lr=st.one_of(bad_real(0.0, 1.0, low_open=True), st.just(1e30)))),
    (_fit, dict(), dict(pairs=st.sampled_from([None, np.full((1, 4), n * m), np.full((1, 4), -1), np.zeros((1, 4)), np.zeros((2, 4), int),
                                               np.zeros((1, 2), int), np.zeros(4, int)]),
                        targets=st.sampled_from([None, np.full((1, 4, 3), np.nan), np.zeros((1, 4, 2)), np.zeros((1, 3, 3))]),
                        counts=st.sampled_from([[0], [5], [1, 1], None, [1.5]]))),
    (world_model.model_errors, dict(mdp=SMALL, T_hat=SMALL.T, R_hat=SMALL.R, seen=np.ones((n, m), bool)),
     dict(mdp=BAD_TABLES, T_hat=st.sampled_from([None, np.full((n, m), n), np.full((n, m), -1), SMALL.T + 0.5, np.zeros((n, m + 1), int),
                                                 np.full((n, m), np.nan)]),
          R_hat=st.sampled_from([None, np.full((n, m), np.nan), np.full((n, m), np.inf), np.zeros((n, m + 1)), "r"]),
          seen=st.sampled_from([np.full((n, m), 0.5), np.ones((n, m)), np.ones((n, m + 1), bool), None, "all"]))),
    (agents.learned_transitions, dict(runs=None, k=0), dict(runs=BAD_RUNS, k=bad_int(0, 1))),
    (agents.model_mismatches, dict(runs=None, mdp=SMALL, k=0), dict(runs=BAD_RUNS, mdp=BAD_TABLES, k=bad_int(0, 1))),
    (agents.optimistic_model, dict(runs=None, k=0), dict(runs=BAD_RUNS, k=bad_int(0, 1))),
    (_schedule_at, dict(t=5), dict(t=st.sampled_from([-10, 2.5, -1, None, "3", True, [1, -1], np.array([0.5]), np.nan, np.inf,
                                                      [[0, 1], [2, -3]], np.array([True])]))),
    (_slippery_step, dict(rng=np.random.default_rng(0)), dict(rng=st.sampled_from(["abc", 3, None, [0.5], object()]))),
    (classic.step, dict(task="MountainCar-v0", state=[-0.5, 0.0], action=1),
     dict(task=st.sampled_from(["MountainCar", None, 3, "acrobot-v1"]),
          state=st.sampled_from([None, "s", [0.0], [np.nan, 0.0], [[0.0, 0.0]], [0.0, 0.0, 0.0], [1e300, 0.0], [-0.5, 1.0],
                                 [0.7, 0.0], [-1.3, 0.0]]),
          action=st.one_of(bad_int(0, 2)))),
    (classic.step, dict(task="Acrobot-v1", state=[0.1, -0.2, 0.3, 0.4], action=2),
     dict(state=st.sampled_from([[1e15, 0.0, 0.0, 0.0], [1e300, 0.0, 0.0, 0.0], [0.0, -4.0, 0.0, 0.0], [0.0, 0.0, 13.0, 0.0],
                                 [0.0, 0.0, 0.0, -29.0], [0.0, 0.0, 0.0, np.inf], [0.0, 0.0, 0.0]]))),
    (classic.q_learning, dict(task="MountainCar-v0", episodes=2, seeds=[0]),
     dict(task=st.sampled_from(["CartPole-v1", None]), episodes=st.one_of(bad_int(1, 1_000_000)), seeds=BAD_SEEDS,
          bins=bad_int(1, 50), alpha=BAD_ALPHA, epsilon=BAD_PROB, gamma=BAD_GAMMA,
          alpha_decay=bad_real(0.0, 1.0, low_open=True), epsilon_decay=bad_real(0.0, 1.0, low_open=True),
          alpha_min=bad_real(0.0, 0.1), epsilon_min=bad_real(0.0, 0.1))),
    (classic.greedy_returns, dict(task="MountainCar-v0", Q=np.zeros((1, 4, 3)), bins=2, episodes=2),
     dict(Q=st.sampled_from([None, np.zeros((1, 5, 3)), np.zeros((4, 3)), np.full((1, 4, 3), np.nan)]),
          bins=bad_int(1, 50), episodes=bad_int(1, 100_000), seed=st.one_of(bad_int(0, 2**63 - 1), st.just(2**64)))),
    (classic.reinforce, dict(task="MountainCar-v0", episodes=2, seeds=[0]),
     dict(task=st.sampled_from(["CartPole-v1", None]), episodes=bad_int(1, 1_000_000), seeds=BAD_SEEDS,
          lr=bad_real(0.0, low_open=True), gamma=BAD_GAMMA, action_repeat=bad_int(1, 200),
          baseline_window=bad_int(1, 10_000))),
    (classic.ppo, dict(task="MountainCar-v0", episodes=2, seeds=[0]),
     dict(episodes=bad_int(1, 1_000_000), seeds=BAD_SEEDS, lr=bad_real(0.0, low_open=True), value_lr=bad_real(0.0),
          gamma=BAD_GAMMA, lam=bad_real(0.0, 1.0), clip=bad_real(0.0, 1.0, low_open=True, high_open=True),
          epochs=bad_int(1, 1000), episodes_per_batch=bad_int(1, 10_000), action_repeat=bad_int(1, 200))),
    agent_case(agents.reinforce, dict(mdp=SMALL, budget=50, seeds=[0], horizon=10),
               mdp=st.just(SLIPPERY), baseline_lr=st.just(1e300)),  # beyond the spec: weights that diverge
    agent_case(agents.ppo, dict(mdp=SMALL, budget=50, seeds=[0], horizon=10), mdp=st.just(SLIPPERY), value_lr=st.just(1e300)),
    (agents.get, dict(agent="q_learning"), dict(agent=st.sampled_from(["schedules", "exploration", "Q", None, 1]))),
    (planning.value_iteration, dict(mdp=SMALL),
     dict(mdp=BAD_FIRM, gamma=BAD_GAMMA, tol=bad_real(0.0, low_open=True), max_iter=bad_int(1), V0=BAD_V)),
    (planning.max_mean_cycle, dict(mdp=SMALL), dict(mdp=BAD_FIRM)),
    (planning.greedy_policy, dict(mdp=SMALL, V=np.zeros(n)), dict(mdp=BAD_FIRM, V=BAD_V, gamma=BAD_GAMMA)),
    (planning.policy_values, dict(mdp=SMALL, policy=np.zeros(n, dtype=int)),
     dict(mdp=BAD_FIRM, policy=BAD_POLICY, gamma=BAD_GAMMA)),
    (planning.limit_cycle, dict(mdp=SMALL, policy=np.zeros(n, dtype=int)),
     dict(mdp=st.one_of(BAD_MDPS, st.just(SLIPPERY)), policy=BAD_POLICY, start=bad_int(0, n - 1))),
    (planning.rollout, dict(mdp=SMALL, policy=np.zeros(n, dtype=int), steps=10),
     dict(mdp=st.one_of(BAD_MDPS, st.just(SLIPPERY)), policy=BAD_POLICY, steps=st.one_of(bad_int(1), st.just(HUGE)),
          start=bad_int(0, n - 1))),
    (planning.steps_to_distance, dict(rewards=np.ones(10), distance=5.0),
     dict(rewards=BAD_TRACE, distance=bad_real(0.0, low_open=True))),
    (planning.random_walk, dict(mdp=SMALL, steps=10),
     dict(mdp=BAD_MDPS, steps=st.one_of(bad_int(1), st.just(HUGE)), seed=bad_int(0), start=bad_int(0, n - 1))),
    (planning.determinism_probe, dict(mdp=SMALL, steps=10),
     dict(mdp=BAD_MDPS, steps=st.one_of(bad_int(1), st.just(HUGE)), seed=bad_int(0))),
    (planning.empirical_model, dict(states=[0], actions=[0], next_states=[1], rewards=[0.0], n_states=n),
     dict(states=st.sampled_from([[0.5], [-1], [n], None, "s", [0, 1]]), actions=st.sampled_from([[4], [-1], [0.5], None]),
          next_states=st.sampled_from([[n], [1.5], None]), rewards=st.sampled_from([[np.nan], ["a"], None, [np.inf]]),
          n_states=st.one_of(bad_int(1), st.just(HUGE)), n_actions=bad_int(1, 10**6), start=bad_int(0, n - 1))),
    (metrics.trailing_mean, dict(rewards=np.ones(20), window=5), dict(rewards=BAD_TRACE, window=st.one_of(bad_int(1), st.just(21)))),
    (metrics.max_velocity, dict(rewards=np.ones(20), window=5), dict(rewards=BAD_TRACE, window=bad_int(1))),
    (metrics.mean_velocity, dict(rewards=np.ones(20)), dict(rewards=BAD_TRACE)),
    (metrics.percent_of_optimum, dict(value=0.5, v_star=1.0),
     dict(value=st.sampled_from([None, "a", np.nan, [np.inf], object()]), v_star=bad_real(0.0, low_open=True))),
    (metrics.steps_to_fraction, dict(rewards=np.ones(20), ceiling=1.0, window=5),
     dict(rewards=BAD_TRACE, ceiling=bad_real(0.0, low_open=True), fraction=bad_real(0.0, 1.0, low_open=True),
          window=bad_int(1))),
    (metrics.greedy_velocity, dict(mdp=SMALL, Q=np.zeros((n, m))), dict(mdp=st.one_of(BAD_TABLES, BAD_OUTCOMES), Q=BAD_Q)),
    (metrics.greedy_velocity, dict(mdp=SLIPPERY, Q=np.zeros((n, m))), dict(Q=BAD_Q)),
    (metrics.steps_or_never, dict(steps=[1, None], budget=10), dict(budget=bad_int(1))),
    (metrics.summarize, dict(values=[1.0, 2.0]),
     dict(values=st.sampled_from([[], None, "ab", [np.nan], [[1.0], [2.0, 3.0]]]),
          confidence=bad_real(0.0, 1.0, low_open=True, high_open=True), n_boot=st.one_of(bad_int(1), st.just(HUGE)),
          seed=bad_int(0))),
    (physics.arm_angles, dict(n_arm=5), dict(n_arm=st.one_of(bad_int(2), st.just(HUGE)))),
    (physics.hand_angles, dict(n_hand=5), dict(n_hand=st.one_of(bad_int(2), st.just(HUGE)))),
    (physics.tip_position, dict(theta=0.0, phi=-1.0),
     dict(theta=st.sampled_from([None, "a", np.nan]), phi=st.sampled_from([None, "a", np.inf]))),
    (physics.displacement, dict(theta0=0.0, phi0=-1.0, theta1=0.0, phi1=-1.2),
     dict(theta0=st.sampled_from([None, "a", np.nan]), phi1=st.sampled_from([None, np.inf, [[1.0, 2.0], [3.0]], "x"]))),
    (CrawlerMDP, dict(n_arm=3, n_hand=3),
     dict(n_arm=st.one_of(bad_int(2), st.just(10**6)), n_hand=st.one_of(bad_int(2), st.just(10**6)),
          slip=bad_real(0.0, 1.0, high_open=True))),
    (planning.expected_value_iteration, dict(mdp=SLIPPERY),
     dict(mdp=st.one_of(BAD_TABLES, BAD_OUTCOMES), gamma=BAD_GAMMA, tol=bad_real(0.0, low_open=True), max_iter=bad_int(1))),
    (planning.average_reward, dict(mdp=SLIPPERY),
     dict(mdp=st.one_of(BAD_TABLES, BAD_OUTCOMES, MULTICHAIN), tol=bad_real(0.0, low_open=True),
          tau=bad_real(0.0, 1.0, low_open=True, high_open=True), max_iter=bad_int(1))),
    (planning.policy_values_exact, dict(mdp=SLIPPERY, policy=np.zeros(n, dtype=int)),
     dict(mdp=st.one_of(BAD_TABLES, BAD_OUTCOMES), policy=BAD_POLICY, gamma=BAD_GAMMA)),
    (schedules.linear, dict(start=1.0, end=0.1, length=10),
     dict(start=bad_real(), end=bad_real(), length=bad_int(1))),
    (hpo.sweep, dict(mdp=SMALL, configs=[dict(budget=1000)], seeds=[0], progress=False),
     dict(mdp=BAD_MDPS, configs=st.sampled_from([[], None, {}, "a", [dict()], [dict(budget=10)], [dict(budget=1000, foo=1)],
                                                 [dict(budget=1000, alpha=2.0)], [3], [dict(budget=1000, seeds=[0, 1])],
                                                 [dict(budget=1000, mdp=SMALL)]]),
          seeds=BAD_SEEDS, agent=st.sampled_from(["schedules", "exploration", None, 3, "Q"]),
          v_star=bad_real(0.0, low_open=True), progress=BAD_BOOL, greedy=BAD_BOOL)),
    (hpo.best_config, dict(result=None, key="eps_decay"),
     dict(key=st.sampled_from(["nope", None, 3]), metric=st.sampled_from(["nope", None]), n_boot=bad_int(1),
          seed=bad_int(0), confidence=bad_real(0.0, 1.0, low_open=True, high_open=True))),
    (hpo.bootstrap_winners, dict(result=None), dict(result=st.sampled_from([None, "r", 3]), metric=st.sampled_from(["x", None]),
                                                    n_boot=st.one_of(bad_int(1), st.just(HUGE)), seed=bad_int(0))),
    (hpo.pbt, dict(mdp=SMALL, members=4, budget=100, interval=50),
     dict(mdp=BAD_MDPS, variant=st.sampled_from(["best", None, 1]), members=bad_int(4, 10_000),
          budget=st.one_of(bad_int(1), st.just(HUGE)), interval=bad_int(1), seed=bad_int(0),
          sub_agents=bad_int(1, 1000), long_factor=bad_int(1, 1000), quantile=bad_real(0.0, 0.5, low_open=True))),
    (hpo.bayes_opt, dict(objective=lambda p: -p["x"] ** 2, bounds={"x": (-1.0, 1.0)}, n_init=3, n_iter=1, n_candidates=10),
     dict(objective=st.sampled_from([None, 3, "f"]),
          bounds=st.sampled_from([None, {}, {"x": (1.0, -1.0)}, {"x": (0.0, np.nan)}, {"x": 3}, {"x": ("a", "b")}, [1, 2]]),
          log=st.sampled_from([("y",), 3, None]), n_init=bad_int(1, 10_000), n_iter=bad_int(0, 10_000), seed=bad_int(0),
          n_candidates=bad_int(1, 10**7), restarts=bad_int(1, 1000), keep_gps=BAD_BOOL)),
    (hpo.latin_hypercube, dict(n=4, d=2), dict(n=st.one_of(bad_int(1), st.just(HUGE)), d=st.one_of(bad_int(1), st.just(HUGE)),
                                               seed=bad_int(0))),
    (hpo.expected_improvement, dict(mean=np.zeros(3), variance=np.ones(3), best=0.0),
     dict(mean=st.sampled_from([None, "m", np.full(3, np.nan)]), variance=st.sampled_from([np.full(3, -1.0), None, np.ones(4)]),
          best=bad_real(), xi=bad_real(0.0))),
    (hpo.fit_power_law, dict(B=[1e4, 2e4, 4e4], y=[1e3, 1.5e3, 2e3]),
     dict(B=st.sampled_from([None, [1e4], [1e4, 2e4], [-1.0, 2.0, 3.0], [np.nan, 1.0, 2.0], "abc"]),
          y=st.sampled_from([None, [1.0, 2.0], [0.0, 1.0, 2.0], [np.inf, 1.0, 2.0]]),
          confidence=bad_real(0.0, 1.0, low_open=True, high_open=True))),
    (hpo.fit_saturation, dict(B=[1e4, 2e4, 4e4], y=[1e3, 1.5e3, 2e3]),
     dict(B=st.sampled_from([None, [1e4], [-1.0, 2.0, 3.0], "abc"]), y=st.sampled_from([None, [1.0, 2.0], [np.nan, 1.0, 2.0]]),
          confidence=bad_real(0.0, 1.0, low_open=True, high_open=True))),
    (hpo.evolve_band, dict(score=lambda x: -abs(x - 5), low=1.0, high=10.0, population=4, generations=1),
     dict(score=st.sampled_from([None, 3, _nan_score, _short_score, _scalar_score, _text_score]), low=bad_real(), high=bad_real(),
          population=bad_int(2, 100_000), generations=bad_int(1, 10_000), keep=bad_real(0.0, 1.0, low_open=True),
          margin=bad_real(0.0), seed=bad_int(0))),
    (widgets.EpsilonTauExplorer, dict(q=[1.0, 2.0, 3.0]),
     dict(q=st.sampled_from([[], [np.nan, 1.0], "abc", [[1.0]], [1.0]]), tau=bad_real(0.0, low_open=True), epsilon=BAD_PROB)),
    (widgets.BanditExplorer, dict(horizon=50, runs=2),
     dict(seed=bad_int(0), horizon=bad_int(1, 10**6), runs=bad_int(1, 10**5))),
    (widgets.BeTheCrawler, dict(mdp=SMALL), dict(mdp=BAD_MDPS)),
    (widgets.schedule_curve, dict(mdp=SMALL, budget=2000, eps_decay=1000),
     dict(mdp=BAD_MDPS, budget=st.one_of(bad_int(1000), st.just(HUGE)), eps_decay=bad_int(1), seeds=BAD_SEEDS,
          alpha=BAD_ALPHA, gamma=BAD_GAMMA)),
    (widgets.bandits.cumulative_regret, dict(means=[0.1, 0.9], strategy="UCB", horizon=10, runs=2),
     dict(means=st.sampled_from([[1.0], None, [np.nan, 1.0], "ab"]), strategy=st.sampled_from(["ucb", None]),
          horizon=st.one_of(bad_int(1), st.just(HUGE)), runs=st.one_of(bad_int(1), st.just(HUGE)),
          epsilon=BAD_PROB, c=bad_real(0.0), seed=bad_int(0))),
]

#: arguments for which None is a valid value (a default to compute), so no bad draw may be None
NONE_IS_VALID = {"eps_decay", "start", "V0", "epsilon", "v_star"}
PAIRS = [(f, valid, arg, strategy.filter(lambda v: v is not None) if arg in NONE_IS_VALID else strategy)
         for f, valid, bad in CASES for arg, strategy in bad.items()]


#: (agent, argument) pairs whose bad value is beyond the spec's constraints: the training run itself refuses it
REFUSED_BY_THE_RUN = {(agents.reinforce, "baseline_lr"), (agents.ppo, "value_lr")}


class TookTooLong(Exception):
    pass


def _alarm(signum, frame):
    raise TookTooLong("a bad argument was not refused within 10 s: it started a computation")


@pytest.fixture(scope="module")
def lazy():
    return {key: make() for key, make in LAZY.items()}


@pytest.mark.parametrize("function, valid, arg, strategy", PAIRS,
                         ids=[f"{getattr(f, '__name__', f)}-{arg}" for f, _, arg, _ in PAIRS])
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_bad_argument_raises_value_error_naming_it(lazy, function, valid, arg, strategy, data):
    value = data.draw(strategy, label=arg)
    call = {key: lazy[key] if key in lazy and v is None else v for key, v in valid.items()}
    call[arg] = value
    previous = signal.signal(signal.SIGALRM, _alarm)
    # a value that only the run can refuse (weights that diverge) runs, and on a cold numba cache compiles first
    signal.alarm(120 if (function, arg) in REFUSED_BY_THE_RUN else 10)
    try:
        with pytest.raises(ValueError) as error:
            function(**call)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    message = " ".join([str(error.value), *getattr(error.value, "__notes__", [])])  # a traceback prints both
    named = arg if arg != "mdp" else ("mdp", "start", "T", "R", "table")
    assert any(word in message for word in np.atleast_1d(named)), f"{function.__name__}({arg}={value!r}): {message}"


@pytest.mark.parametrize("function, valid", [(f, v) for f, v, _ in CASES], ids=[getattr(f, "__name__", str(f)) for f, _, _ in CASES])
def test_the_valid_call_of_the_table_works(lazy, function, valid):
    function(**{key: lazy[key] if key in lazy and v is None else v for key, v in valid.items()})
