"""Regression tests for inputs that once crashed, hung or misled, and for Ctrl-C.

Each case here was found probing the API as a careless user would (see also test_contract.py):
a segfault, runs that ignored Ctrl-C, NaN accepted as a warm start, a bool taken as a seed,
tracebacks from the command line, Gymnasium options read as truthy strings.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import gymnasium
import numpy as np
import pytest

import crawlerlib
from crawlerlib import CrawlerMDP, agents, planning
from crawlerlib.gym_env import CrawlerEnv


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
}


@pytest.mark.parametrize("name", sorted(LONG_RUNS))
def test_ctrl_c_stops_a_long_run_within_two_seconds(name):
    short, long = LONG_RUNS[name]
    script = textwrap.dedent(f"""
        import sys
        from crawlerlib import CrawlerMDP, agents, classic, hpo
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
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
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


def test_ctrl_c_on_the_command_line_exits_130_with_one_line():
    process = subprocess.Popen([sys.executable, "-m", "crawlerlib.cli", "train", "dyna-q", "--budget", "10000000",
                                "--n-planning", "1000", "--seeds", "2"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(6.0)  # imports and compiles, then trains
        assert process.poll() is None
        process.send_signal(signal.SIGINT)
        process.wait(timeout=10)
    finally:
        if process.poll() is None:
            process.kill()
    stderr = process.stderr.read()
    assert process.returncode == 130, stderr
    assert "Traceback" not in stderr and stderr.strip().splitlines()[-1] == "crawler: interrupted"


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
