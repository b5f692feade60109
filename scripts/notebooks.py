"""Convert the jupytext sources to .ipynb under build/, and execute them once, under nbval.

    python scripts/notebooks.py convert          # build/notebooks/*.ipynb, unexecuted
    python scripts/notebooks.py run [NAME ...]   # nbval over them (or those whose name contains NAME)
    python scripts/notebooks.py run --jobs 2     # two notebooks at a time, each in its own kernel (the test command)
    python scripts/notebooks.py run --seed-base 10000 [NAME ...]   # the same on a second, disjoint seed set
    python scripts/notebooks.py flips 10000 20000 30000   # which verdicts differ between the seed sets

``run`` is both the notebooks' test and the course's execution: nbval executes every cell and
fails on any error, and the ``nbval_record`` plugin writes the executed notebooks, with per-cell
timings, to ``build/executed/`` for the static site and the benchmark.

With ``--jobs N`` pytest-xdist runs N notebooks at a time, each in its own kernel: the notebooks
keep two cores 62 % busy one at a time (measured: 591 s of CPU in 476 s), so two side by side use
the idle part of the second core. Every number is the same (each depends
on its seeds alone); the cell timings are then those of a shared machine, and ``platform.json``
says so. The notebooks that read what the others wrote (:data:`LAST`) run after them.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import jupytext
import nbformat
from common import KERNEL, ROOT, Command, longest_first, main, notebook_sources

from crawlerlib.course.claims import STRICT


def convert(out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for src in notebook_sources():
        nb = jupytext.read(src)
        nb.metadata["kernelspec"] = dict(KERNEL)
        path = out_dir / (src.stem + ".ipynb")
        nbformat.write(nb, path)
        paths.append(path)
    return paths


#: notebooks that read what the others wrote: act 15 tabulates every act's claims from the registry and reads
#: act 14's line-up back. With several jobs they run once the others have finished.
LAST = ("15_synthesis",)
#: tells the nbval_record plugin (in every pytest-xdist worker) how many notebooks ran side by side
JOBS_VARIABLE = "CRAWLERLIB_NOTEBOOK_JOBS"


def _groups(paths: list[Path], jobs: int) -> list[list[Path]]:
    """The notebooks in the order they run: one group in the course's order with one job; with several, the
    notebooks of :data:`LAST` in a group after the others, which go longest first."""
    if jobs == 1:
        return [paths]
    return [group for group in ([p for p in longest_first(paths) if p.stem not in LAST], [p for p in paths if p.stem in LAST])
            if group]


def run(only: list[str], jobs: int = 1) -> int:
    paths = [p for p in convert(ROOT / "build" / "notebooks") if not only or any(key in p.stem for key in only)]
    if not paths:
        sys.exit(f"no notebook matches {only}")
    import pytest

    os.chdir(ROOT)
    # the nbval_record plugin lies beside this script; pytest-xdist's workers find it on PYTHONPATH
    os.environ["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).parent), *filter(None, [os.environ.get("PYTHONPATH")])])
    os.environ[JOBS_VARIABLE] = str(jobs)
    status = 0
    for group in _groups(paths, jobs):
        args = ["--nbval-lax", "--nbval-kernel-name", KERNEL["name"], "--nbval-cell-timeout", "600", "-p", "no:cacheprovider",
                "-p", "nbval_record", "-q", "-W", "ignore::pytest.PytestAssertRewriteWarning", "--rootdir", str(ROOT / "build")]
        if jobs > 1 and len(group) > 1:
            args += ["-n", str(min(jobs, len(group))), "--dist", "loadfile"]
        status = max(status, int(pytest.main([*args, *map(str, group)])))
    return status


def flips(bases: list[int]) -> int:
    """Print every claim whose verdict differs between the main run (seeds from 0) and the runs on the seed
    bases ``bases`` (each run before with ``run --seed-base N``), side by side; 1 if any differs."""
    from crawlerlib.course import claims

    runs = {0: claims.load_registry(ROOT / "build" / "claims" / "registry.json")}
    for base in bases:
        runs[base] = claims.load_registry(ROOT / "build" / f"seeds-{base}" / "claims" / "registry.json")
    missing = [base for base, registry in runs.items() if not registry]
    if missing:
        sys.exit("run every seed set first: no registry for seeds from " + ", ".join(map(str, missing)) +
                 " (python scripts/notebooks.py run --seed-base N)")
    verdicts = {base: {c["claim_id"]: c["verdict"] for entry in registry.values() for c in entry["claims"]}
                for base, registry in runs.items()}
    ids = sorted(set().union(*verdicts.values()), key=claims.registry.claim_order)
    differing = [cid for cid in ids if len({verdicts[base].get(cid, "missing") for base in runs}) > 1]
    print(f"{len(differing)} of {len(ids)} verdicts differ between the seed sets from " + ", ".join(map(str, runs)) + ":")
    for cid in differing:
        print(f"  {cid}: " + "  |  ".join(f"{base}: {verdicts[base].get(cid, 'missing')}" for base in runs))
    return 1 if differing else 0


def _seed_base(text: str) -> int:
    if not text.isdigit() or int(text) == 0:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer (e.g. 10000)")
    return int(text)


def _jobs(text: str) -> int:
    if not text.isdigit() or not 1 <= int(text) <= 64:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of jobs from 1 to 64")
    return int(text)


def _run(args) -> int:
    if args.seed_base:
        os.environ["CRAWLERLIB_SEED_BASE"] = str(args.seed_base)  # the kernels inherit it: every notebook's seeds move
    else:  # on the course's own seeds a changed verdict fails the run (on another set it is what `flips` compares)
        os.environ[STRICT] = "1"
    return run(args.names, args.jobs)


def _run_arguments(parser) -> None:
    parser.add_argument("--seed-base", type=_seed_base, default=0, metavar="N",
                        help="run on seeds N, N+1, … (outputs under build/seeds-N/)")
    parser.add_argument("--jobs", type=_jobs, default=1, metavar="N",
                        help="execute N notebooks at a time, each in its own kernel (default 1: the cleanest cell timings)")
    parser.add_argument("names", nargs="*", metavar="NAME", help="only the notebooks whose name contains NAME")


def _print_converted(args) -> None:
    for path in convert(ROOT / "build" / "notebooks"):
        print(path.relative_to(ROOT))


COMMANDS = {
    "convert": Command(_print_converted, "write build/notebooks/*.ipynb, unexecuted"),
    "run": Command(_run, "execute the notebooks under nbval (build/executed/)", _run_arguments),
    "flips": Command(lambda args: flips(args.bases), "the verdicts that differ between the main run and other seed sets",
                     lambda parser: parser.add_argument("bases", type=_seed_base, nargs="+", metavar="BASE")),
}

if __name__ == "__main__":
    sys.exit(main(__doc__, COMMANDS))
