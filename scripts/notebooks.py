"""Convert the jupytext sources to .ipynb under build/, optionally executing them.

    python scripts/notebooks.py convert   # build/notebooks/*.ipynb, unexecuted (for nbval)
    python scripts/notebooks.py execute   # build/executed/*.ipynb, executed, with timings
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import jupytext
import nbformat
from nbconvert.preprocessors import ExecutePreprocessor

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
KERNEL = "crawlerlib"


def convert(out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for src in SOURCES:
        nb = jupytext.read(src)
        nb.metadata["kernelspec"] = {"name": KERNEL, "display_name": "Python (crawlerlib)", "language": "python"}
        path = out_dir / (src.stem + ".ipynb")
        nbformat.write(nb, path)
        paths.append(path)
    return paths


def execute(out_dir: Path, only: list[str]) -> dict[str, float]:
    timings = {}
    for path in convert(out_dir):
        if only and not any(key in path.stem for key in only):
            continue
        nb = nbformat.read(path, as_version=4)
        started = time.perf_counter()
        ExecutePreprocessor(timeout=900, kernel_name=KERNEL).preprocess(nb, {"metadata": {"path": str(ROOT / "notebooks")}})
        timings[path.stem] = time.perf_counter() - started
        nbformat.write(nb, path)
        print(f"  {path.stem:<32} {timings[path.stem]:6.1f} s", flush=True)
    (out_dir / "timings.json").write_text(json.dumps(timings, indent=2))
    return timings


if __name__ == "__main__":
    command, *rest = sys.argv[1:] or ["convert"]
    if command == "convert":
        for p in convert(ROOT / "build" / "notebooks"):
            print(p.relative_to(ROOT))
    elif command == "execute":
        execute(ROOT / "build" / "executed", rest)
    else:
        sys.exit(f"unknown command {command!r}: expected convert or execute")
