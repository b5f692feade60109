"""The build scripts: one list of notebooks (the act registry's), one kernel spec, one command line
that refuses a typo before doing anything."""

import subprocess
import sys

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
