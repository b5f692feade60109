"""A pytest plugin that keeps what nbval executed, so every notebook runs once per test command.

nbval runs each code cell in a kernel and collects its outputs (``IPyNbCell.test_outputs``), but
throws them away. This plugin puts them back into the notebook, times every cell, and at the end
of the session writes

* ``build/executed/<notebook>.ipynb``: the executed notebook (what the static site is built from);
* ``build/executed/timings.json``: seconds per notebook;
* ``build/executed/cell_timings.json``: seconds per code cell, with the cell's first line;
* ``build/executed/machine.json``: per notebook, how fast the machine was while it ran (Q-learning's
  speed just before its first cell, and the CPU time the host stole during its cells; see ``machine.py``).
* ``build/executed/platform.json``: what the machine was (CPU and SIMD level, the BLAS library and its
  kernel, the libraries' versions; ``machine.describe``), which ``website.py check`` prints beside any
  result that differs from the committed one, and how many notebooks ran side by side (``notebook_jobs``).

Under pytest-xdist (``notebooks.py run --jobs N``) each worker writes the notebooks it ran and merges
its timings into the three JSON files under a lock.

``scripts/notebooks.py run`` passes it to pytest. A notebook any of whose cells failed is still
written, with the error output. nbval offers no hook for a cell's outputs: they are read from the
item it executed (``IPyNbCell.test_outputs``) into that item's cell of the notebook nbval read
(``IPyNbCell.cell`` of ``IPyNbFile.nb``), the one place it keeps them.
"""

from __future__ import annotations

import json
import os
import time

import machine  # beside this plugin
import nbformat
import pytest
from nbval.plugin import IPyNbCell, IPyNbFile

from crawlerlib.paths import locked, results_dir

# IPyNbFile -> {"cells": [(cell, seconds), ...] in execution order, and the machine's readings around
# them: "probe" (Q-learning's speed before the first cell), "start" and "end" (CPU ticks)}
_files: dict = {}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    if not isinstance(item, IPyNbCell):
        yield
        return
    notebook = item.getparent(IPyNbFile)
    if notebook not in _files:  # before the notebook's first cell, outside its timing
        _files[notebook] = {"cells": [], "probe": machine.probe(), "start": machine.cpu_ticks()}
    started = time.perf_counter()
    yield
    seconds = time.perf_counter() - started
    record = _files[notebook]
    record["end"] = machine.cpu_ticks()
    entry = record["cells"]
    cell = item.cell
    outputs = []
    count = len(entry) + 1
    for out in item.test_outputs or []:
        out = nbformat.from_dict(dict(out))
        if out.output_type == "execute_result":
            out.execution_count = count
        if out.output_type in ("display_data", "execute_result"):
            out.setdefault("metadata", {})
        outputs.append(out)
    cell.outputs = outputs
    cell.execution_count = count
    entry.append((cell, seconds))


def pytest_sessionfinish(session):
    if not _files:
        return
    # build/executed/, or build/seeds-N/executed/ on a second seed set: never the course's own outputs then
    out = results_dir("executed")
    timings, cells, readings = {}, {}, {}
    for nb_file, record in _files.items():
        entry = record["cells"]
        stem = nb_file.path.stem
        nbformat.write(nb_file.nb, out / f"{stem}.ipynb")
        timings[stem] = round(sum(s for _, s in entry), 3)
        cells[stem] = [{"cell": i, "seconds": round(s, 3), "first_line": (c.source.strip().splitlines() or [""])[0][:80]}
                       for i, (c, s) in enumerate(entry)]
        (steal0, total0), (steal1, total1) = record["start"], record["end"]
        readings[stem] = {"probe": record["probe"], "steal_ticks": steal1 - steal0, "ticks": total1 - total0}
    platform = machine.describe() | {"notebook_jobs": int(os.environ.get("CRAWLERLIB_NOTEBOOK_JOBS", "1"))}
    with locked(out):
        (out / "platform.json").write_text(json.dumps(platform, indent=2))
        # a run of some notebooks keeps the others' earlier timings
        for name, new in (("timings.json", timings), ("cell_timings.json", cells), ("machine.json", readings)):
            path = out / name
            old = json.loads(path.read_text()) if path.exists() else {}
            path.write_text(json.dumps(dict(sorted((old | new).items())), indent=2))
