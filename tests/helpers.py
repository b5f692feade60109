"""Small hand-made models shared by the tests, and a loader for the scripts they test."""

import importlib.util
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_info

SCRIPTS = Path(__file__).resolve().parents[1] / "scripts"


def load_script(name: str):
    """``scripts/<name>.py`` as a module (the scripts are run, not installed)."""
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def blas_threads() -> list:
    """The thread count of every loaded BLAS library, as threadpoolctl reports it."""
    return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]


class TinyMDP:
    """A hand-made deterministic MDP given by its tables."""

    def __init__(self, T, R, start=0):
        self.T = np.asarray(T, dtype=np.int64)
        self.R = np.asarray(R, dtype=np.float64)
        self.start = start
        self.n_states, self.n_actions = self.T.shape
