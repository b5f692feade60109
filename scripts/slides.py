"""Give every cell of every notebook its reveal.js slide type, for presenting with RISE.

    python scripts/slides.py apply    # rewrite the slide metadata of notebooks/*.py (from build/executed/)

The rules, so that each act presents as a talk of 12–30 slides with its widgets live:

* the title and each ``##`` section open a new slide; other markdown cells a sub-slide, except an
  exercise's task right after the text that sets it up, which is revealed on that slide (a fragment);
* a code cell that shows something (a figure, a table, a widget, computed prose) gets a
  sub-slide of its own, so the output has the screen;
* a code cell whose only output is a progress bar (it trains; a later cell shows what it found)
  continues the slide before it, so splitting a long computation into cells adds no slides;
* a code cell that shows nothing (set-up, definitions, saving), and every assertion cell, is
  skipped: present after **Run All**, as the instructor's guide says.

Whether a cell shows something is read from its outputs in the last build (``build/executed/``),
so run the notebooks first. ``tests/test_slides.py`` checks the result on the committed sources.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import jupytext
import nbformat
from common import ROOT, Command, main, notebook_sources


def is_assertions(cell) -> bool:
    lines = [line.strip() for line in cell.source.splitlines() if line.strip() and not line.strip().startswith("#")]
    return bool(lines) and all(line.startswith("assert") or line.startswith(("and ", "or ", ")")) for line in lines)


def is_progress_bar(output) -> bool:
    """Whether an executed cell's output is a tqdm bar: a widget whose plain-text fallback reads like
    "label:  40%|████   | 2/5 [...]" (the benchmark asks this too)."""
    data = output.get("data", {})
    return "application/vnd.jupyter.widget-view+json" in data and bool(re.search(r"\d+/\d+ \[", "".join(data.get("text/plain", ""))))


def only_progress(executed) -> bool:
    """Whether every output of the executed cell is a progress bar."""
    outputs = executed.get("outputs", []) if executed is not None else []
    return bool(outputs) and all(is_progress_bar(o) for o in outputs)


def slide_type(cell, executed, first: bool, previous=None) -> str:
    if cell.cell_type == "markdown":
        heading = cell.source.lstrip()
        if first or heading.startswith("## ") or heading.startswith("# "):
            return "slide"
        if heading.startswith("**Exercise") and previous is not None and previous.cell_type == "markdown":
            return "fragment"  # an exercise set inside a section: revealed on the slide that explains it
        return "subslide"
    if is_assertions(cell) or not (executed is not None and executed.get("outputs")):
        return "skip"
    return "-" if only_progress(executed) else "subslide"


def apply(source: Path) -> dict:
    notebook = jupytext.read(source)
    executed_path = ROOT / "build" / "executed" / f"{source.stem}.ipynb"
    if not executed_path.exists():
        sys.exit(f"slides: {executed_path} is missing; run the notebooks first (scripts/notebooks.py run)")
    executed = [c for c in nbformat.read(executed_path, as_version=4).cells if c.cell_type == "code"]
    code_index, counts = 0, {}
    for k, cell in enumerate(notebook.cells):
        match = None
        if cell.cell_type == "code":
            match = executed[code_index] if code_index < len(executed) else None
            code_index += 1
        kind = slide_type(cell, match, first=k == 0, previous=notebook.cells[k - 1] if k else None)
        cell.metadata["slideshow"] = {"slide_type": kind}
        counts[kind] = counts.get(kind, 0) + 1
    config = jupytext.config.load_jupytext_config(str(source.parent))
    jupytext.write(notebook, source, fmt="py:percent", config=config)
    return counts


def _apply_all(args) -> None:
    for path in notebook_sources():
        counts = apply(path)
        print(f"{path.stem:<32} slides {counts.get('slide', 0) + counts.get('subslide', 0):3d}   {counts}")


if __name__ == "__main__":
    sys.exit(main(__doc__, {"apply": Command(_apply_all, "rewrite the slide metadata of notebooks/*.py")}))
