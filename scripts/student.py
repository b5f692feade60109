"""The student edition: every notebook with its solutions replaced by stubs, checks intact.

    python scripts/student.py build   # build/student/*.ipynb
    python scripts/student.py run     # ... and execute them: every check must report ✗ ("not yet")
                                      # (see runnable(): only what differs from the instructor edition)

The notebooks in git are the instructor edition (the nbgrader convention of section 6 of the spec):

* a cell tagged ``exercise`` holds the solution between ``# BEGIN SOLUTION`` and ``# END SOLUTION``;
  the student edition replaces that region with ``...`` at the region's indentation, so the
  scaffold (a function's signature and docstring) stays and the function returns None;
* a cell tagged ``check`` calls :func:`crawlerlib.course.exercises.check`, which reports and never raises;
* a cell tagged ``instructor`` (the assertion that the solution passes) is left out.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import jupytext
import nbformat
from common import KERNEL, ROOT, Command, main, notebook_sources

from crawlerlib.course.claims import STRICT

OUT = ROOT / "build" / "student"
REGION = re.compile(r"^([ \t]*)# BEGIN SOLUTION\n.*?^[ \t]*# END SOLUTION[ \t]*$", re.M | re.S)


def strip_solutions(source: str) -> str:
    """``source`` with every solution region replaced by ``...`` at the region's indentation."""
    stripped = REGION.sub(lambda m: f"{m.group(1)}...  # your code here", source)
    if "BEGIN SOLUTION" in stripped or "END SOLUTION" in stripped:
        raise ValueError("unbalanced solution markers:\n" + source)
    return stripped


def student_notebook(source: Path):
    notebook = jupytext.read(source)
    cells = []
    for cell in notebook.cells:
        tags = cell.metadata.get("tags", [])
        if "instructor" in tags:
            continue
        if "exercise" in tags:
            cell.source = strip_solutions(cell.source)
        cells.append(cell)
    notebook.cells = cells
    notebook.metadata["kernelspec"] = dict(KERNEL)
    return notebook


def build() -> list[Path]:
    OUT.mkdir(parents=True, exist_ok=True)
    paths = []
    for source in notebook_sources():
        path = OUT / f"{source.stem}.ipynb"
        nbformat.write(student_notebook(source), path)
        paths.append(path)
    return paths


def _exercise_names(nb) -> set:
    return {name for cell in nb.cells if "exercise" in cell.metadata.get("tags", [])
            for name in re.findall(r"^def (\w+)", cell.source, re.M)}


def runnable(nb):
    """The cells of a student notebook that must run to test it, and whether that is all of them.

    Its cells differ from the instructor edition's (which the notebook test has just executed)
    only in the exercises. If no other cell uses a name an exercise defines, running the set-up
    cell and the exercise and check cells tests everything that changed; otherwise (acts 3 and
    11, whose algorithm on the page runs the student's function) the whole notebook runs.
    """
    names = _exercise_names(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    others = [c for c in code if not {"exercise", "check"} & set(c.metadata.get("tags", []))]
    if any(re.search(rf"\b{re.escape(n)}\b", c.source) for c in others for n in names):
        return nb, True
    keep = [code[0]] + [c for c in code if {"exercise", "check"} & set(c.metadata.get("tags", []))]
    reduced = nbformat.v4.new_notebook(metadata=nb.metadata)
    reduced.cells = keep
    return reduced, False


def _execute(path: Path) -> tuple[bool, list[str]]:
    """Run one student notebook; (whether it ran whole, the checks that did not report ✗)."""
    from nbconvert.preprocessors import ExecutePreprocessor

    nb, whole = runnable(nbformat.read(path, as_version=4))
    ExecutePreprocessor(timeout=900, kernel_name=KERNEL["name"]).preprocess(nb, {"metadata": {"path": str(ROOT / "notebooks")}})
    failures = []
    for cell in nb.cells:
        if "check" in cell.metadata.get("tags", []):
            text = "".join(o.get("text", "") for o in cell.get("outputs", []) if o.get("output_type") == "stream")
            first = text.strip().splitlines()[0] if text.strip() else ""
            if not first.startswith("✗"):
                failures.append(f"{path.name}: a check did not report ✗: {first!r}")
    return whole, failures


def run(paths: list[Path]) -> int:
    """Execute the student notebooks, two at a time (each in its own kernel: most of the time is kernels
    starting and importing); each check cell must print a first line starting with ✗."""
    from concurrent.futures import ProcessPoolExecutor

    os.environ[STRICT] = "1"  # the kernels inherit it: a changed verdict fails here, as in the course's own run
    failures = []
    with ProcessPoolExecutor(max_workers=2) as pool:
        for path, (whole, found) in zip(paths, pool.map(_execute, paths)):
            failures += found
            print(f"  {path.stem:<32} executed ({'the whole notebook' if whole else 'set-up, exercises and checks'})",
                  flush=True)
    for failure in failures:
        print(failure, file=sys.stderr)
    return 1 if failures else 0


def _build() -> list[Path]:
    built = build()
    print(f"student edition: {len(built)} notebooks in {OUT.relative_to(ROOT)}")
    return built


def _build_only(args) -> None:
    _build()


COMMANDS = {
    "build": Command(_build_only, "write build/student/*.ipynb"),
    "run": Command(lambda args: run(_build()), "build, then execute them: every check must report ✗ (not yet)"),
}

if __name__ == "__main__":
    sys.exit(main(__doc__, COMMANDS))
