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

import ast
import os
import re
import sys
from pathlib import Path

import jupytext
import nbformat
from common import KERNEL, ROOT, Command, longest_first, main, notebook_sources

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


def _bindings(source: str) -> tuple[set, set, set] | None:
    """What a code cell's syntax says: (names it binds, names it reads from earlier cells, names it imports);
    None where it does not parse (then it counts as touching everything). Of IPython's magic and shell lines
    only the words count, as read. A name whose item or attribute the cell sets (``runs[k] = …``), or whose method it calls
    (``runs.append(…)``), counts as bound: the cell may change the object. A name counts as read from earlier
    cells unless the cell binds it on an earlier line (a loop's variable, a result it computed itself); a
    comprehension's variables and a function's parameters are its own."""
    magic = [line for line in source.splitlines() if line.lstrip().startswith(("%", "!"))]
    code = "\n".join("" if line in magic else line for line in source.splitlines())  # the line numbers kept
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return None
    first_bound: dict = {}
    loads, imported = [], set()

    def root(node):
        while isinstance(node, (ast.Attribute, ast.Subscript, ast.Call)):
            node = node.func if isinstance(node, ast.Call) else node.value
        return node.id if isinstance(node, ast.Name) else None

    def bind(name, line):
        if name is not None:
            first_bound[name] = min(line, first_bound.get(name, line))

    for node in ast.walk(tree):
        if isinstance(node, ast.Name):
            if isinstance(node.ctx, (ast.Store, ast.Del)):
                bind(node.id, node.lineno)
            else:
                loads.append((node.id, node.lineno))
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            bind(node.name, node.lineno)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            imported |= {(alias.asname or alias.name).split(".")[0] for alias in node.names}
        elif isinstance(node, (ast.Subscript, ast.Attribute)) and isinstance(node.ctx, (ast.Store, ast.Del)):
            bind(root(node), node.lineno)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            bind(root(node.func), node.lineno)
    # a comprehension's variables are its own (Python 3), as are a function's or a lambda's parameters: neither read
    # from earlier cells nor left bound
    local = {n.id for c in ast.walk(tree) if isinstance(c, ast.comprehension) for n in ast.walk(c.target) if isinstance(n, ast.Name)}
    local |= {a.arg for f in ast.walk(tree) if isinstance(f, (ast.Lambda, ast.FunctionDef, ast.AsyncFunctionDef))
              for a in (*f.args.posonlyargs, *f.args.args, *f.args.kwonlyargs, f.args.vararg, f.args.kwarg) if a is not None}
    read = {name for name, line in loads if first_bound.get(name, line) >= line} - local
    read |= {word for line in magic for word in re.findall(r"[A-Za-z_]\w*", line)}  # `%timeit f(x)` runs f
    return set(first_bound) - imported - local, read, imported


#: the module whose state the answers change: a check cell records its result there, which exercises.last reads
ANSWER_STATE = {"exercises"}


def runnable(nb):
    """The cells of a student notebook that must run to test it, and how many of its code cells run in full.

    Its cells differ from the instructor edition's (which the notebook test has just executed) only in the
    exercises. A cell that reads a name an exercise defines, or a name that such a cell binds (and so on down
    the page), may behave differently with the student's answer: every cell up to the last of those runs, so
    the page is tested as far as an answer reaches (acts 3 and 11 run their algorithm on the student's
    function). After it only the exercise and check cells run: the rest is the instructor edition's, executed
    already. With no such cell only the set-up cell and the exercise and check cells run (0 in full).
    """
    code = [c for c in nb.cells if c.cell_type == "code"]
    is_exercise = [bool({"exercise", "check"} & set(c.metadata.get("tags", []))) for c in code]
    found = [_bindings(c.source) for c in code]
    # a module a cell calls is not changed by it, but for the course's exercises module: a check records each
    # answer's result there (exercises.last), so what reads it later is reached
    modules = set().union(*(names[2] for names in found if names)) - ANSWER_STATE
    reached = _exercise_names(nb)
    last = -1
    for index, names in enumerate(found):
        if names is None:  # a cell that does not parse could touch anything: the page runs to the end
            last = len(code) - 1
            break
        if is_exercise[index]:  # always run; what a check cell binds (a result it keeps) reaches the cells that read it
            reached |= names[0] - modules if "check" in code[index].metadata.get("tags", []) else set()
            continue
        if names[1] & reached:  # reads what an answer reaches: it is reached too
            reached |= names[0] - modules
            last = index
    keep = code[: last + 1] + [c for c, exercise in zip(code[last + 1:], is_exercise[last + 1:]) if exercise]
    if last < 0 and code and not is_exercise[0]:
        keep = [code[0]] + keep
    reduced = nbformat.v4.new_notebook(metadata=nb.metadata)
    reduced.cells = keep
    return reduced, last + 1


def _execute(path: Path) -> tuple[tuple[int, int], list[str]]:
    """Run one student notebook; ((its code cells run in full, its code cells), the checks that did not report ✗)."""
    from nbconvert.preprocessors import ExecutePreprocessor

    notebook = nbformat.read(path, as_version=4)
    nb, through = runnable(notebook)
    ExecutePreprocessor(timeout=900, kernel_name=KERNEL["name"]).preprocess(nb, {"metadata": {"path": str(ROOT / "notebooks")}})
    failures = []
    for cell in nb.cells:
        if "check" in cell.metadata.get("tags", []):
            text = "".join(o.get("text", "") for o in cell.get("outputs", []) if o.get("output_type") == "stream")
            first = text.strip().splitlines()[0] if text.strip() else ""
            if not first.startswith("✗"):
                failures.append(f"{path.name}: a check did not report ✗: {first!r}")
    return (through, sum(c.cell_type == "code" for c in notebook.cells)), failures


def run(paths: list[Path]) -> int:
    """Execute the student notebooks, two at a time (each in its own kernel: most of the time is kernels
    starting and importing); each check cell must print a first line starting with ✗."""
    from concurrent.futures import ProcessPoolExecutor

    os.environ[STRICT] = "1"  # the kernels inherit it: a changed verdict fails here, as in the course's own run
    failures = []
    with ProcessPoolExecutor(max_workers=2) as pool:
        started = {path: pool.submit(_execute, path) for path in longest_first(paths)}  # the two workers finish together
        for path in paths:
            (through, cells), found = started[path].result()
            failures += found
            ran = ("the whole notebook" if through == cells else "set-up, exercises and checks" if not through
                   else f"code cells 1-{through} of {cells}, then exercises and checks")
            print(f"  {path.stem:<32} executed ({ran})", flush=True)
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
