"""Grade an agent on a split: every (variant, seed) run in its own process, scored against the optimum.

>>> from crawlerlib import challenge
>>> grading = challenge.grade("my_agent.py", challenge.public_split())
>>> print(grading.report())
>>> challenge.leaderboard.append(grading.row())

Each run is one task, :func:`run_task`, which starts the run's process (:mod:`.harness`), scores the
trace (:mod:`.scoring`) and returns the :class:`~.scoring.SeedScore`: metrics, not the reward array.
By default the tasks run from this process on one thread per core (each thread only waits for its
run's process). Any ``concurrent.futures.Executor`` can run them instead (``executor=``): a
``ProcessPoolExecutor``, dask.distributed's ``Client.get_executor()``, or a Ray adapter. The agent
travels as its source text, so a cluster's workers need no shared file system; they need
crawlerlib installed. The scores are the same wherever the tasks run: each run depends on the agent
file, its variant and its seed alone.
"""

from __future__ import annotations

import datetime
import threading
import time
from concurrent.futures import Executor, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from .. import _validate
from . import baselines as _baselines
from . import harness, scoring
from .harness import Limits
from .protocol import AgentFile
from .splits import Split, Variant


@dataclass(frozen=True)
class Grading:
    """The scores of one agent on one split."""

    name: str
    kind: str  # "agent" or "baseline"
    sha256: str
    split: Split
    scores: tuple  # SeedScore per run, in the split's order
    summaries: tuple  # VariantSummary per variant
    wall_seconds: float
    timestamp: str

    @property
    def ok(self) -> bool:
        return all(s.ok for s in self.scores)

    @property
    def score(self) -> float:
        """The ranking score: the worst variant's upper end of the median t85's interval (inf: never)."""
        return scoring.ranking_key(self.summaries)[0]

    @property
    def failures(self) -> list:
        return [s for s in self.scores if not s.ok]

    def row(self) -> dict:
        """The board's row (JSON-ready)."""
        from .leaderboard import course_version

        key = scoring.ranking_key(self.summaries)
        first = self.failures[0] if self.failures else None
        return dict(name=self.name, kind=self.kind, sha256=self.sha256, course_version=course_version(),
                    split=self.split.name, status="ok" if self.ok else "failed",
                    failure=None if first is None else f"{first.variant} run {first.run}: {first.reason.splitlines()[0]}",
                    score=None if key[0] == float("inf") else key[0], tiebreak=-key[1],
                    variants=[s.row() for s in self.summaries], runs=[s.row(self.split.public) for s in self.scores],
                    wall_seconds=round(self.wall_seconds, 3), timestamp=self.timestamp)

    def report(self) -> str:
        """A few lines for people: each variant's medians and the failures, with their reasons."""
        lines = [f"{self.name} on split {self.split.name}: "
                 + ("every run completed" if self.ok else f"{len(self.failures)} of {len(self.scores)} runs FAILED")
                 + f", {self.wall_seconds:.1f} s"]
        for s in self.summaries:
            greedy = "" if s.greedy_pct is None else f", greedy_v {s.greedy_pct.median:.1f} % of v*"
            lines.append(f"  {s.variant} (v* = {s.v_star:.4f}, {s.n} seeds x {s.budget:,} steps): median t85 "
                         f"{scoring.never_text(s.t85.median, s.budget)} [90 % interval "
                         f"{scoring.never_text(s.t85.low, s.budget)}, {scoring.never_text(s.t85.high, s.budget)}], "
                         f"max_v {s.max_v_pct.median:.1f} % of v*{greedy}")
        score = "never" if self.score == float("inf") else f"{self.score:,.0f}"
        lines.append(f"  ranking score: {score} (the weakest variant's upper end of the median t85's interval)")
        for f in self.failures:
            lines.append(f"  FAILED {f.variant} run {f.run} ({f.kind}): {f.reason.splitlines()[0]}")
        return "\n".join(lines)


def run_task(agent: AgentFile, variant: Variant, run: int, seed: int, limits: Limits, stop=None) -> scoring.SeedScore:
    """One run of ``agent``: its process, then its scores (a task an executor can run anywhere)."""
    outcome = harness.run(agent, variant.mdp, variant.budget, seed, limits, stop=stop)
    if not outcome.ok:
        return scoring.failed_run(variant, run, seed, outcome.kind, outcome.reason, outcome.step, outcome.rewards,
                                  outcome.seconds)
    return scoring.score_run(variant, run, seed, outcome.rewards, outcome.greedy, outcome.seconds, outcome.loop_seconds)


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


def _gather(submit, tasks, executor, progress, label):
    """Results of ``submit(pool, *task)`` for every task, in order; Ctrl-C stops every run within a second."""
    from tqdm.auto import tqdm

    stop = threading.Event()
    own = executor is None
    pool = ThreadPoolExecutor(max_workers=_workers()) if own else executor
    bar = tqdm(total=len(tasks), desc=label, unit="run", leave=False, disable=not progress)
    futures = []
    try:  # submitting is inside: a Ctrl-C between two submissions stops (and cancels) the runs already submitted
        for task in tasks:
            futures.append(submit(pool, task, stop if own else None))
        results = []
        for future in futures:
            results.append(future.result())
            bar.update()
        return results
    except BaseException:
        stop.set()  # the running runs' supervisors kill their processes and return
        for future in futures:
            future.cancel()
        raise
    finally:
        bar.close()
        if own:
            pool.shutdown(wait=True)


def _workers() -> int:
    from ..parallel import default_workers

    return default_workers()


def _check(split, executor, progress):
    if not isinstance(split, Split):
        raise ValueError(f"split={split!r} is invalid: expected a Split (challenge.public_split() or heldout_split(secret))")
    if executor is not None and not isinstance(executor, Executor) and not callable(getattr(executor, "submit", None)):
        raise ValueError(f"executor={executor!r} is invalid: expected a concurrent.futures.Executor (or None)")
    return _validate.flag("progress", progress)


def grade(agent, split: Split, limits: Limits | None = None, executor: Executor | None = None, progress: bool = False,
          name: str | None = None) -> Grading:
    """Grade ``agent`` (a path to its file, or an :class:`AgentFile`) on every run of ``split``.

    Parameters
    ----------
    agent : path or AgentFile
    split : Split
    limits : Limits, optional
        Per-run limits (default :class:`Limits`'s).
    executor : concurrent.futures.Executor, optional
        Runs the tasks (default: threads of this process, one per core).
    progress : bool
        A progress bar over the runs.
    name : str, optional
        The board's name for the agent (default: the file's stem).
    """
    agent = agent if isinstance(agent, AgentFile) else AgentFile.read(agent, name)
    if name is not None and agent.name != name:
        agent = AgentFile(name, agent.source, agent.sha256)
    limits = Limits() if limits is None else limits
    if not isinstance(limits, Limits):
        raise ValueError(f"limits={limits!r} is invalid: expected a challenge.Limits")
    progress = _check(split, executor, progress)
    started = time.monotonic()
    scores = _gather(lambda pool, task, stop: pool.submit(run_task, agent, *task, limits, **({"stop": stop} if stop else {})),
                     split.runs, executor, progress, agent.name)
    return _grading(agent.name, "agent", agent.sha256, split, scores, time.monotonic() - started)


def _grading(name, kind, sha256, split, scores, seconds) -> Grading:
    summaries = tuple(scoring.summarize(v, [s for s in scores if s.variant == v.name]) for v in split.variants)
    return Grading(name, kind, sha256, split, tuple(scores), summaries, seconds, _now())


def grade_baseline(name: str, split: Split, executor: Executor | None = None, progress: bool = False) -> Grading:
    """Grade the course's baseline ``name`` (a key of :data:`crawlerlib.challenge.baselines.BASELINES`) on ``split``:
    one task per variant, each training the variant's seeds as one population."""
    baseline = _baselines.get(name)
    progress = _check(split, executor, progress)
    started = time.monotonic()
    tasks = [(v, [(k, seed) for k, seed in enumerate(v.seeds)]) for v in split.variants]
    per_variant = _gather(lambda pool, task, stop: pool.submit(_baselines.run_baseline, name, *task), tasks, executor,
                          progress, name)
    scores = [s for group in per_variant for s in group]
    return _grading(name, "baseline", baseline.sha256, split, scores, time.monotonic() - started)


def example_path() -> Path:
    """The course's example agent (ε-greedy Q-learning in plain Python), a file to copy."""
    from .protocol import bundled

    return bundled("q_learning_example")
