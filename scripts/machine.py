"""How fast the machine was while the notebooks ran, so that a slow build can be told from slow code.

The machines here are virtual and shared: the same notebooks take 70 s at one moment and 95 s at
another. Two readings, both cheap:

* ``probe()``: the speed of the work that dominates the acts, one tabular Q-learning run of the
  crawler (the benchmark's recipe, 1M steps, best of three), in M steps per second. The build takes
  it before each notebook; the benchmark takes it again, so the two can be compared. (A generic
  probe does not do: within one minute SHA-256 over 8 MB took 5.2-7.7 ms while this probe's run
  took 16.6-18.1 ms, and the two did not move together, a correlation of 0.19.)
* ``cpu_ticks()``: the kernel's CPU accounting (``/proc/stat``). Its *steal* column counts the time
  the hypervisor ran someone else while this machine wanted a CPU: the host's contention, measured.
"""

from __future__ import annotations

import functools
import statistics
import time
from pathlib import Path

_STAT_FIELDS = 8  # user nice system idle iowait irq softirq steal
PROBE_STEPS = 1_000_000


@functools.cache
def _crawler():
    from crawlerlib import CrawlerMDP, agents

    mdp = CrawlerMDP()
    agents.q_learning(mdp, 1000, seeds=[1], alpha=0.5, gamma=0.99)  # compiled, or loaded from the cache, once
    return mdp, agents.q_learning


def probe() -> float:
    """M steps per second of one Q-learning run of 1M steps on the crawler, the best of three: higher is faster."""
    mdp, q_learning = _crawler()
    times = []
    for _ in range(3):
        started = time.perf_counter()
        q_learning(mdp, PROBE_STEPS, seeds=[1], alpha=0.5, gamma=0.99)
        times.append(time.perf_counter() - started)
    return round(PROBE_STEPS / min(times) / 1e6, 2)


def cpu_ticks(stat_text: str | None = None) -> tuple[int, int]:
    """``(steal, total)`` clock ticks of all CPUs since boot, from ``/proc/stat``; ``(0, 0)`` where there is none."""
    if stat_text is None:
        try:
            stat_text = Path("/proc/stat").read_text()
        except OSError:
            return 0, 0
    first = stat_text.split("\n", 1)[0].split()
    if not first or first[0] != "cpu" or len(first) < 1 + _STAT_FIELDS:
        return 0, 0
    ticks = [int(x) for x in first[1:1 + _STAT_FIELDS]]
    return ticks[7], sum(ticks)


def summarize(readings: dict, names) -> dict | None:
    """The median probe and the overall steal share over the notebooks ``names`` of ``readings``
    (``{name: {"probe", "steal_ticks", "ticks"}}``, as the build writes them); None without readings."""
    rows = [readings[n] for n in names if n in readings]
    if not rows:
        return None
    ticks = sum(r["ticks"] for r in rows)
    steal = None if ticks <= 0 else round(100 * sum(r["steal_ticks"] for r in rows) / ticks, 1)
    return {"notebooks": len(rows), "probe": round(statistics.median(r["probe"] for r in rows), 2), "steal_percent": steal}


#: the environment variables that change which code paths the libraries take (the emulation test sets them)
CODE_PATH_SETTINGS = ("OPENBLAS_CORETYPE", "OPENBLAS_NUM_THREADS", "NUMBA_CPU_NAME", "NUMBA_NUM_THREADS", "GLIBC_TUNABLES",
                      "NPY_DISABLE_CPU_FEATURES", "CRAWLERLIB_WORKERS")
#: the CPU flags of each x86-64 micro-architecture level beyond the first (the psABI's levels)
X86_LEVELS = {"x86-64-v2": {"cx16", "lahf_lm", "popcnt", "pni", "sse4_1", "sse4_2", "ssse3"},
              "x86-64-v3": {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm", "movbe", "xsave"},
              "x86-64-v4": {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}}


def _cpuinfo(text: str | None = None) -> tuple[str, set]:
    """The CPU's model name and flags, from /proc/cpuinfo (or ``text``); ("", set()) where there is none."""
    if text is None:
        try:
            text = Path("/proc/cpuinfo").read_text()
        except OSError:
            text = ""
    model, flags = "", set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() in ("model name", "Model", "Hardware") and not model:
            model = value.strip()
        elif key.strip() in ("flags", "Features") and not flags:
            flags = set(value.split())
    return model, flags


def simd_level(flags: set) -> str:
    """The highest x86-64 level whose flags (and those of every level below it) are all present."""
    level = "x86-64" if flags else "unknown"
    for name, needed in X86_LEVELS.items():
        if not needed <= flags:
            break
        level = name
    return level


def describe(cpuinfo: str | None = None) -> dict:
    """What the machine is, for the build's record: the CPU, its SIMD level, the BLAS libraries and the kernel
    each chose, the versions of Python, NumPy, SciPy and numba, and any setting that picks another code path.

    The course's numbers do not depend on any of it (tests/test_every_machine.py); the record says, when
    a build differs from the committed results, on what machine it did.
    """
    import os
    import platform

    import numba
    import numpy
    import scipy
    import scipy.linalg  # noqa: F401  (loads SciPy's own OpenBLAS, so that the record lists it too)
    from threadpoolctl import threadpool_info

    model, flags = _cpuinfo(cpuinfo)
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    except ImportError:  # NumPy < 2
        from numpy.core._multiarray_umath import __cpu_dispatch__, __cpu_features__
    return {
        "cpu": model or platform.processor() or platform.machine(),
        "architecture": platform.machine(),
        "simd_level": simd_level(flags) if platform.machine() in ("x86_64", "AMD64") else ", ".join(sorted(flags)[:12]),
        "cores": os.cpu_count(),
        "blas": [{"library": i.get("internal_api"), "version": i.get("version"), "kernel": i.get("architecture"),
                  "threads": i.get("num_threads"), "file": Path(i.get("filepath", "")).name}
                 for i in threadpool_info() if i.get("user_api") == "blas"],
        "numpy_simd": [name for name in __cpu_dispatch__ if __cpu_features__.get(name)],
        "versions": {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
                     "numba": numba.__version__, "libc": " ".join(platform.libc_ver())},
        "settings": {name: os.environ[name] for name in CODE_PATH_SETTINGS if name in os.environ},
    }


def record_lines(record: dict) -> list:
    """The record of :func:`describe` as a few lines of text."""
    blas = "; ".join(f"{b['library']} {b['version']} ({b['file']}) with its {b['kernel']} kernel, {b['threads']} threads"
                     for b in record.get("blas", [])) or "none loaded"
    versions = ", ".join(f"{k} {v}" for k, v in record.get("versions", {}).items())
    settings = ", ".join(f"{k}={v}" for k, v in record.get("settings", {}).items()) or "none"
    return [f"  CPU: {record.get('cpu')} ({record.get('architecture')}, {record.get('simd_level')}, {record.get('cores')} cores)",
            f"  BLAS: {blas}",
            f"  NumPy's SIMD targets in use: {', '.join(record.get('numpy_simd', [])) or 'baseline only'}",
            f"  versions: {versions}", f"  settings that pick other code paths: {settings}"]
