"""Numba set-up shared by every jitted kernel: where the compile cache lives, and the decorators
(``jit``, ``jit_inline``) that use it. The kernels' random generator is :mod:`crawlerlib.rng`."""

from __future__ import annotations

import os
import tempfile
import warnings
from pathlib import Path


def _writable(folder: Path) -> bool:
    """Whether ``folder`` exists or can be made, and a file can be written in it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder):
            pass
        return True
    except OSError:
        return False


def _cache_setting() -> bool:
    """Choose where numba caches compiled kernels; False means no cache (compile at each start).

    numba caches next to the source when it can write there. For a read-only install it needs
    a per-user folder, set through NUMBA_CACHE_DIR before numba is first imported. A folder is
    used only after a test write succeeds; if none can be written, the kernels still run,
    uncached, and one warning says so. (A shared temporary folder is never used: another user
    could plant compiled code there.)
    """
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if chosen:
        if _writable(Path(chosen)):
            return True
        reason = f"NUMBA_CACHE_DIR={chosen!r} cannot be written"
    else:
        if _writable(Path(__file__).resolve().parent / "__pycache__"):
            return True
        per_user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "crawlerlib-numba"
        if _writable(per_user):
            os.environ["NUMBA_CACHE_DIR"] = str(per_user)
            return True
        reason = f"neither the package folder nor {per_user} can be written"
    warnings.warn(f"crawlerlib: {reason}; numba kernels run without a compile cache (each start compiles them)",
                  RuntimeWarning, stacklevel=3)
    return False


CACHE = _cache_setting()

#: NUMBA_NUM_THREADS as set when crawlerlib was imported. numba refuses a value that is not a positive
#: integer with a traceback from its own import; such a value is hidden from that import and refused by
#: name instead, before any run starts (:func:`crawlerlib.parallel.check_environment`)
NUMBA_NUM_THREADS = os.environ.get("NUMBA_NUM_THREADS")
if NUMBA_NUM_THREADS is not None and not (NUMBA_NUM_THREADS.strip().isdigit() and int(NUMBA_NUM_THREADS) > 0):
    del os.environ["NUMBA_NUM_THREADS"]

import numba  # noqa: E402  (must follow the cache set-up)

jit = numba.njit(cache=CACHE, nogil=True)
#: for the small helpers of the hot loops: inlined into the caller at numba's IR level
jit_inline = numba.njit(cache=CACHE, nogil=True, inline="always")
