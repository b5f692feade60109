"""Where the course writes its outputs: ``figures/`` and ``build/`` at the project's root."""

from __future__ import annotations

import os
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


def figures_dir() -> Path:
    path = project_root() / "figures"
    path.mkdir(parents=True, exist_ok=True)
    return path


def build_dir(*parts: str) -> Path:
    path = project_root().joinpath("build", *parts)
    path.mkdir(parents=True, exist_ok=True)
    return path
