"""Run a population of independent training runs on all cores, and stop them on Ctrl-C.

The jitted runs release the GIL (``nogil=True``), so a plain thread pool runs them truly in
parallel. Each run writes only its own slices and advances only its own generator, so the
results are identical whatever the number of workers or the order the runs finish in.

Interrupting: a jitted loop cannot see Python's ``KeyboardInterrupt``, so the runs always train
in worker threads while the main thread waits in short slices. On Ctrl-C (or Jupyter's
Interrupt) it raises the run's *stop flag*, a one-element array every kernel reads every few
thousand steps (and inside its planning loops), waits for the kernels to return, and re-raises
``KeyboardInterrupt``: the kernel stays alive and stops within a fraction of a second.
"""

from __future__ import annotations

import os
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

import numpy as np

from . import _numba
from .progress import progress_bar

#: kernels look at the stop flag when ``t & CHECK_MASK == 0``: every 4,096 steps
CHECK_MASK = 4095


def new_stop_flag() -> np.ndarray:
    """The flag a population's kernels poll: element 0 becomes 1 when they must return."""
    return np.zeros(1, dtype=np.int64)


#: the most worker threads ``CRAWLERLIB_WORKERS`` may ask for
MAX_WORKERS = 1024


def _setting(name: str, text, high: int | None = None) -> int | None:
    """The positive integer an environment variable holds (``None`` if it is unset or empty)."""
    if text is None or not text.strip():
        return None
    try:
        value = int(text.strip())
    except ValueError:  # "1e3", "two"
        value = 0
    if value < 1 or (high is not None and value > high):
        allowed = "a positive integer" if high is None else f"an integer in [1, {high}]"
        raise ValueError(f"the environment variable {name}={text!r} is invalid: expected {allowed} (or leave it unset)")
    return value


def check_environment() -> None:
    """Refuse, naming it, an environment variable crawlerlib reads that does not hold a positive integer:
    ``CRAWLERLIB_WORKERS`` (at most :data:`MAX_WORKERS`) and ``NUMBA_NUM_THREADS``."""
    _setting("CRAWLERLIB_WORKERS", os.environ.get("CRAWLERLIB_WORKERS"), MAX_WORKERS)
    _setting("NUMBA_NUM_THREADS", _numba.NUMBA_NUM_THREADS)


def default_workers() -> int:
    """Worker threads: ``CRAWLERLIB_WORKERS`` if set, else the number of usable cores."""
    check_environment()
    env = _setting("CRAWLERLIB_WORKERS", os.environ.get("CRAWLERLIB_WORKERS"), MAX_WORKERS)
    if env:
        return env
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_all(run_one, n_runs: int, workers: int | None = None, progress: bool | str = False, stop=None) -> None:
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
    stop : ndarray, optional
        The stop flag the runs' kernels poll (:func:`new_stop_flag`); raised on Ctrl-C.
    """
    check_environment()
    workers = min(n_runs, workers or default_workers())
    bar = progress_bar(progress, n_runs, "runs", "run")
    pool = ThreadPoolExecutor(max_workers=workers)
    pending = {pool.submit(run_one, k) for k in range(n_runs)}
    try:
        while pending:
            done, pending = wait(pending, timeout=0.05, return_when=FIRST_COMPLETED)
            for future in done:
                future.result()  # re-raises a run's exception here
                bar.update()
    except BaseException:
        if stop is not None:
            stop[0] = 1
        for future in pending:
            future.cancel()
        raise
    finally:
        pool.shutdown(wait=True)  # after a stop, the kernels return within one check interval
        bar.close()


def run_chunks(run_chunk, n_runs: int, workers: int | None = None, stop=None) -> None:
    """Call ``run_chunk(indices)`` on one contiguous share of ``range(n_runs)`` per worker thread.

    For runs too short to dispatch one by one (a few milliseconds or less): each share is one
    compiled call that loops over its runs. The results are those of :func:`run_all`.
    """
    chunks = np.array_split(np.arange(n_runs), min(n_runs, workers or default_workers()))
    run_all(lambda c: run_chunk(chunks[c]), len(chunks), stop=stop)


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
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
    try:
        futures = [pool.submit(function, **kwargs) for kwargs in calls]
        results = [f.result() for f in futures]
    except BaseException:  # Ctrl-C reaches only this process: end the workers rather than wait for them
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return results
