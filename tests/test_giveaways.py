"""No exercise's answer is on its student's page (spec section 6): not the solution's code, not a
formula of it (by its shape, whatever the names), not the library function that computes it before
the exercise, in code, docstrings shown on the page, figure titles, hints or library docstrings.
What counts as a giveaway, and where it is looked for, is in tests/giveaways.py."""

from __future__ import annotations

import jupytext
import pytest
from giveaways import scan
from helpers import NOTEBOOKS, load_script

from crawlerlib.course import exercises


@pytest.fixture(scope="module")
def student():
    return load_script("student")


@pytest.mark.parametrize("source", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_no_answer_is_on_its_students_page(source, student):
    found = scan(jupytext.read(source).cells, student.student_notebook(source).cells, exercises.EXERCISES)
    assert not found, "\n".join(map(str, found))


def test_the_scan_finds_each_kind_of_giveaway(student):
    """Planted on act 12's student page, each kind of giveaway of exercise 12.1 is found where it was put."""
    import nbformat

    source = next(p for p in NOTEBOOKS if p.stem.startswith("12_"))
    instructor = jupytext.read(source).cells
    plants = [("the solution's line", nbformat.v4.new_code_cell("untried = np.flatnonzero(n == 0)")),
              ("formula", nbformat.v4.new_code_cell("score = mean_q + 2 * np.sqrt(np.log(steps) / visits)")),  # other names
              ("formula", nbformat.v4.new_code_cell('def pick():\n    """Pick argmax q + c·√(ln t / n)."""')),  # a docstring
              ("formula", nbformat.v4.new_code_cell('ax.set_title("UCB1: q + c·sqrt(ln t / n)")')),                # a figure title
              ("formula", nbformat.v4.new_markdown_cell("The agent picks `q + c * np.sqrt(np.log(t) / n)`.")),  # shown code
              ("library's answer", nbformat.v4.new_code_cell("from crawlerlib.agents.exploration import ucb_action"))]
    clean = student.student_notebook(source).cells
    assert not [f for f in scan(instructor, clean, exercises.EXERCISES) if f.exercise == "12.1"]
    for kind, cell in plants:
        cells = list(clean)
        cells.insert(3, cell)
        found = [str(f) for f in scan(instructor, cells, exercises.EXERCISES) if f.exercise == "12.1"]
        assert any(kind in f and "cell 3" in f for f in found), (kind, cell.source, found)
    prose = nbformat.v4.new_markdown_cell("The bonus is $c\\sqrt{\\ln t / N}$: it grows with t.")  # the task's own words
    assert not [f for f in scan(instructor, clean[:3] + [prose] + clean[3:], exercises.EXERCISES) if f.exercise == "12.1"]


def test_a_hint_that_states_the_answer_is_found():
    import dataclasses

    source = next(p for p in NOTEBOOKS if p.stem.startswith("15_"))
    told = dataclasses.replace(exercises.EXERCISES["15.1"], hint="sorted() with key=percents.get and reverse=True.")
    found = scan(jupytext.read(source).cells, load_script("student").student_notebook(source).cells,
                 {**exercises.EXERCISES, "15.1": told})
    assert [f for f in found if f.where == "the hint"], found
