import subprocess
import sys

import pytest


def crawler(*args):
    return subprocess.run([sys.executable, "-m", "crawlerlib.cli", *args], capture_output=True, text=True, timeout=300)


def test_solve_prints_the_dp_facts():
    out = crawler("solve")
    assert out.returncode == 0
    assert "v* (Karp maximum mean cycle)  0.893494" in out.stdout
    assert "16 steps" in out.stdout and "steps to x = 500          559" in out.stdout


def test_solve_at_the_cs188_resolution():
    out = crawler("solve", "--n-arm", "9", "--n-hand", "13")
    assert out.returncode == 0 and "117 states" in out.stdout


@pytest.mark.parametrize("agent, extra", [("q-learning", []), ("dyna-q", ["--n-planning", "5"]), ("r-max", [])])
def test_train_prints_a_table(agent, extra):
    out = crawler("train", agent, "--budget", "3000", "--seeds", "2", "--n-arm", "9", "--n-hand", "13", *extra)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.strip().splitlines()
    assert lines[1].split() == ["seed", "max_v", "%", "of", "v*", "t85"]
    assert len(lines) == 2 + 2 + 1 and lines[-1].startswith("median")


@pytest.mark.parametrize("args, message", [
    (["train", "sarsa"], "invalid choice"), (["train", "q-learning", "--budget", "-5"], "positive"),
    (["train", "q-learning", "--alpha", "2", "--budget", "2000"], "alpha"), (["solve", "--n-arm", "1"], "n_arm"),
    (["fly"], "invalid choice"), ([], "required"),
])
def test_bad_input_gives_one_line_and_a_non_zero_exit(args, message):
    out = crawler(*args)
    assert out.returncode == 2
    assert len(out.stderr.strip().splitlines()) == 1 and message in out.stderr


def test_course_runs_the_build_script():
    out = crawler("course", "--dry-run")
    assert out.returncode == 0 and out.stdout.startswith("would run: bash ") and out.stdout.strip().endswith("scripts/build.sh")


def test_every_command_has_help():
    for args in (["--help"], ["solve", "--help"], ["train", "--help"], ["course", "--help"]):
        out = crawler(*args)
        assert out.returncode == 0 and "usage: crawler" in out.stdout
