"""Regression tests for inputs that once crashed, hung or misled, and for Ctrl-C.

Each case here was found probing the API as a careless user would (see also test_contract.py):
a segfault, runs that ignored Ctrl-C, NaN accepted as a warm start, a bool taken as a seed,
tracebacks from the command line, Gymnasium options read as truthy strings; and, from issue 31,
slippery floors planned as firm ones, NaN rewards, loops that ignored Ctrl-C, allocations before
the check and messages that blamed the wrong argument (with two properties: any NaN or infinite
reward is refused, and any loop that can run long stops within 2 s of Ctrl-C).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from fractions import Fraction
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from helpers import interruptible
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import crawlerlib
from crawlerlib import CrawlerMDP, agents, classic, hpo, metrics, planning, stats, widgets
from crawlerlib.agents import schedules, world_model
from crawlerlib.course import claims
from crawlerlib.gym_env import CrawlerEnv
from crawlerlib.planning import stochastic


class Tables:
    def __init__(self, T, R, start=0):
        self.T, self.R, self.start = T, R, start


@pytest.fixture(scope="module")
def small():
    return CrawlerMDP(9, 13)


def test_r_max_refuses_next_states_outside_the_table_instead_of_crashing(small):
    T = np.array(small.T)
    T[0, 0] = small.n_states + 5  # once a segfault: the kernel indexed past the end
    with pytest.raises(ValueError, match="next states must lie in"):
        agents.r_max(Tables(T, small.R), budget=100, seeds=[0])


def test_value_iteration_refuses_a_nan_warm_start(small):
    with pytest.raises(ValueError, match="V0"):  # once "converged" in one sweep to NaN
        planning.value_iteration(small, V0=np.full(small.n_states, np.nan))


def test_empirical_model_refuses_fractional_states_and_a_start_outside(small):
    with pytest.raises(ValueError, match="states"):  # once truncated 0.5 to 0
        planning.empirical_model([0.5], [0], [1], [0.0], n_states=small.n_states)
    with pytest.raises(ValueError, match="start"):
        planning.empirical_model([0], [0], [1], [0.0], n_states=small.n_states, start=small.n_states)


def test_a_bool_is_not_a_seed(small):
    with pytest.raises(ValueError, match="seeds"):  # once taken as seeds 0 and 1
        agents.q_learning(small, 100, seeds=[0, True])


@pytest.mark.parametrize("call", [
    lambda m: agents.q_learning(m, budget=10**12, seeds=[0]),
    lambda m: agents.q_learning(m, budget=10**7, seeds=range(5), record_every=1),
    lambda m: agents.r_max(m, budget=10**11, seeds=[0]),
    lambda m: agents.dqn(m, budget=10**11, seeds=[0]),
    lambda m: planning.rollout(m, np.zeros(m.n_states, dtype=int), steps=10**12),
    lambda m: CrawlerMDP(10_000, 10_000),
])
def test_sizes_beyond_memory_are_refused_before_allocating(small, call):
    with pytest.raises(ValueError, match="GiB|invalid"):  # once a MemoryError, or the machine swapping
        call(small)


def _crawler(*args):
    return subprocess.run([sys.executable, "-m", "crawlerlib.cli", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args", [
    ["train", "q-learning", "--budget", str(10**12)],
    ["train", "q-learning", "--seeds", str(10**9)],
    ["train", "r-max", "--m", str(10**12), "--budget", "1000"],
    ["solve", "--n-arm", str(10**7)],
    ["solve", "--n-arm", "1"],
    ["train", "q-learning", "--alpha", "nan"],
    ["train", "q-learning", "--budget", "abc"],
])
def test_the_command_line_answers_in_one_line_never_a_traceback(args):
    out = _crawler(*args)
    assert out.returncode != 0
    assert "Traceback" not in out.stderr, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1, out.stderr


def test_import_crawlerlib_registers_the_gymnasium_environments():
    gymnasium.register_envs(crawlerlib)  # the Gymnasium 1.x idiom works too
    env = gymnasium.make("crawlerlib/Crawler-v0")
    observation, _ = env.reset(seed=0)
    assert observation == CrawlerMDP().start
    env.close()


def test_gym_options_and_actions_are_checked_not_coerced():
    env = CrawlerEnv(9, 13)
    with pytest.raises(ValueError, match="random_start"):  # once "false" counted as True
        env.reset(options={"random_start": "false"})
    with pytest.raises(ValueError, match="option"):
        env.reset(options={"random_strat": True})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):  # once True was action 1
        env.step(True)


# --- Ctrl-C ---------------------------------------------------------------------------------------

# name → (a short call of the same code, which compiles it or loads it from numba's cache; the long run).
# The short call matters on a fresh clone: a signal that arrives while LLVM compiles is handled only
# when the compilation returns, seconds later, which is not what this test is about.
LONG_RUNS = {
    "q_learning": ("agents.q_learning(mdp, budget=2000, seeds=[0], exploration='boltzmann', tau=0.5)",
                   "agents.q_learning(mdp, budget=200_000_000, seeds=[0], exploration='boltzmann', tau=0.5)"),
    "dyna_q": ("agents.dyna_q(mdp, budget=10, seeds=[0])",
               "agents.dyna_q(mdp, budget=100_000, seeds=[0, 1], n_planning=1_000_000)"),
    "r_max": ("agents.r_max(mdp, budget=10, seeds=[0])",
              "agents.r_max(mdp, budget=100_000, seeds=[0], sweeps=10_000_000, tol=0.0)"),
    "dqn": ("agents.dqn(mdp, budget=600, seeds=[0], warmup=100)", "agents.dqn(mdp, budget=10_000_000, seeds=[0, 1])"),
    "sweep": ("hpo.sweep(mdp, [dict(budget=2000, exploration='boltzmann', tau=0.5)], seeds=[0], progress=False)",
              "hpo.sweep(mdp, [dict(budget=50_000_000, exploration='boltzmann', tau=0.5)] * 4, seeds=[0, 1], progress=False)"),
    "classic_q_learning": ("classic.q_learning('Acrobot-v1', 1, seeds=[0])",
                           "classic.q_learning('Acrobot-v1', 1_000_000, seeds=[0, 1])"),
    # the in-class cells of acts 5 and 6 and of appendices A2 and A3
    "bayes_opt": ("hpo.bayes_opt(lambda p: agents.q_learning(mdp, 2000, seeds=[0], alpha=p['a']).rewards.mean(), "
                  "{'a': (0.1, 1.0)}, n_init=2, n_iter=1)",
                  "hpo.bayes_opt(lambda p: agents.q_learning(mdp, 100_000_000, seeds=[0, 1], alpha=p['a']).rewards.mean(), "
                  "{'a': (0.1, 1.0)}, n_init=3, n_iter=3)"),
    "pbt_runs": ("hpo.pbt_runs(mdp, 'pure', seeds=[0], members=4, budget=2_000, interval=1_000)",
                 "hpo.pbt_runs(mdp, 'pure', seeds=[0, 1, 2, 3], members=16, budget=50_000_000, interval=5_000)"),
    "ppo": ("agents.ppo(mdp, 512, seeds=[0])", "agents.ppo(mdp, 100_000_000, seeds=[0, 1])"),
    "world_model": ("world_model.model_based(mdp, 3000, [0], use='dyna', round_steps=3000, fit_steps=20)",
                    "world_model.model_based(mdp, 10_000_000, [0, 1], use='dyna', round_steps=3000, fit_steps=200)"),
    # issue 31: 10^10 imagined updates in one compiled call once ignored Ctrl-C (all its arguments in range)
    "world_model_imagined": ("world_model.model_based(CrawlerMDP(9, 13), 200, [0], use='dyna', round_steps=100, fit_steps=1)",
                             "world_model.model_based(CrawlerMDP(9, 13), 10**6, [0], use='dyna', imagined=10_000, "
                             "round_steps=10**6, fit_steps=1)"),
    "value_iteration": ("planning.value_iteration(mdp, max_iter=2)",
                        "planning.value_iteration(mdp, gamma=1 - 1e-12, tol=1e-300, max_iter=10**15)"),
}


@pytest.mark.parametrize("name", sorted(LONG_RUNS))
def test_ctrl_c_stops_a_long_run_within_two_seconds(name):
    short, long = LONG_RUNS[name]
    script = textwrap.dedent(f"""
        import sys
        from crawlerlib import CrawlerMDP, agents, classic, hpo, planning
        from crawlerlib.agents import world_model
        mdp = CrawlerMDP()
        {short}
        print("started", flush=True)
        try:
            {long}
        except KeyboardInterrupt:
            print("stopped", flush=True)
            raise
        print("finished", flush=True)
    """)
    process = interruptible([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert process.stdout.readline().strip() == "started"
        time.sleep(1.0)  # well inside the long run
        assert process.poll() is None, "the run ended before it could be interrupted"
        sent = time.perf_counter()
        process.send_signal(signal.SIGINT)
        # the time until the run has stopped and raised; not the interpreter's exit after it, which takes
        # numpy's, scipy's and numba's teardown (0.2-0.3 s on this machine) and is no part of the run
        assert process.stdout.readline().strip() == "stopped"
        waited = time.perf_counter() - sent
        process.wait(timeout=10)
    finally:
        if process.poll() is None:
            process.kill()
    stderr = process.stderr.read()
    assert "KeyboardInterrupt" in stderr, stderr[-2000:]
    assert waited < 2.0, f"{name} took {waited:.2f} s to stop after Ctrl-C"


def test_ctrl_c_reaches_a_child_of_a_job_started_in_the_background():
    """A parent with SIGINT ignored (as ``bash scripts/test.sh &`` runs) still interrupts its child through
    ``helpers.interruptible``; a plain Popen child of the same parent ignores the signal (the bug it fixes)."""
    parent = textwrap.dedent(f"""
        import signal, subprocess, sys, time
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from helpers import interruptible
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        sleeper = [sys.executable, "-c", "import time; print('up', flush=True); time.sleep(30)"]
        for start in (interruptible, subprocess.Popen):
            child = start(sleeper, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            child.stdout.readline()
            child.send_signal(signal.SIGINT)
            try:
                child.wait(timeout=3)
                print("stopped", "KeyboardInterrupt" in child.stderr.read())
            except subprocess.TimeoutExpired:
                child.kill()
                print("ignored", False)
    """)
    done = subprocess.run([sys.executable, "-c", parent], capture_output=True, text=True, timeout=60)
    assert done.stdout.split() == ["stopped", "True", "ignored", "False"], done.stdout + done.stderr


def test_ctrl_c_on_the_command_line_exits_130_with_one_line():
    process = interruptible([sys.executable, "-m", "crawlerlib.cli", "train", "dyna-q", "--budget", "10000000",
                             "--n-planning", "1000", "--seeds", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        seen = _interrupt_once_the_bar_shows(process)
    finally:
        if process.poll() is None:
            process.kill()
    stderr = "".join(seen)
    assert process.returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr and stderr.strip().splitlines()[-1] == "crawler: interrupted"


def _interrupt_once_the_bar_shows(process) -> list:
    """Send SIGINT once the progress bar (on stderr) shows, however long imports and compiling took; the text seen."""
    seen, shown = [], threading.Event()

    def read_stderr():
        for chunk in iter(lambda: process.stderr.read(1), ""):
            seen.append(chunk)
            if chunk == "|":
                shown.set()

    reader = threading.Thread(target=read_stderr, daemon=True)
    reader.start()
    assert shown.wait(timeout=120), "".join(seen)[-2000:]
    time.sleep(0.5)  # training, bar open
    assert process.poll() is None, "".join(seen)[-2000:]
    process.send_signal(signal.SIGINT)
    process.wait(timeout=10)
    reader.join(timeout=10)
    return seen


# --- one registry, modules not shadowed -----------------------------------------------------------

def test_agent_modules_are_modules_and_agents_are_functions():
    import importlib
    from unittest import mock

    for module in ("qlearning", "deep_q", "rmax", "dyna", "prioritized", "world_model", "policy_gradient"):
        assert type(importlib.import_module(f"crawlerlib.agents.{module}")).__name__ == "module"
    for name, function in agents.REGISTRY.items():
        assert getattr(agents, name) is function and callable(function)
    with mock.patch("crawlerlib.agents.qlearning.run_all") as patched:  # patching by path reaches the module
        agents.q_learning(CrawlerMDP(3, 3), budget=10, seeds=[0])
    assert patched.called


def test_every_registered_agent_runs_through_a_method_and_is_summarized():
    from crawlerlib import experiments, metrics

    mdp = CrawlerMDP(9, 13)
    fast = {"dqn": dict(hidden=(4,), warmup=100), "dyna_q": dict(n_planning=2), "prioritized_sweeping": dict(n_planning=2),
            "model_based": dict(round_steps=1000, fit_steps=5)}
    methods = [experiments.Method(name, name, 2000, fast.get(name, {})) for name in agents.REGISTRY]
    runs = experiments.run_methods(mdp, methods, seeds=[0, 1])
    summaries = experiments.summarize_methods(mdp, methods, runs, planning.max_mean_cycle(mdp))
    assert [s.label for s in summaries] == list(agents.REGISTRY)
    for summary in summaries:
        assert summary.max_v.shape == (2,) and len(summary.t85) == 2
        assert np.allclose(summary.max_v, metrics.max_velocity(runs[summary.label].rewards))


def test_the_cli_and_sweeps_take_their_agents_from_the_registry():
    from crawlerlib import cli, hpo

    assert set(cli.AGENTS.values()) == set(agents.REGISTRY)
    with pytest.raises(ValueError, match="agent="):  # once passed the check, then failed
        hpo.sweep(CrawlerMDP(3, 3), [dict(budget=1000)], seeds=[0], agent="schedules", progress=False)


def test_an_unwritable_numba_cache_means_no_cache_and_one_warning_not_a_failed_import(tmp_path):
    script = ("import warnings, crawlerlib._numba as n; from crawlerlib import CrawlerMDP, agents; "
              "r = agents.q_learning(CrawlerMDP(3, 3), budget=10, seeds=[0]); print('cache', n.CACHE, r.rewards.shape)")
    env = {**__import__("os").environ, "NUMBA_CACHE_DIR": "/dev/null/cache"}  # under a file: cannot be made
    out = subprocess.run([sys.executable, "-W", "always", "-c", script], capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "cache False (1, 10)" in out.stdout
    assert out.stderr.count("without a compile cache") == 1, out.stderr


def test_a_child_process_uses_its_parents_cache_folder_not_one_inside_it(tmp_path):
    """A process that imported crawlerlib points NUMBA_CACHE_DIR at its version's folder; a child inherits that
    (a pytest worker's subprocesses, the notebooks' kernels) and must use the same folder, not nest a cold one in it."""
    import os

    script = "import os, crawlerlib._numba; print(os.environ['NUMBA_CACHE_DIR'])"
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    parent = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=120)
    folder = parent.stdout.strip()
    assert parent.returncode == 0 and Path(folder).parent == tmp_path, parent.stderr
    child = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                           env={**env, "NUMBA_CACHE_DIR": folder}, timeout=120)
    assert child.returncode == 0 and child.stdout.strip() == folder, child.stderr
    assert [p.name for p in tmp_path.rglob("crawlerlib-*")] == [Path(folder).name]


# --- issue 31: no silent wrong answers, no loop that ignores Ctrl-C, no allocation before the check ---------------

SLIPPERY_9x13 = CrawlerMDP(9, 13, slip=0.3)


class Outcomes:
    """An MDP given by outcome tables (next states, probabilities, rewards of K outcomes per pair)."""

    def __init__(self, successors, probabilities, rewards, T=None, R=None):
        self.successors, self.probabilities, self.outcome_rewards = successors, probabilities, rewards
        self.T = np.asarray(successors)[:, :, 0] if T is None else T
        self.R = np.asarray(rewards)[:, :, 0] if R is None else R


def _deterministic_planners(mdp):
    n = mdp.n_states
    return {
        "value_iteration": lambda: planning.value_iteration(mdp),
        "max_mean_cycle": lambda: planning.max_mean_cycle(mdp),
        "greedy_policy": lambda: planning.greedy_policy(mdp, np.zeros(n)),
        "policy_values": lambda: planning.policy_values(mdp, np.zeros(n, dtype=int)),
        "limit_cycle": lambda: planning.limit_cycle(mdp, np.zeros(n, dtype=int)),
        "rollout": lambda: planning.rollout(mdp, np.zeros(n, dtype=int), 10),
    }


@pytest.mark.parametrize("name", sorted(_deterministic_planners(SLIPPERY_9x13)))
def test_the_deterministic_planners_refuse_a_slippery_floor_and_say_what_to_use(name):
    with pytest.raises(ValueError, match="planning.stochastic") as error:  # once planned as if the floor were firm
        _deterministic_planners(SLIPPERY_9x13)[name]()
    assert "mdp" in str(error.value)
    firm = CrawlerMDP(9, 13, slip=0.0)  # slip 0 is the firm floor: every planner still answers
    _deterministic_planners(firm)[name]()


def test_greedy_velocity_answers_for_a_slippery_floor_with_the_slips_taken_into_account():
    gain = planning.average_reward(SLIPPERY_9x13, tol=1e-12)  # once planned as if the floor were firm
    optimal = np.eye(4)[gain.policy]  # a Q-table whose greedy policy is the gain-optimal one, no ties
    assert metrics.greedy_velocity(SLIPPERY_9x13, optimal) == pytest.approx(gain.gain, abs=1e-8)
    runs = agents.q_learning(SLIPPERY_9x13, 5000, [0, 1])
    both = metrics.greedy_velocity(SLIPPERY_9x13, runs.Q)
    assert both.shape == (2,) and (both <= gain.gain + 1e-9).all()  # no policy beats the optimal gain
    zeros = np.zeros((SLIPPERY_9x13.n_states, 4))  # every action tied: the uniformly random walk, with slips
    assert metrics.greedy_velocity(SLIPPERY_9x13, zeros) == pytest.approx(0.0, abs=1e-9)  # a reversible walk gets nowhere


def test_the_firm_floor_keeps_its_optimum_and_the_slippery_one_gets_its_own():
    firm = planning.max_mean_cycle(CrawlerMDP(9, 13))
    assert firm == pytest.approx(3.465909, abs=1e-6)  # the issue's number: what the slippery floor was once given
    assert planning.average_reward(SLIPPERY_9x13).gain < firm


def test_outcome_tables_with_several_outcomes_are_stochastic_and_one_outcome_is_not():
    nxt, prob, rew = stochastic.outcome_tables(SLIPPERY_9x13)
    assert stochastic.is_stochastic(SLIPPERY_9x13) and stochastic.is_stochastic(Outcomes(nxt, prob, rew))
    assert not stochastic.is_stochastic(CrawlerMDP(9, 13)) and not stochastic.is_stochastic(Outcomes(nxt[:, :, :1], prob[:, :, :1] * 0 + 1,
                                                                                                  rew[:, :, :1]))
    # two outcomes of which only one is possible, or two equal outcomes: one outcome per move
    assert not stochastic.is_stochastic(Outcomes(nxt, np.stack([np.ones(nxt.shape[:2]), np.zeros(nxt.shape[:2])], axis=2), rew))
    assert not stochastic.is_stochastic(Outcomes(np.repeat(nxt[:, :, :1], 2, axis=2), prob, np.repeat(rew[:, :, :1], 2, axis=2)))


@pytest.mark.parametrize("what, change, blame", [
    ("a NaN reward", lambda n, p, r: (n, p, np.where(np.arange(r.size).reshape(r.shape) == 5, np.nan, r)), "outcome_rewards"),
    ("an infinite reward", lambda n, p, r: (n, p, np.where(np.arange(r.size).reshape(r.shape) == 7, np.inf, r)), "outcome_rewards"),
    ("successors of 1.7", lambda n, p, r: (n + 0.7, p, r), "successors"),
    ("K = 0", lambda n, p, r: (n[:, :, :0], p[:, :, :0], r[:, :, :0]), "K >= 1"),
])
def test_the_stochastic_planners_refuse_bad_outcome_tables_before_solving(what, change, blame):
    bad = Outcomes(*change(*stochastic.outcome_tables(SLIPPERY_9x13)), T=SLIPPERY_9x13.T, R=SLIPPERY_9x13.R)
    policy = np.zeros(SLIPPERY_9x13.n_states, dtype=int)
    for solve in (stochastic.expected_value_iteration, stochastic.average_reward, lambda m: stochastic.policy_values_exact(m, policy)):
        with pytest.raises(ValueError, match=blame) as error:  # once [nan nan nan], truncated to 1, NumPy's error, or max_iter
            solve(bad)
        assert "max_iter" not in str(error.value)


def _chain(successors, rewards):
    successors, rewards = np.asarray(successors)[:, :, None], np.asarray(rewards, dtype=float)[:, :, None]
    return Outcomes(successors, np.ones(successors.shape), rewards)


def test_average_reward_refuses_a_multichain_mdp_at_once_and_takes_a_weakly_communicating_one():
    two_traps = _chain([[0, 0], [1, 1], [0, 1]], [[0, 0], [1, 1], [0, 0]])  # states 0 and 1 absorbing
    with pytest.raises(ValueError, match="closed classes") as error:  # once "max_iter=200000 ... (raise it)" after seconds
        stochastic.average_reward(two_traps)
    assert "max_iter" not in str(error.value) and "communicating" in str(error.value)
    lingering = _chain([[0, 0], [1, 0], [2, 0]], [[0, 0], [1, 0], [1, 0]])  # 1 and 2 can stay put for ever, paying 1
    with pytest.raises(ValueError, match="stay for ever"):
        stochastic.average_reward(lingering)
    # state 0 leaves for the cycle 1 → 2 → 1 whatever it does: transient under every policy, one gain
    transient = _chain([[1, 2], [2, 2], [1, 1]], [[5, 5], [1, 0], [0, 3]])
    assert stochastic.average_reward(transient, tol=1e-12).gain == pytest.approx(2.0, abs=1e-9)  # (1 + 3) / 2


def test_average_reward_refuses_tau_one_which_cannot_converge_on_a_periodic_chain():
    with pytest.raises(ValueError, match=r"tau=1.0 is invalid: expected a finite number in \(0.0, 1.0\)"):
        stochastic.average_reward(SLIPPERY_9x13, tau=1.0)


def test_ppo_and_reinforce_refuse_step_sizes_that_diverge_instead_of_returning_nan():
    mdp = CrawlerMDP(9, 13)
    with pytest.raises(ValueError, match="value_lr=1e[+]300 is invalid: the value weights diverged"):  # once an all-NaN table
        agents.ppo(mdp, 2000, [0], value_lr=1e300)
    with pytest.raises(ValueError, match="baseline_lr"):
        agents.reinforce(mdp, 2000, [0], baseline_lr=1e300)


def test_the_policy_gradients_take_a_budget_shorter_than_their_horizon():
    mdp = CrawlerMDP(9, 13)  # once "horizon=200 is invalid: expected an integer in [2, 100]", a default never given
    short = agents.reinforce(mdp, 100, [0])
    assert short.rewards.shape == (1, 100) and np.isfinite(short.Q).all()
    assert agents.ppo(mdp, 100, [0]).rewards.shape == (1, 100)
    # a horizon longer than the budget is one segment of the budget: the run of a horizon equal to it
    assert np.array_equal(agents.ppo(mdp, 100, [0], horizon=10**6).rewards, agents.ppo(mdp, 100, [0], horizon=100).rewards)


def test_the_policy_gradients_on_a_large_crawler_keep_their_features_sparse_instead_of_allocating_them():
    big = CrawlerMDP(300, 300)  # once "Unable to allocate 60.3 GiB": one-hot features built dense before the check
    runs = agents.reinforce(big, 400, [0])
    assert runs.Q.shape == (1, 90_000, 4) and np.isfinite(runs.Q).all()
    with pytest.raises(ValueError, match="features"):
        agents.policy_gradient.policy_features(big, "one_hot")  # 60 GiB as a dense array: refused, not allocated


@pytest.mark.parametrize("call, blame", [
    (lambda: agents.model_based(CrawlerMDP(9, 13), 1000, range(8), hidden=(4096, 4096), batch=100_000), "batch"),
    (lambda: stats.bootstrap_interval([1.0, 2.0], n_boot=10**9), "n_boot"),
    (lambda: stats.bootstrap_groups([[1.0, 2.0]], np.median, n_boot=10**9), "n_boot"),
    (lambda: agents.model_based(CrawlerMDP(9, 13), 1000, [0], lr=1e30), "lr"),
    (lambda: agents.model_based(CrawlerMDP(9, 13), 1000, [0], hidden=16), "hidden"),
    (lambda: agents.model_based(planning.empirical_model([0], [0], [1], [0.0], n_states=117, start=0), 1000, [0]), "n_arm"),
    (lambda: agents.dqn(CrawlerMDP(3, 3), 100, [0], dtype=np.int32), "dtype"),
    (lambda: hpo.sweep(CrawlerMDP(3, 3), [dict(budget=1000, seeds=[0, 1])], seeds=[0], progress=False), "seeds"),
    (lambda: agents.r_max(CrawlerMDP(3, 3), 100, [0], optimistic_reward=1e307), "optimistic_reward"),
    (lambda: classic.step("Acrobot-v1", [1e15, 0, 0, 0], 1), r"state\[0\]"),
    (lambda: classic.step("Acrobot-v1", [1e300, 0, 0, 0], 1), r"state\[0\]"),
    (lambda: classic.greedy_returns("MountainCar-v0", np.zeros((1, 4, 3)), 2, seed=None), "seed"),
    (lambda: classic.greedy_returns("MountainCar-v0", np.zeros((1, 4, 3)), 2, seed=2**64), "seed"),
    (lambda: classic.greedy_returns("MountainCar-v0", np.zeros((1, 4, 3)), 2, seed=1.5), "seed"),
    (lambda: CrawlerMDP(9, 13, slip=0.1).step(0, 0, rng="abc"), "rng"),
    (lambda: schedules.linear(1.0, 0.0, 10)(-10), "t"),
    (lambda: schedules.linear(1.0, 0.0, 10)(2.5), "t"),
    (lambda: hpo.evolve_band(lambda x: np.full(len(x), np.nan), 1.0, 10.0), "score"),
    (lambda: hpo.evolve_band(lambda x: x[:-1], 1.0, 10.0), "score"),
])
def test_each_call_of_the_issue_is_refused_by_name_before_it_computes(call, blame):
    previous = signal.signal(signal.SIGALRM, _took_too_long)
    signal.alarm(20)  # a refusal comes before the work: never the whole run, never a hang
    try:
        with pytest.raises(ValueError, match=blame):
            call()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _took_too_long(signum, frame):
    raise TimeoutError("the call was not refused within 20 s: it started the computation")


def test_a_world_model_that_diverges_blames_lr_not_the_tables():
    model = world_model.WorldModel(CrawlerMDP(5, 7), [0], hidden=(4,))
    layers = model.params if hasattr(model, "params") else model.mlp.params  # (the jitted fit of issue 26 keeps them flat)
    layers[0][...] = np.nan  # what a huge step size does to the weights
    with pytest.raises(ValueError, match="lr=0.003 is invalid: the world model.s training diverged"):
        model.tables()


def test_world_model_data_is_checked_before_the_model_indexes_it():
    model = world_model.WorldModel(CrawlerMDP(3, 3), [0], hidden=(4,))
    targets = np.zeros((1, 2, 3))
    with pytest.raises(ValueError, match="pairs"):  # once an IndexError
        model.fit(np.array([[0, 36]]), targets, [2], 1, 2, [np.random.default_rng(0)])


@pytest.mark.parametrize("steps, batch", [(-1, 4), (2, 0)])
def test_world_model_fit_refuses_a_negative_step_count_and_an_empty_batch(steps, batch):
    model = world_model.WorldModel(CrawlerMDP(3, 3), [0], hidden=(4,))
    pairs, targets = np.zeros((1, 2), dtype=int), np.zeros((1, 2, 3))
    with pytest.raises(ValueError, match="steps" if steps < 0 else "batch"):  # once 0.0, and a ZeroDivisionError
        model.fit(pairs, targets, [2], steps, batch, [np.random.default_rng(0)])


def test_model_errors_refuse_nan_predictions_and_a_share_for_a_bool():
    mdp = CrawlerMDP(3, 3)
    seen = np.ones(mdp.T.shape, dtype=bool)
    with pytest.raises(ValueError, match="R_hat"):  # once a NaN RMSE
        world_model.model_errors(mdp, mdp.T, np.full(mdp.T.shape, np.nan), seen)
    with pytest.raises(ValueError, match="seen"):  # once 0.5 counted as True
        world_model.model_errors(mdp, mdp.T, mdp.R, np.full(mdp.T.shape, 0.5))
    assert world_model.model_errors(mdp, mdp.T, mdp.R, seen)["reward_rmse_seen"] == 0.0


def test_the_r_max_helpers_take_only_r_max_runs_and_their_own_indices():
    mdp = CrawlerMDP(3, 3)
    rmax, q = agents.r_max(mdp, 200, [0, 1]), agents.q_learning(mdp, 200, [0, 1])
    for helper in (agents.learned_transitions, agents.optimistic_model, lambda runs, k=0: agents.model_mismatches(runs, mdp, k)):
        with pytest.raises(ValueError, match="runs"):  # once KeyError 'outcomes'
            helper(q)
        for k in (-1, 2, True, 0.5):  # once -1 was the last run, 2 an IndexError
            with pytest.raises(ValueError, match="k="):
                helper(rmax, k)
        helper(rmax, 1)


def test_claims_refuse_what_once_passed_or_crashed(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    for low, high in ((np.inf, np.inf), (-np.inf, -np.inf), (-np.inf, np.inf)):  # bands no finite value can pass or fail
        with pytest.raises(ValueError, match="low"):
            claims.between("x", 1.0, low, high)
    with pytest.raises(ValueError, match="threshold"):  # once a TypeError from formatting '0'
        claims.at_least("x", 1.0, "0")
    with pytest.raises(ValueError, match="ci"):  # once the reversed interval was hidden in the widened one
        stats.grid_optimum([1, 2, 3], 1, (5.0, 0.5))
    with pytest.raises(ValueError, match="ci"):  # once an unpacking error
        stats.grid_optimum([1, 2, 3], 1, (0, 1, 2))
    with pytest.raises(ValueError, match="b="):  # once (inf, inf, inf)
        stats.ratio_of(1.0, 1e-320)
    with pytest.raises(ValueError, match="statistic"):  # once (nan, nan, nan)
        stats.bootstrap_interval([1.0, 2.0], lambda v, axis=None: np.full(np.shape(v)[:-1], np.nan))
    with pytest.raises(ValueError, match="statistic"):
        stats.bootstrap_groups([[1.0, 2.0]], lambda a: np.nan)
    for act in ("three", -1, np.nan, True, 3.0):  # once accepted, and save() wrote the key 'three'
        with pytest.raises(ValueError, match="act"):
            claims.ClaimCheck(act, "t")
    check = claims.ClaimCheck(3, "First contact")
    part = claims.at_least("x", 1.0, 0.0)
    for claim_id in (None, 31, ""):
        with pytest.raises(ValueError, match="claim_id"):
            check.add(claim_id, "c", 1, part, setup="s")
    with pytest.raises(ValueError, match="holds"):  # once 'False' counted as true
        check.by_construction("C3.9", "c", 1, 1, holds="False", setup="s", quote="q")
    with pytest.raises(ValueError, match="parts"):  # once a TypeError
        check.add("C3.1", "c", 1, None, setup="s", quote="q")
    check.add("C3.1", "c", 1, part, setup="s", quote="q")
    for verdicts in (None, ["holds"]):  # once a TypeError and an AttributeError
        with pytest.raises(ValueError, match="verdicts"):
            check.expect(verdicts)
    check.expect({"C3.1": "holds"})
    assert check.save().exists() and list(claims.load_registry()) == ["3"]


def test_a_fraction_is_a_slip_and_seeds_beyond_int64_are_refused():
    assert CrawlerMDP(3, 3, slip=Fraction(1, 4)).slip == 0.25  # once a TypeError from isfinite
    with pytest.raises(ValueError, match="seeds"):  # once an OverflowError from len(range(2**63))
        agents.q_learning(CrawlerMDP(3, 3), 10, range(2**63 + 1))


def test_the_environment_settings_are_refused_by_name(monkeypatch):
    from crawlerlib import parallel

    for bad in ("1e3", "0", "-2", "two", "100000"):
        monkeypatch.setenv("CRAWLERLIB_WORKERS", bad)
        with pytest.raises(ValueError, match=f"CRAWLERLIB_WORKERS='{bad}' is invalid"):  # once "invalid literal for int()"
            parallel.default_workers()
        with pytest.raises(ValueError, match="CRAWLERLIB_WORKERS"):
            agents.q_learning(CrawlerMDP(3, 3), 10, [0])
    monkeypatch.setenv("CRAWLERLIB_WORKERS", "3")
    assert parallel.default_workers() == 3


def test_numba_s_thread_setting_is_refused_by_name_not_a_numba_traceback_at_import():
    script = ("import crawlerlib; from crawlerlib import CrawlerMDP, agents, planning; planning.value_iteration(CrawlerMDP(3, 3))\n"
              "try:\n    agents.q_learning(CrawlerMDP(3, 3), 10, [0])\nexcept ValueError as error:\n    print(error)")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                         env={**os.environ, "NUMBA_NUM_THREADS": "0"})
    assert out.returncode == 0, out.stderr[-2000:]
    assert "NUMBA_NUM_THREADS='0' is invalid: expected a positive integer" in out.stdout


@pytest.mark.parametrize("args, env, message", [
    (["train", "q-learning", "--seeds", "9223372036854775808"], {}, "--seeds"),  # once an OverflowError's text
    (["train", "q-learning", "--budget", "2000"], {"CRAWLERLIB_WORKERS": "1e3"}, "CRAWLERLIB_WORKERS='1e3'"),
    (["train", "q-learning", "--budget", "2000"], {"NUMBA_NUM_THREADS": "0"}, "NUMBA_NUM_THREADS='0'"),  # once a traceback
    (["train", "q-learning", "--alpha", "inf", "--budget", "2000"], {}, r"alpha=inf is invalid: expected a finite number in (0.0, 1.0]"),
    (["train", "reinforce", "--horizon", "1", "--budget", "2000"], {}, "horizon=1"),
])
def test_the_command_line_refuses_bad_settings_in_one_line_with_exit_2(args, env, message):
    out = subprocess.run([sys.executable, "-m", "crawlerlib.cli", *args, "--n-arm", "3", "--n-hand", "3"], capture_output=True,
                         text=True, timeout=120, env={**os.environ, **env})
    assert out.returncode == 2, out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and message in out.stderr, out.stderr


def test_the_command_line_passes_the_horizon_to_the_policy_gradients():
    out = subprocess.run([sys.executable, "-m", "crawlerlib.cli", "train", "reinforce", "--horizon", "50", "--budget", "1000",
                          "--seeds", "1", "--n-arm", "3", "--n-hand", "3"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "reinforce on the 3 x 3 crawler" in out.stdout


@pytest.mark.parametrize("agent", ["reinforce", "ppo", "model-based"])
def test_ctrl_c_on_the_command_line_closes_the_progress_bar_before_its_line(agent):
    process = interruptible([sys.executable, "-m", "crawlerlib.cli", "train", agent, "--budget", "100000000", "--seeds", "1",
                             "--n-arm", "9", "--n-hand", "13"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        seen = _interrupt_once_the_bar_shows(process)
    finally:
        if process.poll() is None:
            process.kill()
    stderr = "".join(seen)
    assert process.returncode == 130, stderr[-2000:]
    # once the bar was left open and the message landed on its line ("ppo: 3%|...| crawler: interrupted")
    assert stderr.strip().splitlines()[-1] == "crawler: interrupted", repr(stderr[-300:])


# any NaN or infinite reward, wherever it is, is refused by every function that reads the rewards

_FIRM = CrawlerMDP(3, 3)
_READERS = {
    "value_iteration": planning.value_iteration,
    "max_mean_cycle": planning.max_mean_cycle,
    "expected_value_iteration": stochastic.expected_value_iteration,
    "average_reward": stochastic.average_reward,
    "greedy_policy": lambda mdp: planning.greedy_policy(mdp, np.zeros(9)),
    "policy_values": lambda mdp: planning.policy_values(mdp, np.zeros(9, dtype=int)),
    "policy_values_exact": lambda mdp: stochastic.policy_values_exact(mdp, np.zeros(9, dtype=int)),
    "limit_cycle": lambda mdp: planning.limit_cycle(mdp, np.zeros(9, dtype=int), start=0),
    "rollout": lambda mdp: planning.rollout(mdp, np.zeros(9, dtype=int), 10, start=0),
    "greedy_velocity": lambda mdp: metrics.greedy_velocity(mdp, np.zeros((9, 4))),
    "q_learning": lambda mdp: agents.q_learning(mdp, 10, [0]),
    "dyna_q": lambda mdp: agents.dyna_q(mdp, 10, [0]),
    "prioritized_sweeping": lambda mdp: agents.prioritized_sweeping(mdp, 10, [0]),
    "r_max": lambda mdp: agents.r_max(mdp, 10, [0]),
    "replay_q_learning": lambda mdp: agents.replay_q_learning(mdp, 10, [0], warmup=5),
    "dqn": lambda mdp: agents.dqn(mdp, 10, [0], features="one_hot", hidden=(4,), warmup=5),
    "reinforce": lambda mdp: agents.reinforce(mdp, 10, [0], horizon=5),
    "ppo": lambda mdp: agents.ppo(mdp, 10, [0], horizon=5),
    "sweep": lambda mdp: hpo.sweep(mdp, [dict(budget=1000)], seeds=[0], progress=False),
}
_OUTCOME_READERS = ("value_iteration", "max_mean_cycle", "expected_value_iteration", "average_reward", "greedy_policy",
                    "policy_values", "policy_values_exact", "limit_cycle", "rollout", "greedy_velocity")


@pytest.mark.parametrize("name", sorted(_READERS))
@settings(max_examples=12, deadline=None)
@given(s=st.integers(0, 8), a=st.integers(0, 3), k=st.integers(0, 1), bad=st.sampled_from([np.nan, np.inf, -np.inf]),
       in_outcomes=st.booleans())
def test_any_nan_or_infinite_reward_is_refused(name, s, a, k, bad, in_outcomes):
    nxt, prob, rew = stochastic.outcome_tables(CrawlerMDP(3, 3, slip=0.2))
    if in_outcomes and name in _OUTCOME_READERS:  # a slippery floor as outcome tables, one outcome's reward bad
        rew = rew.copy()
        rew[s, a, k] = bad
        mdp, blame = Outcomes(nxt, prob, rew, T=_FIRM.T, R=_FIRM.R), "outcome_rewards"
    else:
        R = _FIRM.R.copy()
        R[s, a] = bad
        mdp, blame = Tables(_FIRM.T, R, start=_FIRM.start), "mdp.R"
    with pytest.raises(ValueError, match=blame):
        _READERS[name](mdp)


# any loop that can run long stops within 2 s of Ctrl-C (in this process: SIGINT from a timer thread)

# name → (a short call that compiles or loads the kernels, the long run)
_STOP_FLAG_LOOPS = {
    "q_learning": (lambda m: agents.q_learning(m, 2000, [0], exploration="boltzmann", tau=0.5),
                   lambda m: agents.q_learning(m, 50_000_000, [0], exploration="boltzmann", tau=0.5)),
    "dyna_q": (lambda m: agents.dyna_q(m, 10, [0]), lambda m: agents.dyna_q(m, 100_000, [0], n_planning=1_000_000)),
    "r_max": (lambda m: agents.r_max(m, 10, [0]), lambda m: agents.r_max(m, 100_000, [0], sweeps=10_000_000, tol=0.0)),
    # the issue's call: 10^10 imagined updates after the first round
    "model_based_imagined": (lambda m: agents.model_based(CrawlerMDP(9, 13), 200, [0], use="dyna", round_steps=100, fit_steps=1),
                             lambda m: agents.model_based(CrawlerMDP(9, 13), 10**6, [0], use="dyna", imagined=10_000,
                                                          round_steps=10**6, fit_steps=1)),
    "model_based_real_steps": (lambda m: agents.model_based(CrawlerMDP(9, 13), 200, [0], round_steps=100, fit_steps=1),
                               lambda m: agents.model_based(CrawlerMDP(9, 13), 40_000_000, [0], epsilon=1.0,
                                                            round_steps=40_000_000, fit_steps=1)),
    "value_iteration": (lambda m: planning.value_iteration(m, max_iter=2),
                        lambda m: planning.value_iteration(m, gamma=1 - 1e-12, tol=1e-300, max_iter=10**15)),
    "bootstrap_groups": (lambda m: stats.bootstrap_groups([[1.0, 2.0]], np.median, n_boot=10),
                         lambda m: stats.bootstrap_groups([[1.0, 2.0, 3.0]], np.median, n_boot=stats.MAX_BOOT)),
    "classic_q_learning": (lambda m: classic.q_learning("Acrobot-v1", 1, seeds=[0]),
                           lambda m: classic.q_learning("Acrobot-v1", 1_000_000, seeds=[0])),
    "bandit_regret": (lambda m: widgets.bandits.cumulative_regret(widgets.bandits.testbed(), "Thompson", horizon=10, runs=2),
                      lambda m: widgets.bandits.cumulative_regret(widgets.bandits.testbed(), "Thompson", horizon=20_000_000, runs=2)),
    "random_walk": (lambda m: planning.random_walk(m, 10), lambda m: planning.random_walk(m, 30_000_000)),
}
_warmed = set()


@pytest.mark.parametrize("name", sorted(_STOP_FLAG_LOOPS))
@settings(max_examples=2, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(delay=st.floats(0.05, 0.5))
def test_any_stop_flag_loop_stops_within_two_seconds_of_ctrl_c(name, delay):
    short, long = _STOP_FLAG_LOOPS[name]
    mdp = CrawlerMDP()
    if name not in _warmed:
        short(mdp)
        _warmed.add(name)
    armed, sent = [False], []

    def handler(signum, frame):
        if armed[0]:
            raise KeyboardInterrupt

    def interrupt():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    previous = signal.signal(signal.SIGINT, handler)
    timer = threading.Timer(delay, interrupt)
    stopped = None
    try:
        armed[0] = True
        timer.start()
        long(mdp)
    except KeyboardInterrupt:
        stopped = time.perf_counter()
    finally:
        armed[0] = False
        timer.cancel()
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert stopped is not None, f"{name} finished before Ctrl-C"
    assert stopped - sent[0] < 2.0, f"{name} took {stopped - sent[0]:.2f} s to stop after Ctrl-C"


def test_the_loops_cut_into_short_calls_for_ctrl_c_compute_the_same_numbers(monkeypatch):
    import importlib

    mdp = CrawlerMDP(9, 13)

    def everything():
        vi = planning.value_iteration(mdp)
        runs = agents.model_based(mdp, 600, [0], use="dyna", round_steps=300, fit_steps=2, imagined=5)
        return (vi.V, vi.Q, vi.iterations, planning.max_mean_cycle(mdp), planning.rollout(mdp, vi.policy, 1000),
                *planning.random_walk(CrawlerMDP(9, 13, slip=0.2), 1000, seed=1), runs.rewards, runs.Q)

    whole = everything()
    for module, name in [("planning.value_iteration", "SWEEP_WORK"), ("planning.karp", "WALK_WORK"), ("planning.cycles", "ROLLOUT_CHUNK"),
                         ("planning.model", "WALK_CHUNK"), ("agents.world_model", "IMAGINED_CHUNK")]:
        monkeypatch.setattr(importlib.import_module(f"crawlerlib.{module}"), name, 7)  # a sweep, a row, 7 steps a call
    for a, b in zip(whole, everything(), strict=True):
        assert np.array_equal(a, b)
