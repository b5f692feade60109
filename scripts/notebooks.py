"""Convert the jupytext sources to .ipynb under build/, and execute them once, under nbval.

    python scripts/notebooks.py convert          # build/notebooks/*.ipynb, unexecuted
    python scripts/notebooks.py run [NAME ...]   # nbval over them (or those whose name contains NAME)
    python scripts/notebooks.py run --seed-base 10000 [NAME ...]   # the same on a second, disjoint seed set
    python scripts/notebooks.py flips 10000      # which verdicts differ between the two sets

``run`` is both the notebooks' test and the course's execution: nbval executes every cell and
fails on any error, and the ``nbval_record`` plugin writes the executed notebooks, with per-cell
timings, to ``build/executed/`` for the static site and the benchmark.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import jupytext
import nbformat

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted((ROOT / "notebooks").glob("[0-9A][0-9]_*.py"))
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


def run(only: list[str]) -> int:
    paths = [p for p in convert(ROOT / "build" / "notebooks") if not only or any(key in p.stem for key in only)]
    if not paths:
        sys.exit(f"no notebook matches {only}")
    import nbval_record  # beside this script; passed in-process, not on PYTHONPATH (scripts/site.py would shadow site)
    import pytest

    os.chdir(ROOT)
    args = ["--nbval-lax", "--nbval-kernel-name", KERNEL, "--nbval-cell-timeout", "600", "-p", "no:cacheprovider", "-q",
            "-W", "ignore::pytest.PytestAssertRewriteWarning",
            "--rootdir", str(ROOT / "build"), *map(str, paths)]
    return int(pytest.main(args, plugins=[nbval_record]))


def flips(base: str) -> int:
    """Print every claim whose verdict differs between the main run and the run on seed base ``base``."""
    sys.path.insert(0, str(ROOT))
    from crawlerlib.course import claims

    main = claims.load_registry(ROOT / "build" / "claims" / "registry.json")
    other = claims.load_registry(ROOT / "build" / f"seeds-{base}" / "claims" / "registry.json")
    if not main or not other:
        sys.exit(f"run both seed sets first: build/claims/ and build/seeds-{base}/claims/ must hold a registry")
    changed = claims.compare(main, other)
    n = sum(len(entry["claims"]) for entry in main.values())
    print(f"{len(changed)} of {n} verdicts differ between seeds from 0 and seeds from {base}:")
    for cid, a, b in changed:
        print(f"  {cid}: {a}  →  {b}")
    return 0


if __name__ == "__main__":
    command, *rest = sys.argv[1:] or ["convert"]
    if command == "run" and rest[:1] == ["--seed-base"]:
        if len(rest) < 2 or not rest[1].isdigit() or int(rest[1]) == 0:
            sys.exit("--seed-base needs a positive integer, e.g. --seed-base 10000")
        os.environ["CRAWLERLIB_SEED_BASE"] = rest[1]  # the kernels inherit it: every notebook's seeds move
        rest = rest[2:]
    if command == "convert":
        for p in convert(ROOT / "build" / "notebooks"):
            print(p.relative_to(ROOT))
    elif command == "run":
        sys.exit(run(rest))
    elif command == "flips" and len(rest) == 1:
        sys.exit(flips(rest[0]))
    else:
        sys.exit(f"unknown command {command!r}: expected convert, run or flips BASE")
