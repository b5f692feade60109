"""Where the course writes its outputs: ``figures/`` and ``build/`` at the project's root."""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path


def project_root() -> Path:
    """``CRAWLERLIB_ROOT`` if set, else the nearest folder above the working directory that
    holds both ``pyproject.toml`` and ``notebooks/``, else the working directory."""
    env = os.environ.get("CRAWLERLIB_ROOT")
    if env:
        return Path(env)
    here = Path.cwd().resolve()
    for folder in (here, *here.parents):
        if (folder / "pyproject.toml").is_file() and (folder / "notebooks").is_dir():
            return folder
    return here


#: the environment variable that moves every seed of the course to a second, disjoint set
SEED_BASE_VARIABLE = "CRAWLERLIB_SEED_BASE"


def seed_base() -> int:
    """The offset added to every seed the notebooks use (0 unless ``CRAWLERLIB_SEED_BASE`` is set).

    ``scripts/notebooks.py run --seed-base N`` re-runs the course on seeds N, N+1, … to test
    whether its verdicts depend on the particular seeds; its figures and claims then go to
    ``build/seeds-N/`` so the committed figures are never overwritten.
    """
    raw = os.environ.get(SEED_BASE_VARIABLE, "0")
    try:
        base = int(raw)
    except ValueError:
        base = -1
    if base < 0:
        raise ValueError(f"{SEED_BASE_VARIABLE}={raw!r} is invalid: expected a non-negative integer")
    return base


def _outputs() -> Path:
    base = seed_base()
    return project_root() if base == 0 else project_root() / "build" / f"seeds-{base}"


def figures_dir() -> Path:
    path = _outputs() / "figures"
    path.mkdir(parents=True, exist_ok=True)
    return path


def build_dir(*parts: str) -> Path:
    path = project_root().joinpath("build", *parts)
    path.mkdir(parents=True, exist_ok=True)
    return path


def results_dir(*parts: str) -> Path:
    """Like :func:`build_dir`, for results that depend on the seeds (``build/seeds-N/…`` off the main set)."""
    path = (project_root() / "build" if seed_base() == 0 else _outputs()).joinpath(*parts)
    path.mkdir(parents=True, exist_ok=True)
    return path


@contextmanager
def locked(folder: Path):
    """Hold an exclusive lock on ``folder/.lock`` for the ``with`` block: several processes that each read, change
    and replace a file of ``folder`` (the claim registry, the notebook timings) then do it one after the other.
    Where ``fcntl`` does not exist (Windows) it does nothing: the course runs one notebook at a time there."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    with open(Path(folder) / ".lock", "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
