"""The class challenge: the protocol, the splits, the harness's isolation and limits, the scores against
v*, determinism, the leaderboard under concurrent graders, the baselines and the reference agent.

Runs are short (the CS188 9 x 13 crawler, a few thousand steps, two seeds) so that each test takes a
second or two; the budgets the issue sets are measured by the bench, not asserted here.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, agents, challenge, metrics, physics, planning
from crawlerlib.challenge import harness, leaderboard, scoring
from crawlerlib.challenge.protocol import AgentFile
from crawlerlib.challenge.splits import Split, Variant
from crawlerlib.planning.chains import policy_velocity, tied_greedy_velocity

TINY = Variant("tiny 9x13", 9, 13, 0.0, 2000, (0, 1))
TINY_SPLIT = Split("test", (TINY,))
QUICK = challenge.Limits(wall_seconds=20, cpu_seconds=10, memory_mb=1024, startup_seconds=2, step_seconds=0.3,
                         output_bytes=20_000)
EXAMPLE = AgentFile.read(challenge.example_path())

AGENT = '''
import random


class Agent:
    def __init__(self, seed):
        self.rng = random.Random(seed)

    def act(self, state):
        {act}

    def observe(self, state, action, reward, next_state):
        {observe}


def make_agent(n_states, n_actions, seed):
    {make}
    return Agent(seed)
'''


def agent(act="return self.rng.randrange(4)", observe="pass", make="pass", name="test agent") -> AgentFile:
    return AgentFile.from_source(AGENT.format(act=act, observe=observe, make=make), name)


def in_process(source: str, mdp, budget: int, seed: int, info: dict | None = None) -> np.ndarray:
    """The same loop as the harness's, written here: the harness must give exactly these rewards."""
    namespace = {}
    exec(compile(source, "<agent>", "exec"), namespace)
    import random

    random.seed(seed)
    np.random.seed(seed % 2**32)
    a_ = namespace["make_agent"](mdp.n_states, 4, seed, **({"info": info} if info is not None else {}))
    slipped = harness.floor_slips(seed, budget, mdp.slip)
    s, out = mdp.start, np.empty(budget)
    for t in range(budget):
        a = a_.act(s)
        move = int(physics.SLIP_ACTION[a]) if slipped[t] else a
        s2, r = int(mdp.T[s, move]), float(mdp.R[s, move])
        a_.observe(s, a, r, s2)
        out[t], s = r, s2
    return out


# --- the protocol ------------------------------------------------------------------------------------

def test_an_agent_is_told_the_structure_and_nothing_measured():
    mdp = CrawlerMDP(9, 13, slip=0.1)
    info = challenge.agent_info(mdp, 5000)
    assert (info["n_arm"], info["n_hand"], info["budget"]) == (9, 13, 5000)
    assert info["deltas"] == physics.ACTION_DELTAS.tolist() and info["actions"] == list(physics.ACTION_NAMES)
    assert not {"T", "R", "v_star", "slip", "start"} & set(info)
    json.dumps(info)  # travels to the child as JSON


def test_agent_files_are_checked_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match="path="):
        AgentFile.read(tmp_path / "missing.py")
    (tmp_path / "agent.txt").write_text("x = 1")
    with pytest.raises(ValueError, match="path="):
        AgentFile.read(tmp_path / "agent.txt")
    (tmp_path / "latin1.py").write_bytes(b"# caf\xe9\n")
    with pytest.raises(ValueError, match="UTF-8"):
        AgentFile.read(tmp_path / "latin1.py")
    with pytest.raises(ValueError, match="name="):
        AgentFile.read(challenge.example_path(), name="two\nlines")
    with pytest.raises(ValueError, match="name="):
        challenge.bundled("../grader")
    assert EXAMPLE.name == "q_learning_example" and len(EXAMPLE.sha256) == 64


def test_the_example_agent_passes_and_matches_the_same_loop_run_here(small_mdp):
    outcome = harness.run(EXAMPLE, small_mdp, 3000, 7, QUICK)
    assert outcome.ok, outcome.reason
    expected = in_process(EXAMPLE.source, small_mdp, 3000, 7, challenge.agent_info(small_mdp, 3000))
    assert np.array_equal(outcome.rewards, expected)
    assert outcome.greedy.shape == (small_mdp.n_states, 4) and outcome.greedy.any(axis=1).all()


def test_a_slippery_floor_slips_from_the_seed_alone():
    mdp = CrawlerMDP(9, 13, slip=0.3)
    slips = harness.floor_slips(5, 20_000, 0.3)
    assert np.array_equal(slips, harness.floor_slips(5, 20_000, 0.3)) and abs(slips.mean() - 0.3) < 0.02
    assert not np.array_equal(slips, harness.floor_slips(6, 20_000, 0.3))
    source = agent().source
    outcome = harness.run(AgentFile.from_source(source, "random"), mdp, 2000, 5, QUICK)
    assert outcome.ok and np.array_equal(outcome.rewards, in_process(source, mdp, 2000, 5))


def test_a_gymnasium_style_agent_is_accepted(small_mdp):
    source = textwrap.dedent('''
        class Agent:
            def get_action(self, obs):
                return obs % 4

            def update(self, obs, action, reward, terminated, next_obs):
                assert terminated is False


        def make_agent(n_states, n_actions, seed):
            return Agent()
    ''')
    outcome = harness.run(AgentFile.from_source(source, "gym"), small_mdp, 2000, 0, QUICK)
    assert outcome.ok, outcome.reason
    assert outcome.greedy is None  # no greedy(): no greedy_v, and act() is not asked for one


# --- isolation and limits: every failure is a row with its reason ---------------------------------

FAILURES = {
    "exception": (dict(act="raise RuntimeError('boom')"), "exception", "RuntimeError: boom"),
    "invalid-action": (dict(act="return 7"), "invalid-action", "returned 7"),
    "invalid-type": (dict(act="return 'up'"), "invalid-action", "returned 'up'"),
    "hang": (dict(act="while True: pass"), "step-time", "budget of 0.3 s"),
    "hang, catching everything": (dict(act="try:\n            while True: pass\n        except BaseException:\n"
                                           "            return 0"), "step-time", "budget"),
    "slow observe": (dict(observe="import time; time.sleep(5)"), "step-time", "step 0"),
    "prints megabytes": (dict(act="print('x' * 100_000); return 0"), "output", "20,000 bytes"),
    "memory": (dict(act="self.x = bytearray(3 * 2**30); return 0"), "memory", "out of memory"),
    "segfault": (dict(act="import ctypes; ctypes.string_at(0); return 0"), "crashed", "SIGSEGV"),
    "sys.exit": (dict(act="import sys; sys.exit(3)"), "exception", "SystemExit"),
    "os._exit": (dict(act="import os; os._exit(0)"), "no-result", "status 0"),
    "slow start": (dict(make="import time; time.sleep(10)"), "startup-time", "make_agent"),
    "imports crawlerlib": (dict(make="import crawlerlib.mdp"), "exception", "not importable"),
}


@pytest.mark.parametrize("case", sorted(FAILURES))
def test_each_failure_gives_a_failed_outcome_with_its_reason(small_mdp, case):
    kwargs, kind, words = FAILURES[case]
    outcome = harness.run(agent(**kwargs), small_mdp, 2000, 0, QUICK)
    assert not outcome.ok and outcome.kind == kind, (outcome.kind, outcome.reason)
    assert words in outcome.reason


def test_the_cpu_and_wall_clock_limits_end_a_run(small_mdp):
    busy = agent(act="import time\n        t = time.process_time()\n        while time.process_time() - t < 2: pass\n"
                     "        return 0")
    cpu = harness.run(busy, small_mdp, 2000, 0, replace(QUICK, cpu_seconds=1, step_seconds=60))
    assert (cpu.ok, cpu.kind) == (False, "cpu-time") and "CPU-time limit of 1 s" in cpu.reason
    sleeper = agent(act="import time; time.sleep(60)")
    started = time.monotonic()
    wall = harness.run(sleeper, small_mdp, 2000, 0, replace(QUICK, wall_seconds=1.5, step_seconds=60))
    assert (wall.ok, wall.kind) == (False, "wall-time") and time.monotonic() - started < 5


@pytest.mark.parametrize("source, words", [
    ("x = 1", "no make_agent"),
    ("def make_agent(n_states, n_actions, seed):\n    return 42", "neither act() and observe()"),
    ("import no_such_module_anywhere", "failed to import"),
    (AGENT.format(act="return 0", observe="pass", make="pass") + "\nAgent.greedy = lambda self, s: 9\n", "greedy(0) returned 9"),
])
def test_a_file_that_does_not_meet_the_protocol_says_what_is_missing(small_mdp, source, words):
    outcome = harness.run(AgentFile.from_source(source, "broken"), small_mdp, 2000, 0, QUICK)
    assert not outcome.ok and words in outcome.reason


def test_a_failing_run_is_a_row_and_the_other_runs_carry_on():
    flaky = agent(make="if seed == 1:\n        raise ValueError('seed 1 is unlucky')")
    split = Split("test", (replace(TINY, seeds=(0, 1, 2)),))
    grading = challenge.grade(flaky, split, QUICK)
    assert [s.ok for s in grading.scores] == [True, False, True] and not grading.ok
    row = grading.row()
    assert row["status"] == "failed" and "seed 1 is unlucky" in row["failure"]
    assert "FAILED tiny 9x13 run 1" in grading.report()


def test_ctrl_c_stops_a_grading_within_two_seconds_and_leaves_no_run_behind(tmp_path):
    hanging = tmp_path / "hangs.py"
    hanging.write_text(AGENT.format(act="import time; time.sleep(3600)", observe="pass", make="pass"))
    script = textwrap.dedent(f"""
        from crawlerlib import challenge
        split = challenge.public_split(seeds=range(4))
        print("started", flush=True)
        challenge.grade({str(hanging)!r}, split, challenge.Limits(step_seconds=3600, wall_seconds=3600))
    """)
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert process.stdout.readline().strip() == "started"
        children, waiting_since = [], time.monotonic()
        while not children and time.monotonic() - waiting_since < 60:  # the runs' processes are up and hanging
            time.sleep(0.5)
            children = subprocess.run(["pgrep", "-P", str(process.pid), "-f", "_sandbox.py"],  # this grading's runs only
                                      capture_output=True, text=True).stdout.split()
        time.sleep(0.5)
        sent = time.perf_counter()
        process.send_signal(signal.SIGINT)
        process.wait(timeout=10)
        waited = time.perf_counter() - sent
    finally:
        if process.poll() is None:
            process.kill()
    assert "KeyboardInterrupt" in process.stderr.read() and waited < 2.0
    assert children, "no run was running"
    time.sleep(0.2)
    alive = [pid for pid in children if Path(f"/proc/{pid}").exists()]
    assert not alive, f"runs left behind: {alive}"


# --- splits ------------------------------------------------------------------------------------------

def test_the_public_split_is_fixed_and_a_practice_split_is_named_apart():
    split = challenge.public_split()
    assert split.name == "public" and split.public and split.variants[0].seeds == tuple(range(10))
    assert split.variants[0].budget == 30_000 and split.variants[0].v_star == planning.max_mean_cycle(CrawlerMDP())
    assert challenge.public_split(seeds=range(100, 103)).name != "public"


def test_the_heldout_split_comes_from_the_secret_and_cannot_be_had_without_it():
    a, again, b = (challenge.heldout_split(s) for s in ("class secret 1", "class secret 1", "class secret 2"))
    assert a == again and a.name != b.name
    assert all(set(x.seeds).isdisjoint(y.seeds) for x, y in zip(a.variants, b.variants))
    assert "class secret" not in repr(a) and a.secret_commitment in a.name and not a.public
    assert [(v.n_arm, v.n_hand, v.slip) for v in a.variants] == [(36, 52, 0.0), (9, 13, 0.0), (36, 52, 0.1)]
    assert not set(a.variants[0].seeds) & set(challenge.public_split().variants[0].seeds)
    with pytest.raises(ValueError, match="secret=<hidden>") as error:
        challenge.heldout_split("short")
    assert "short" not in str(error.value)  # a refused secret is not echoed
    slippery = a.variants[2]
    assert slippery.v_star == pytest.approx(planning.average_reward(CrawlerMDP(slip=0.1), tol=1e-10).gain)


def test_the_example_and_a_baseline_are_graded_on_a_heldout_split_whose_rows_keep_its_seeds_secret():
    split = challenge.heldout_split("a test secret", seeds_per_variant=1, budget=2000)
    for grading in (challenge.grade(EXAMPLE, split, QUICK), challenge.grade_baseline("baseline: Q-learning ε-greedy", split)):
        assert grading.ok and [s.variant for s in grading.summaries] == [v.name for v in split.variants]
        row = grading.row()
        assert row["split"] == split.name and all("seed" not in run for run in row["runs"])
        assert not any(str(seed) in json.dumps(row) for v in split.variants for seed in v.seeds)
    public = challenge.grade(EXAMPLE, replace(TINY_SPLIT, variants=(replace(TINY, seeds=(4,)),)), QUICK).row()
    assert public["runs"][0]["seed"] == 4  # a public split's seeds are published anyway


@pytest.mark.parametrize("kwargs, name", [(dict(budget=999), "budget="), (dict(n_arm=1), "n_arm="), (dict(slip=1.0), "slip="),
                                          (dict(seeds=()), "seeds="), (dict(name=""), "name=")])
def test_a_variant_checks_its_arguments(kwargs, name):
    with pytest.raises(ValueError, match=name):
        replace(TINY, **kwargs)


def test_the_grader_checks_its_arguments():
    with pytest.raises(ValueError, match="split="):
        challenge.grade(EXAMPLE, "public")
    with pytest.raises(ValueError, match="executor="):
        challenge.grade(EXAMPLE, TINY_SPLIT, executor="dask")
    with pytest.raises(ValueError, match="limits="):
        challenge.grade(EXAMPLE, TINY_SPLIT, limits=dict(wall_seconds=1))
    with pytest.raises(ValueError, match="memory_mb="):
        challenge.Limits(memory_mb=10)
    with pytest.raises(ValueError, match="step_seconds="):
        challenge.Limits(step_seconds=0)


# --- scores ------------------------------------------------------------------------------------------

def test_the_same_agent_and_split_give_the_same_scores():
    first, second = (challenge.grade(EXAMPLE, TINY_SPLIT, QUICK) for _ in range(2))
    strip = [replace(s, seconds=0.0, loop_seconds=None) for s in first.scores]
    assert strip == [replace(s, seconds=0.0, loop_seconds=None) for s in second.scores]
    assert first.summaries == second.summaries


def test_the_scores_are_the_course_metrics_of_the_run(small_mdp):
    v_star = planning.max_mean_cycle(small_mdp)
    optimal = planning.rollout(small_mdp, planning.value_iteration(small_mdp).policy, steps=2000)
    score = scoring.score_run(TINY, 0, 0, optimal, np.eye(4, dtype=bool)[planning.value_iteration(small_mdp).policy])
    assert score.t85 == metrics.steps_to_fraction(optimal, v_star) == 1000  # the window's floor
    assert score.max_v_pct == pytest.approx(100 * metrics.max_velocity(optimal) / v_star)
    assert score.greedy_pct == pytest.approx(100.0)
    idle = scoring.score_run(TINY, 1, 1, np.zeros(2000), np.ones((small_mdp.n_states, 4), dtype=bool))
    assert idle.t85 is None and idle.max_v_pct == 0.0
    summary = scoring.summarize(TINY, [score, idle])
    assert summary.score == float("inf") and summary.t85.high == 2001  # "never" is one step after the budget
    assert scoring.never_text(summary.t85.high, 2000) == "never"


def test_greedy_v_of_a_mask_is_the_course_greedy_v_with_its_tie_rule(small_mdp):
    runs = agents.q_learning(small_mdp, 4000, seeds=range(4))
    maximal = runs.Q == runs.Q.max(axis=2, keepdims=True)
    assert [scoring.greedy_velocity(TINY, m) for m in maximal] == list(metrics.greedy_velocity(small_mdp, runs.Q))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 3))
def test_policy_velocity_is_tied_greedy_velocity_on_a_firm_floor(seed, ties):
    mdp = CrawlerMDP(4, 5)
    rng = np.random.default_rng(seed)
    Q = rng.integers(0, 4 - ties + 2, size=mdp.T.shape).astype(float)  # small integers: many ties
    maximal = Q == Q.max(axis=1, keepdims=True)
    weights = maximal / maximal.sum(axis=1, keepdims=True)
    exact = tied_greedy_velocity(mdp.T, mdp.R, Q, mdp.start)
    assert policy_velocity(mdp.T[:, :, None], np.ones(mdp.T.shape + (1,)), mdp.R[:, :, None], weights,
                           mdp.start) == pytest.approx(exact, abs=1e-12)


def test_policy_velocity_of_the_gain_optimal_policy_is_the_optimal_gain():
    slippery = CrawlerMDP(9, 13, slip=0.2)
    best = planning.average_reward(slippery, tol=1e-12)
    weights = np.eye(4)[best.policy]
    assert policy_velocity(slippery.successors, slippery.probabilities, slippery.outcome_rewards, weights,
                           slippery.start) == pytest.approx(best.gain, abs=1e-8)


def _score(t85s, budget=2000, max_v=50.0):
    return [scoring.SeedScore("v", k, k, True, None, None, None, t, max_v, None, "", 0.0) for k, t in enumerate(t85s)]


@settings(max_examples=40, deadline=None)
@given(st.lists(st.one_of(st.none(), st.integers(1000, 2000)), min_size=1, max_size=8), st.integers(0, 7),
       st.integers(1, 500))
def test_a_slower_seed_never_improves_the_score(t85s, k, delay):
    variant = replace(TINY, seeds=tuple(range(len(t85s))))
    before = scoring.summarize(variant, _score(t85s))
    k %= len(t85s)
    slower = list(t85s)
    slower[k] = None if slower[k] is None or slower[k] + delay > 2000 else slower[k] + delay
    after = scoring.summarize(variant, _score(slower))
    assert after.score >= before.score and after.t85.median >= before.t85.median
    assert before.t85.low <= before.t85.median <= before.t85.high  # the score is never below the median


def test_the_ranking_is_decided_by_the_weakest_variant():
    fast = scoring.summarize(TINY, _score([1000, 1000]))
    slow = scoring.summarize(TINY, _score([1900, 1900]))
    never = scoring.summarize(TINY, _score([None, None], max_v=80.0))
    assert scoring.ranking_key([fast, slow]) == scoring.ranking_key([slow, fast]) > scoring.ranking_key([fast, fast])
    assert scoring.ranking_key([fast, never]) > scoring.ranking_key([slow, slow])


# --- the leaderboard -----------------------------------------------------------------------------

def _row(name, score, split="public", status="ok", sha="0" * 64, tiebreak=0.0):
    variant = dict(variant="v", budget=2000, score=score, t85=dict(median=1500.0, low=1200.0, high=score or 2001.0),
                   max_v_pct=dict(median=90.0, low=80.0, high=95.0), greedy_pct=None)
    return dict(name=name, kind="agent", sha256=sha, course_version="test", split=split, status=status, score=score,
                tiebreak=tiebreak, failure=None if status == "ok" else "v run 0: boom", variants=[variant], runs=[],
                wall_seconds=1.0, timestamp="2026-01-01T00:00:00+00:00")


APPENDER = """
import json, sys
from crawlerlib.challenge import leaderboard
path, writer, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
row = json.loads(sys.argv[4])
print("ready", flush=True)
sys.stdin.readline()  # every writer waits here, so that all of them append at once
for k in range(n):
    leaderboard.append(dict(row, name=f"writer {writer} row {k}", sha256=f"{writer:02d}{k:062d}", score=1000.0 + k), path)
"""


def test_concurrent_graders_lose_no_row(tmp_path):
    path = tmp_path / "board.jsonl"
    writers = [subprocess.Popen([sys.executable, "-c", APPENDER, str(path), str(w), "100", json.dumps(_row("x", 1.0))],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True) for w in range(4)]
    for w in writers:
        assert w.stdout.readline().strip() == "ready"
    for w in writers:
        w.stdin.write("go\n")
        w.stdin.flush()
    for w in writers:
        assert w.wait(60) == 0
    rows, bad = leaderboard.read(path)
    assert bad == 0 and len(rows) == 400
    assert {r["name"] for r in rows} == {f"writer {w} row {k}" for w in range(4) for k in range(100)}


def test_the_board_skips_a_torn_line_ranks_each_split_and_puts_failures_last(tmp_path):
    path = tmp_path / "board.jsonl"
    for row in (_row("slow", 1800.0), _row("fast", 1100.0, sha="1" * 64), _row("broken", None, status="failed", sha="2" * 64),
                _row("never", None, sha="3" * 64, tiebreak=40.0), _row("other split", 1000.0, split="heldout-x")):
        leaderboard.append(row, path)
    with open(path, "a") as f:
        f.write('{"name": "torn')
    leaderboard.append(_row("fast", 1050.0, sha="1" * 64), path)  # regraded: the latest row stands
    rows, bad = leaderboard.read(path)
    assert bad == 1 and len(rows) == 6
    board = leaderboard.ranked(rows)
    assert list(board) == ["public", "heldout-x"]
    assert [(rank, r["name"]) for rank, r in board["public"]] == [(1, "fast"), (2, "slow"), (3, "never"), (None, "broken")]
    assert board["public"][0][1]["score"] == 1050.0
    text = leaderboard.table(rows, "public")
    assert "heldout-x" not in text and "failed: v run 0: boom" in text and "never" in text
    assert leaderboard.markdown(rows).count("### Split") == 2
    with pytest.raises(ValueError, match="lacks"):
        leaderboard.append({"name": "x"}, path)


# --- baselines, the reference agent and the harness's own cost ---------------------------------------

def test_a_baseline_row_is_the_library_agent_scored_by_the_same_code(small_mdp):
    grading = challenge.grade_baseline("baseline: R-MAX tuned (R_max = 1)", TINY_SPLIT)
    runs = agents.r_max(small_mdp, 2000, seeds=[0, 1], optimistic_reward=1.0, m=1, sweeps=20, gamma=0.99)
    v_star = planning.max_mean_cycle(small_mdp)
    assert [s.t85 for s in grading.scores] == metrics.steps_to_fraction(runs.rewards, v_star)
    assert [s.greedy_pct for s in grading.scores] == pytest.approx(100 * metrics.greedy_velocity(small_mdp, runs.Q) / v_star)
    assert grading.row()["kind"] == "baseline"
    guaranteed = challenge.baselines.get("baseline: R-MAX guaranteed (R_max = max R)")
    assert guaranteed.settings(TINY)["optimistic_reward"] == small_mdp.R.max()
    with pytest.raises(ValueError, match="name="):
        challenge.grade_baseline("baseline: SARSA", TINY_SPLIT)


def test_the_reference_agent_learns_the_firm_and_the_slippery_crawler_fast():
    reference = AgentFile.read(challenge.bundled("reference"))
    split = Split("test", (TINY, Variant("tiny slippery", 9, 13, 0.1, 4000, (0, 1))))
    grading = challenge.grade(reference, split, QUICK)
    assert grading.ok, grading.report()
    firm, slippery = grading.summaries
    assert firm.t85.high <= 1200 and slippery.score < 4000
    assert all(s.greedy_pct > 85 for s in grading.scores)  # its final policy is within 15 % of the optimum


def test_the_harness_costs_little_per_step(small_mdp):
    cost = harness.harness_cost(small_mdp, budget=20_000)
    assert 0 < cost < 1e-4  # under 100 µs a step even on a loaded machine (the bench measures ~0.3 µs)


def test_the_command_line_grades_an_agent_and_prints_the_board(tmp_path):
    board = tmp_path / "board.jsonl"

    def crawler(*args, env=None):
        import os

        return subprocess.run([sys.executable, "-m", "crawlerlib.cli", "challenge", *args], capture_output=True, text=True,
                              timeout=300, env={**os.environ, **(env or {})})

    example = crawler("example")
    assert example.returncode == 0 and example.stdout == EXAMPLE.source
    mine = tmp_path / "my_agent.py"
    mine.write_text(example.stdout)
    run = crawler("run", str(mine), "--board", str(board), "--seeds", "2", "--budget", "2000")
    assert run.returncode == 0, run.stderr
    assert "my_agent on split public-0+2-2000: every run completed" in run.stdout and f"row added to {board}" in run.stdout
    shown = crawler("board", "--board", str(board))
    assert shown.returncode == 0 and "split public-0+2-2000" in shown.stdout and "my_agent" in shown.stdout
    broken = tmp_path / "broken.py"
    broken.write_text(AGENT.format(act="return 9", observe="pass", make="pass"))
    failed = crawler("run", str(broken), "--no-board", "--seeds", "2", "--budget", "2000")
    assert failed.returncode == 1 and "FAILED" in failed.stdout
    mixed = crawler("run", str(mine), "--split", "heldout", "--seeds", "2")
    assert mixed.returncode == 2 and "--seeds" in mixed.stderr
    secretless = crawler("run", str(mine), "--split", "heldout", env={"CRAWLER_CHALLENGE_SECRET": ""})
    assert secretless.returncode == 2 and len(secretless.stderr.strip().splitlines()) == 1
    assert "CRAWLER_CHALLENGE_SECRET" in secretless.stderr
