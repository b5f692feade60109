"""How fast the machine was while the notebooks ran, so that a slow build can be told from slow code.

The machines here are virtual and shared: the same notebooks take 70 s at one moment and 95 s at
another. Two readings, both cheap and neither using the course's code:

* ``probe_ms()``: a fixed piece of single-core work (SHA-256 of 8 MB, best of three). The build
  takes it before each notebook; the benchmark takes it again, so the two can be compared.
* ``cpu_ticks()``: the kernel's CPU accounting (``/proc/stat``). Its *steal* column counts the time
  the hypervisor ran someone else while this machine wanted a CPU: the host's contention, measured.
"""

from __future__ import annotations

import hashlib
import time
from pathlib import Path

_DATA = bytes(range(256)) * (1 << 15)  # 8 MB
_STAT_FIELDS = 8  # user nice system idle iowait irq softirq steal


def probe_ms() -> float:
    """Milliseconds for SHA-256 over 8 MB, the best of three: lower is a faster machine right now."""
    times = []
    for _ in range(3):
        started = time.perf_counter()
        hashlib.sha256(_DATA).digest()
        times.append(time.perf_counter() - started)
    return round(1000 * min(times), 2)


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
    (``{name: {"probe_ms", "steal_ticks", "ticks"}}``, as the build writes them); None without readings."""
    rows = [readings[n] for n in names if n in readings]
    if not rows:
        return None
    probes = sorted(r["probe_ms"] for r in rows)
    middle = len(probes) // 2
    median = probes[middle] if len(probes) % 2 else (probes[middle - 1] + probes[middle]) / 2
    ticks = sum(r["ticks"] for r in rows)
    steal = None if ticks <= 0 else round(100 * sum(r["steal_ticks"] for r in rows) / ticks, 1)
    return {"notebooks": len(rows), "probe_ms": round(median, 2), "steal_percent": steal}
