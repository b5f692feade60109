"""Run a population of independent training runs on all cores.

The jitted runs release the GIL (``nogil=True``), so a plain thread pool runs them truly in
parallel. Each run writes only its own slices and advances only its own generator, so the
results are identical whatever the number of workers or the order the runs finish in.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor


def default_workers() -> int:
    """Worker threads: ``CRAWLERLIB_WORKERS`` if set, else the number of usable cores."""
    env = os.environ.get("CRAWLERLIB_WORKERS")
    if env:
        return max(1, int(env))
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_all(run_one, n_runs: int, workers: int | None = None, progress: bool | str = False) -> None:
    """Call ``run_one(k)`` for ``k`` in ``range(n_runs)`` on a pool of threads.

    Parameters
    ----------
    run_one : callable
        Trains run ``k`` in place (its outputs are preallocated slices).
    n_runs : int
    workers : int, optional
        Threads to use (default :func:`default_workers`).
    progress : bool or str
        Show a progress bar over runs (a string is used as its label).
    """
    workers = min(n_runs, workers or default_workers())
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n_runs, desc=progress if isinstance(progress, str) else "runs", unit="run", leave=False)
    try:
        if workers == 1:
            for k in range(n_runs):
                run_one(k)
                if bar is not None:
                    bar.update()
            return
        with ThreadPoolExecutor(max_workers=workers) as pool:
            for future in [pool.submit(run_one, k) for k in range(n_runs)]:
                future.result()  # re-raises a run's exception here
                if bar is not None:
                    bar.update()
    finally:
        if bar is not None:
            bar.close()


def map_processes(function, calls: list[dict], workers: int | None = None) -> list:
    """``[function(**kwargs) for kwargs in calls]``, one call per process, on all cores.

    For agents whose loop is NumPy rather than numba (the DQN), threads cannot run in parallel;
    processes can. Each call is independent and seeded, so the results are the same as running
    them one after the other. Workers are spawned (safe inside a Jupyter kernel).
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    workers = min(len(calls), workers or default_workers())
    if workers <= 1:
        return [function(**kwargs) for kwargs in calls]
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(function, **kwargs) for kwargs in calls]
        return [f.result() for f in futures]
