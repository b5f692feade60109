"""Run one agent for one seed in a process of its own, with limits, and say plainly what happened.

Each run starts a fresh Python (``_sandbox.py``, standard library and NumPy only) so that runs
cannot leak state into each other (the scores do not depend on the order or the machine the runs
take) and so that a crash, a hang or a runaway allocation ends that run only. The limits, as the
contests' start-up and move timeouts:

* **wall clock** for the whole run (the parent kills the process group);
* **CPU time** (``RLIMIT_CPU``, the kernel's signal) and **memory** (``RLIMIT_AS``, address space);
* **start-up** (importing the file and ``make_agent``) and **per call** (each ``act``, ``observe``,
  ``greedy``) wall-clock budgets, checked by a timer signal in the child;
* **output**: what the agent prints is read by the parent and capped; past the cap the run ends.

Every failure becomes an :class:`Outcome` with ``ok=False``, a ``kind`` and a one-line ``reason``;
nothing raises. **This is not a security sandbox**: the agent runs as the grader's user, can read
and write its files, open sockets and start processes. Grade code you would run yourself.
"""

from __future__ import annotations

import json
import os
import selectors
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _validate
from ..physics import SLIP_ACTION
from ..tables import start_state, tables
from .protocol import AgentFile, agent_info

SANDBOX = Path(__file__).with_name("_sandbox.py")
#: a fixed key under each run's seed for the floor's slips, apart from the agent's own streams
FLOOR_STREAM = 0x666C6F6F72  # "floor"
#: the printed output kept in an outcome (the rest is counted, not kept)
KEPT_OUTPUT = 2000


@dataclass(frozen=True)
class Limits:
    """What one run (one agent, one seed) may use. Seconds are wall-clock unless named CPU.

    Parameters
    ----------
    wall_seconds : float > 0
        The whole run: start-up, every step, the greedy queries.
    cpu_seconds : int ≥ 1
        CPU time of the run's process (``RLIMIT_CPU``).
    memory_mb : int ≥ 256
        Address space of the run's process (``RLIMIT_AS``), in MiB. Python with NumPy takes about 200; a JIT
        compiler (numba) reserves far more address space than it uses, so an agent using one needs more.
    startup_seconds, step_seconds : float > 0
        Importing the file and ``make_agent``; each later call into the agent.
    output_bytes : int ≥ 0
        What the agent may print (stdout and stderr together).
    """

    wall_seconds: float = 120.0
    cpu_seconds: int = 120
    memory_mb: int = 2048
    startup_seconds: float = 10.0
    step_seconds: float = 1.0
    output_bytes: int = 64 * 1024

    def __post_init__(self):
        _validate.real("wall_seconds", self.wall_seconds, low=0.0, low_open=True)
        _validate.integer("cpu_seconds", self.cpu_seconds, low=1)
        _validate.integer("memory_mb", self.memory_mb, low=256)
        _validate.real("startup_seconds", self.startup_seconds, low=0.0, low_open=True)
        _validate.real("step_seconds", self.step_seconds, low=0.0, low_open=True)
        _validate.integer("output_bytes", self.output_bytes, low=0)

    @property
    def tick_seconds(self) -> float:
        """How often the child's watchdog looks: a quarter of the tighter call budget, at most 50 ms."""
        return min(0.05, self.step_seconds / 4, self.startup_seconds / 4)


@dataclass(frozen=True)
class Outcome:
    """What one run did.

    Attributes
    ----------
    ok : bool
        The agent ran its whole budget (and answered ``greedy`` if it has it) within every limit.
    kind, reason : str or None
        Why it failed: ``kind`` one of :data:`FAILURE_KINDS`, ``reason`` a sentence.
    step : int or None
        The step at which it failed, if it failed in the loop.
    rewards : ndarray
        The reward of every step run (all ``budget`` of them when ``ok``).
    greedy : ndarray of uint8 (n_states, n_actions) or None
        The actions ``greedy(s)`` named for each state.
    output : str
        The start of what the agent printed; ``output_bytes_total`` counts all of it.
    seconds, loop_seconds, startup_seconds : float
        Wall time of the run (as the parent saw it), of the loop and of the start-up (as the child measured).
    """

    ok: bool
    kind: str | None
    reason: str | None
    step: int | None
    rewards: np.ndarray
    greedy: np.ndarray | None
    output: str = ""
    output_bytes_total: int = 0
    seconds: float = 0.0
    loop_seconds: float | None = None
    startup_seconds: float | None = None
    details: dict = field(default_factory=dict)


#: every way a run can fail: the child's (the agent's code) and the parent's (the process)
FAILURE_KINDS = ("import", "protocol", "exception", "invalid-action", "step-time", "startup-time", "memory",
                 "wall-time", "cpu-time", "output", "crashed", "no-result", "interrupted")


def floor_slips(seed: int, budget: int, slip: float) -> np.ndarray:
    """The steps at which the floor slips in run ``seed``: a bool per step, from the seed alone."""
    seed = _validate.integer("seed", seed, low=0)
    budget = _validate.positive_int("budget", budget)
    slip = _validate.real("slip", slip, low=0.0, high=1.0, high_open=True)
    if slip == 0:
        return np.zeros(budget, dtype=bool)
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(FLOOR_STREAM,)))
    return rng.random(budget) < slip


def _child_environment() -> dict:
    keep = {k: os.environ[k] for k in ("PATH", "HOME", "LANG", "LC_ALL", "TMPDIR") if k in os.environ}
    one_thread = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS",
                                  "NUMBA_NUM_THREADS", "VECLIB_MAXIMUM_THREADS")}
    # a fixed hash seed: an agent iterating over a set of strings makes the same choices in every run
    return keep | one_thread | dict(PYTHONHASHSEED="0", PYTHONIOENCODING="utf-8", PYTHONUNBUFFERED="1",
                                    PYTHONDONTWRITEBYTECODE="1", NUMPY_MADVISE_HUGEPAGE="0", MPLBACKEND="Agg")


def run(agent: AgentFile, mdp, budget: int, seed: int, limits: Limits | None = None, stop=None) -> Outcome:
    """Run ``agent`` on ``mdp`` for ``budget`` steps with ``seed``, in a process of its own.

    The floor's slips (if ``mdp.slip`` > 0) come from :func:`floor_slips`; the agent receives
    ``seed`` and, if it asks, :func:`crawlerlib.challenge.protocol.agent_info`. ``stop`` (a
    ``threading.Event``) ends the run within a quarter of a second when it is set (Ctrl-C in the grader).
    """
    if not isinstance(agent, AgentFile):
        raise ValueError(f"agent={agent!r:.80} is invalid: expected an AgentFile (AgentFile.read(path))")
    T, R = tables(mdp)
    start = start_state(mdp, None)
    budget = _validate.positive_int("budget", budget)
    seed = _validate.integer("seed", seed, low=0, high=2**63 - 1)
    limits = Limits() if limits is None else limits
    if not isinstance(limits, Limits):
        raise ValueError(f"limits={limits!r} is invalid: expected a challenge.Limits")
    slip = float(getattr(mdp, "slip", 0.0))
    slipped = floor_slips(seed, budget, slip)
    with tempfile.TemporaryDirectory(prefix="crawler-challenge-") as folder:
        agent_path, result_path = Path(folder) / "agent.py", Path(folder) / "result.npz"
        agent_path.write_text(agent.source, encoding="utf-8")
        task = dict(n_states=int(T.shape[0]), n_actions=int(T.shape[1]), budget=budget, seed=seed, start=start,
                    slip=slip > 0, slip_action=SLIP_ACTION.tolist(), info=agent_info(mdp, budget),
                    agent_path=str(agent_path), result_path=str(result_path),
                    memory_bytes=limits.memory_mb * 2**20, cpu_seconds=limits.cpu_seconds,
                    startup_seconds=limits.startup_seconds, step_seconds=limits.step_seconds,
                    tick_seconds=limits.tick_seconds)
        payload = (json.dumps(task).encode() + b"\n" + T.astype(np.int64).tobytes() + R.astype(np.float64).tobytes()
                   + (slipped.astype(np.uint8).tobytes() if slip > 0 else b""))
        return _supervise(payload, result_path, T.shape, limits, folder, stop)


def _supervise(payload: bytes, result_path: Path, shape, limits: Limits, folder: str, stop) -> Outcome:
    started = time.monotonic()
    proc = subprocess.Popen([sys.executable, "-s", "-P", str(SANDBOX)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, cwd=folder, env=_child_environment(), start_new_session=True)
    kept, total, killed = bytearray(), 0, None
    try:
        try:
            proc.stdin.write(payload)
            proc.stdin.close()
        except BrokenPipeError:  # the child died before reading its task: its exit status says why
            pass
        deadline = started + limits.wall_seconds
        fd = proc.stdout.fileno()
        with selectors.DefaultSelector() as selector:
            selector.register(fd, selectors.EVENT_READ)
            while killed is None:
                remaining = deadline - time.monotonic()
                if stop is not None and stop.is_set():
                    killed = ("interrupted", "the grading was interrupted")
                    break
                if remaining <= 0:
                    killed = ("wall-time", f"the run took longer than its wall-clock limit of {limits.wall_seconds:g} s")
                    break
                events = selector.select(min(remaining, 0.25))
                if not events:
                    if proc.poll() is not None:
                        break  # exited; a process it started may still hold the pipe open
                    continue
                chunk = os.read(fd, 65536)
                if not chunk:
                    break
                total += len(chunk)
                if len(kept) < KEPT_OUTPUT:
                    kept += chunk[: KEPT_OUTPUT - len(kept)]
                if total > limits.output_bytes:
                    killed = ("output", f"the agent printed more than its output limit of {limits.output_bytes:,} bytes")
        if killed is None:
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                killed = ("wall-time", f"the run took longer than its wall-clock limit of {limits.wall_seconds:g} s")
    finally:
        if killed is not None or proc.poll() is None:
            _kill(proc)
        proc.stdout.close()
    seconds = time.monotonic() - started
    output = kept.decode("utf-8", errors="replace")
    common = dict(output=output, output_bytes_total=total, seconds=seconds)
    if killed is not None:
        return Outcome(False, killed[0], killed[1], None, np.zeros(0), None, **common)
    result = _read_result(result_path, *shape)
    if result is None:
        kind, reason = _exit_reason(proc.returncode, limits)
        return Outcome(False, kind, reason + _tail(output), None, np.zeros(0), None, **common)
    status, rewards, greedy = result
    ok = status["status"] == "ok"
    return Outcome(ok, None if ok else status["kind"], None if ok else status["reason"], status["step"], rewards, greedy,
                   loop_seconds=status.get("loop_seconds"), startup_seconds=status.get("startup_seconds"),
                   details=dict(greedy_seconds=status.get("greedy_seconds"), child_seconds=status.get("seconds")), **common)


def _kill(proc) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)  # the whole group: whatever the agent started goes too
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def _read_result(path: Path, n_states: int, n_actions: int):
    """(status, rewards, greedy mask or None) from the child's result file: a JSON line, then raw bytes."""
    try:
        data = path.read_bytes()
        head, _, body = data.partition(b"\n")
        status = json.loads(head)
        n = 8 * status["steps"]
        rewards = np.frombuffer(body[:n], dtype=np.float64).copy()
        greedy = None
        if status["greedy"]:
            greedy = np.frombuffer(body[n:n + n_states * n_actions], dtype=np.uint8).reshape(n_states, n_actions).copy()
        return status, rewards, greedy
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _exit_reason(code: int, limits: Limits) -> tuple[str, str]:
    if code is not None and code < 0:
        sig = -code
        if sig == signal.SIGXCPU:
            return "cpu-time", f"the run used more than its CPU-time limit of {limits.cpu_seconds} s"
        if sig == signal.SIGKILL:
            return "crashed", ("the process was killed (SIGKILL): the CPU-time hard limit, or the system's "
                               "out-of-memory killer")
        return "crashed", f"the process crashed with {signal.Signals(sig).name}"
    return "no-result", (f"the process exited with status {code} before the harness's result was written "
                         "(the agent called sys.exit or os._exit, or the interpreter failed)")


def _tail(output: str) -> str:
    lines = [line for line in output.strip().splitlines() if line.strip()]
    return f"; it printed: {lines[-1][:200]}" if lines else ""


#: the cheapest agent there is: the harness's own cost per step is the loop time of this one
NULL_AGENT = '''
class Agent:
    def act(self, state):
        return 0

    def observe(self, state, action, reward, next_state):
        pass


def make_agent(n_states, n_actions, seed):
    return Agent()
'''


def harness_cost(mdp, budget: int = 200_000, seed: int = 0) -> float:
    """Seconds per step of the harness's own loop: a run of an agent that does nothing (its two calls
    included, the cheapest any agent's can be), as the child measured its loop."""
    outcome = run(AgentFile.from_source(NULL_AGENT, "null agent"), mdp, budget, seed)
    if not outcome.ok:
        raise RuntimeError(f"the null agent failed: {outcome.reason}")
    return outcome.loop_seconds / budget
