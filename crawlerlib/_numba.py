"""Numba set-up shared by every jitted kernel: where the compile cache lives (one folder per version of
the sources), and the decorators (``jit``, ``jit_inline``) that use it. The kernels' random generator is
:mod:`crawlerlib.rng`."""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import time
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


def source_stamp() -> str:
    """A digest of every source file of the package (16 hex digits).

    numba invalidates a cached kernel when the file that defines it changes, but not when a function
    it calls from another module does: after an update, a kernel could run the old version of a
    helper, with other numbers. So compiled kernels are kept in a folder named by this digest, and a
    change anywhere in the package compiles everything afresh.
    """
    digest = hashlib.sha256()
    root = Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def _is_version_folder(folder: Path) -> bool:
    """Whether ``folder`` is a cache folder of some version of the package (``crawlerlib-`` and 16 hex digits)."""
    name = folder.name
    return name.startswith("crawlerlib-") and len(name) == 27 and all(c in "0123456789abcdef" for c in name[11:])


def _prune(base: Path, keep: str, days: float = 7.0) -> None:
    """Remove the cache folders of other versions of the package not used for ``days`` days (best effort)."""
    now = time.time()
    for folder in base.glob("crawlerlib-*"):
        if _is_version_folder(folder) and folder.name != f"crawlerlib-{keep}" and now - folder.stat().st_mtime > days * 86400:
            shutil.rmtree(folder, ignore_errors=True)


def _cache_setting() -> bool:
    """Choose where numba caches compiled kernels; False means no cache (compile at each start).

    The cache is a folder ``crawlerlib-<source stamp>`` (see :func:`source_stamp`) inside
    NUMBA_CACHE_DIR when it is set, else inside the package's ``__pycache__`` when that can be
    written, else inside a per-user folder; NUMBA_CACHE_DIR is then pointed at it, before numba is
    first imported. A folder is used only after a test write succeeds; if none can be written, the
    kernels still run, uncached, and one warning says so. (A shared temporary folder is never used:
    another user could plant compiled code there.)
    """
    stamp = source_stamp()
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if chosen and _is_version_folder(Path(chosen)):
        # a child of a process that imported crawlerlib inherits the folder chosen there (a pytest worker's
        # subprocesses, the notebooks' kernels, the parallel runner's workers): its base is the folder above, not
        # the folder itself, or every child would compile every kernel again into a folder of its own inside it
        chosen = str(Path(chosen).parent)
    if chosen:
        candidates = [Path(chosen)]
        reason = f"NUMBA_CACHE_DIR={chosen!r} cannot be written"
    else:
        per_user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "crawlerlib-numba"
        candidates = [Path(__file__).resolve().parent / "__pycache__", per_user]
        reason = f"neither the package folder nor {per_user} can be written"
    for base in candidates:
        if _writable(base / f"crawlerlib-{stamp}"):
            os.environ["NUMBA_CACHE_DIR"] = str(base / f"crawlerlib-{stamp}")
            _prune(base, stamp)
            return True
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
