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
