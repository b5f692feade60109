"""The build scripts: one list of notebooks (the act registry's), one kernel spec, one command line
that refuses a typo before doing anything."""

import subprocess
import sys
from pathlib import Path

import jupytext
import pytest
from helpers import NOTEBOOKS, ROOT, SCRIPTS, load_script


def test_the_act_registry_lists_every_notebook_of_the_folder_once():
    assert sorted(NOTEBOOKS) == sorted((ROOT / "notebooks").glob("*.py")) and len(set(NOTEBOOKS)) == len(NOTEBOOKS)
    assert load_script("common").notebook_sources() == NOTEBOOKS


def test_every_notebook_names_the_kernel_the_scripts_install():
    kernel = load_script("common").KERNEL
    for source in NOTEBOOKS:
        assert jupytext.read(source).metadata["kernelspec"] == kernel, source.name


@pytest.mark.parametrize("script", ["notebooks", "website", "student", "slides", "common"])
def test_a_mistyped_command_is_a_usage_error(script):
    done = subprocess.run([sys.executable, str(SCRIPTS / f"{script}.py"), "biuld"], capture_output=True, text=True)
    assert done.returncode == 2 and "usage:" in done.stderr and "invalid choice: 'biuld'" in done.stderr


def test_the_student_edition_refuses_an_unknown_command_before_it_builds(monkeypatch):
    student = load_script("student")
    built = []
    monkeypatch.setattr(student, "build", lambda: built.append(True) or [])
    with pytest.raises(SystemExit) as stopped:
        student.main(student.__doc__, student.COMMANDS, ["rnu"])
    assert stopped.value.code == 2 and built == []
    assert student.main(student.__doc__, student.COMMANDS, ["build"]) == 0 and built == [True]


def test_a_seed_base_must_be_a_positive_integer():
    done = subprocess.run([sys.executable, str(SCRIPTS / "notebooks.py"), "run", "--seed-base", "0"],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "positive integer" in done.stderr


def test_a_number_of_notebook_jobs_must_be_a_whole_number_from_1():
    import argparse

    notebooks = load_script("notebooks")
    for bad in ("0", "two", "-1", "65", "1.5", ""):
        with pytest.raises(argparse.ArgumentTypeError, match="number of jobs from 1 to 64"):
            notebooks._jobs(bad)
    assert notebooks._jobs("2") == 2
    done = subprocess.run([sys.executable, str(SCRIPTS / "notebooks.py"), "run", "--jobs", "0"], capture_output=True, text=True)
    assert done.returncode == 2 and "number of jobs from 1 to 64" in done.stderr  # a usage error, before anything runs


def test_the_notebooks_that_read_the_others_come_last_and_the_rest_longest_first(tmp_path, monkeypatch):
    notebooks = load_script("notebooks")
    timed = tmp_path / "build" / "executed"
    timed.mkdir(parents=True)
    (timed / "timings.json").write_text('{"A1_slippery_floor": 90, "07_schedule_cliff": 35, "15_synthesis": 6}')
    monkeypatch.setattr(sys.modules["common"], "ROOT", tmp_path)
    paths = [Path(f"{name}.ipynb") for name in ("01_cold_open", "07_schedule_cliff", "15_synthesis", "A1_slippery_floor")]
    assert [[p.stem for p in group] for group in notebooks._groups(paths, 2)] == [
        ["A1_slippery_floor", "07_schedule_cliff", "01_cold_open"], ["15_synthesis"]]
    assert notebooks._groups(paths, 1) == [paths]
