"""Small hand-made models shared by the tests, and a loader for the scripts they test."""

import importlib.util
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_info

from crawlerlib import course

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = ROOT / "scripts"
#: the course's notebooks, acts then appendices, from the act registry (tests/test_scripts.py checks the folder)
NOTEBOOKS = [ROOT / "notebooks" / f"{name}.py" for name in course.NOTEBOOKS]


def load_script(name: str):
    """``scripts/<name>.py`` as a module (the scripts are run, not installed), able to import its siblings."""
    if str(SCRIPTS) not in sys.path:
        sys.path.insert(0, str(SCRIPTS))
    spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # as an import would (a dataclass of the script looks its module up there)
    spec.loader.exec_module(module)
    return module


def _default_sigint():
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interruptible(args, **kwargs) -> subprocess.Popen:
    """``subprocess.Popen(args, …)`` for a child that Ctrl-C (SIGINT) must reach.

    A job started in the background (``bash scripts/test.sh &``, ``nohup``, some CI runners) runs with
    SIGINT ignored, and a child inherits that: Python then installs no KeyboardInterrupt handler at all.
    The child gets SIGINT's default disposition back before it starts, whatever the test's own was.
    """
    return subprocess.Popen(args, preexec_fn=_default_sigint, **kwargs)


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
