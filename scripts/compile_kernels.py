"""Compile every numba kernel once into the cache (NUMBA_CACHE_DIR), two processes side by side.

    python scripts/compile_kernels.py

A fresh clone has an empty cache, and numba compiles a kernel in the first process that calls it:
without this step the two pytest workers, the tests' own subprocesses (the Ctrl-C tests, the command
line's tests) and the first notebooks each compiled the same kernels again, at the same time (measured
in a fresh clone: the DQN's kernels alone 75-100 s in each of three processes). The short runs of
``tests/portability_workload.py`` call every float-heavy agent, planner and learner, so after them
every later process loads the kernels instead. Nothing is printed but the time it took.
"""

from __future__ import annotations

import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

from common import ROOT

WORKLOAD = ROOT / "tests" / "portability_workload.py"
#: the workload's entries that go in the first process; the second takes every other entry, so that an entry added
#: to the workload is compiled too. The groups take about equal compile time (the DQN's kernels are the largest)
FIRST = ("dqn", "statistics", "widgets")


def _groups() -> tuple:
    sys.path.insert(0, str(WORKLOAD.parent))
    from portability_workload import WORKLOAD as ENTRIES

    return FIRST, tuple(name for name in ENTRIES if name not in FIRST)


def main() -> int:
    started = time.perf_counter()
    processes = [subprocess.Popen([sys.executable, str(WORKLOAD), *group], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  text=True) for group in _groups()]

    def finish(process):
        stderr = process.communicate()[1]
        return time.perf_counter() - started, process.returncode, stderr

    with ThreadPoolExecutor(len(processes)) as pool:  # each group's own time, to keep the two balanced
        done = list(pool.map(finish, processes))
    took = [seconds for seconds, _, _ in done]
    failed = False
    for _, code, stderr in done:
        if code:
            print(stderr[-3000:], file=sys.stderr)
            failed = True
    print(f"   kernels compiled or loaded in {max(took):.0f} s (the two groups: " + ", ".join(f"{t:.0f} s" for t in took) + ")")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
