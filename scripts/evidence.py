"""Compute the evidence the notebooks read back (crawlerlib.course.evidence), before they run.

    python scripts/evidence.py run [NAME ...]   # every declared experiment (or those named), stored in build/evidence/
    python scripts/evidence.py list             # what is declared, with the time each took last
"""

from __future__ import annotations

import json
import sys
import time

from common import Command, main

from crawlerlib import paths
from crawlerlib.course import evidence


def _run(args) -> int:
    names = args.names or evidence.names()
    started = time.perf_counter()
    for name in names:
        t = time.perf_counter()
        evidence.compute(name)
        print(f"  {name:<36} {time.perf_counter() - t:6.1f} s", flush=True)
    print(f"evidence: {len(names)} experiments in {time.perf_counter() - started:.1f} s, in "
          f"{paths.results_dir('evidence').relative_to(paths.project_root())}/")
    return 0


def _list(args) -> int:
    for name in evidence.names():
        entry = evidence.REGISTRY[name]
        try:
            seconds = json.loads((paths.results_dir("evidence") / f"{name}.json").read_text())["seconds"]
        except (OSError, ValueError, KeyError):
            seconds = None
        print(f"  {str(entry.act):>3}  {name:<36} {'' if seconds is None else f'{seconds:.1f} s'}  {entry.description}")
    return 0


COMMANDS = {
    "run": Command(_run, "compute every declared experiment (or those named) into build/evidence/",
                   lambda parser: parser.add_argument("names", nargs="*", metavar="NAME")),
    "list": Command(_list, "list the declared experiments"),
}

if __name__ == "__main__":
    sys.exit(main(__doc__, COMMANDS))
