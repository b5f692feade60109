"""The child process of the challenge's harness: it runs one agent for one seed and writes what happened.

This file is run as a script (``python -s -P _sandbox.py``), not imported from the package: it needs
only the standard library (not even NumPy: a pure-Python agent's process starts in a few hundredths of
a second), and the agent cannot reach the environment's tables through ``crawlerlib`` (importing it is
refused here). The parent
(:mod:`crawlerlib.challenge.harness`) sends, on standard input, one JSON line describing the run and
then the raw tables and the floor's slips; the child

1. sets its own CPU-time and memory limits (``resource.RLIMIT_CPU``, ``RLIMIT_AS``);
2. loads the agent's file and calls ``make_agent(n_states, n_actions, seed[, info=…])`` within the
   start-up budget;
3. owns the loop: ``a = agent.act(s)``, the move (or its slip) read from the tables,
   ``agent.observe(s, a, r, s')``, for ``budget`` steps, each within the per-step budget;
4. asks the agent's optional ``greedy(s)`` for every state;
5. writes a JSON status line, then the rewards (float64) and the greedy actions (a byte per pair) to the
   result file, raw.

A failure of the agent (an exception, an invalid action, a step over its budget, running out of
memory) is reported in the result with its step; a failure of the whole process (a crash, the CPU
limit's signal, ``os._exit``) is diagnosed by the parent from the exit status. This is a harness for
honest code, not a security sandbox: the agent runs with the grader's rights.
"""

from __future__ import annotations

import importlib.abc
import importlib.util
import inspect
import json
import numbers
import os
import random
import resource
import signal
import sys
import time
import traceback
from array import array

#: how the result file says an agent failed (the parent turns each into a sentence)
FAILURES = ("import", "protocol", "exception", "invalid-action", "step-time", "startup-time", "memory")
#: the longest traceback text kept in a result
TRACEBACK_CHARS = 1500


class StepTimeout(BaseException):
    """Raised inside the agent's code when one call has run longer than its budget.

    A ``BaseException``, so that an agent's ``except Exception`` does not swallow it; an agent that
    catches everything is caught at its next return (the watchdog's flag stays set)."""


class _NoCourse(importlib.abc.MetaPathFinder):
    """Refuses to import ``crawlerlib``: an agent learns from its own experience, not from the tables."""

    def find_spec(self, name, path=None, target=None):
        if name == "crawlerlib" or name.startswith("crawlerlib."):
            raise ImportError("crawlerlib is not importable by a challenge agent: it learns from its own experience")
        return None


class _Watchdog:
    """A wall-clock budget for each call into the agent, checked by a timer signal every ``tick`` seconds.

    The loop bumps ``calls`` before each call; the handler raises :class:`StepTimeout` when the same
    call has been running for longer than its budget. No clock is read on the loop's path."""

    def __init__(self):
        self.calls, self.budget = 0, 1.0
        self._seen, self._since = -1, 0.0
        self.fired = False

    def start(self, tick: float) -> None:
        signal.signal(signal.SIGALRM, self._handler)
        signal.setitimer(signal.ITIMER_REAL, tick, tick)

    def stop(self) -> None:
        signal.setitimer(signal.ITIMER_REAL, 0, 0)

    def _handler(self, signum, frame):
        now = time.monotonic()
        if self.calls != self._seen:
            self._seen, self._since = self.calls, now
        elif now - self._since > self.budget:
            self.fired = True
            raise StepTimeout()


class AgentFailure(Exception):
    def __init__(self, kind: str, message: str, step: int | None = None):
        super().__init__(message)
        self.kind, self.message, self.step = kind, message, step


def _describe(error: BaseException) -> str:
    text = "".join(traceback.format_exception(type(error), error, error.__traceback__)[-6:])
    return text[-TRACEBACK_CHARS:]


def _call(watchdog: _Watchdog, timeout_kind: str, what: str, function, *args):
    """``function(*args)`` as one call of the agent, its failures turned into :class:`AgentFailure`
    (a call over its budget into one of kind ``timeout_kind``)."""
    watchdog.calls += 1
    try:
        out = function(*args)
    except StepTimeout:
        raise AgentFailure(timeout_kind, f"{what} ran longer than its budget of {watchdog.budget:g} s") from None
    except MemoryError:
        raise AgentFailure("memory", f"{what} ran out of memory (the memory limit)") from None
    except BaseException as error:  # SystemExit and KeyboardInterrupt from the agent's code too
        raise AgentFailure("exception", f"{what} raised {type(error).__name__}: {error}\n{_describe(error)}") from None
    if watchdog.fired:  # the agent swallowed the StepTimeout
        raise AgentFailure(timeout_kind, f"{what} ran longer than its budget of {watchdog.budget:g} s")
    return out


def _load(path: str):
    spec = importlib.util.spec_from_file_location("challenge_agent", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["challenge_agent"] = module
    spec.loader.exec_module(module)
    return module


class _GymnasiumStyle:
    """A Gymnasium-tutorial agent (``get_action(obs)``, ``update(obs, action, reward, terminated, next_obs)``)
    seen through the course's protocol; the crawler never terminates, so ``terminated`` is always False."""

    def __init__(self, agent):
        self.agent = agent
        self.act = agent.get_action
        if hasattr(agent, "greedy"):
            self.greedy = agent.greedy

    def observe(self, state, action, reward, next_state):
        self.agent.update(state, action, reward, False, next_state)


def _protocol(agent):
    """The agent itself if it has ``act`` and ``observe``, an adapter for a Gymnasium-style one, or a failure."""
    if callable(getattr(agent, "act", None)) and callable(getattr(agent, "observe", None)):
        return agent
    if callable(getattr(agent, "get_action", None)) and callable(getattr(agent, "update", None)):
        return _GymnasiumStyle(agent)
    raise AgentFailure("protocol", f"make_agent returned {type(agent).__name__}, which has neither act() and observe() "
                       "nor get_action() and update()")


def _action(value, n_actions: int, step: int, what: str) -> int:
    # NumPy's integers count as integers (they register with numbers.Integral); its bool does not, nor does bool
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value < n_actions:
        text = repr(value)
        raise AgentFailure("invalid-action", f"{what} returned {text[:80]}: expected an integer action in "
                           f"[0, {n_actions - 1}]", step)
    return int(value)


def _greedy_mask(agent, n_states: int, n_actions: int, watchdog) -> bytearray | None:
    """A byte per (state, action), state-major: 1 for the actions ``agent.greedy(s)`` names; None without it."""
    greedy = getattr(agent, "greedy", None)
    if greedy is None:
        return None
    mask = bytearray(n_states * n_actions)
    for s in range(n_states):
        out = _call(watchdog, "step-time", f"greedy({s})", greedy, s)
        actions = [out]
        if not isinstance(out, (numbers.Integral, str, bytes)):
            try:
                actions = list(out)  # several actions: any of them, uniformly
            except TypeError:
                pass
        if len(actions) == 0:
            raise AgentFailure("invalid-action", f"greedy({s}) returned no action", None)
        for a in actions:
            mask[s * n_actions + _action(a, n_actions, None, f"greedy({s})")] = 1
    return mask


def _episode(agent, T, R, start: int, budget: int, slip_action, slipped, watchdog, rewards) -> int:
    """The loop the harness owns. Returns the number of steps run (the budget unless the agent failed)."""
    act, observe = agent.act, agent.observe
    n_actions = len(T[0])
    s = start
    for t in range(budget):
        watchdog.calls += 1
        try:
            a = act(s)
            if a.__class__ is not int or not 0 <= a < n_actions:  # the fast test; the full one names the problem
                a = _action(a, n_actions, t, f"act({s})")
            move = slip_action[a] if slipped[t] else a
            s_next, r = T[s][move], R[s][move]
            watchdog.calls += 1
            observe(s, a, r, s_next)
        except AgentFailure as failure:
            failure.step = t
            raise
        except StepTimeout:
            raise AgentFailure("step-time", f"step {t} ran longer than its budget of {watchdog.budget:g} s", t) from None
        except MemoryError:
            raise AgentFailure("memory", f"step {t} ran out of memory (the memory limit)", t) from None
        except BaseException as error:
            raise AgentFailure("exception", f"step {t}: the agent raised {type(error).__name__}: {error}\n"
                               f"{_describe(error)}", t) from None
        if watchdog.fired:
            raise AgentFailure("step-time", f"step {t} ran longer than its budget of {watchdog.budget:g} s", t)
        rewards[t] = r
        s = s_next
    return budget


def _limit(kind, value) -> None:
    soft, hard = value
    resource.setrlimit(kind, (soft, hard))


def main() -> int:
    stdin = sys.stdin.buffer
    task = json.loads(stdin.readline())
    n_states, n_actions, budget = task["n_states"], task["n_actions"], task["budget"]
    T, R = array("q"), array("d")  # little-endian, as the parent wrote them (the machine's order; both are the same machine)
    T.frombytes(stdin.read(n_states * n_actions * 8))
    R.frombytes(stdin.read(n_states * n_actions * 8))
    T = [T[k:k + n_actions].tolist() for k in range(0, n_states * n_actions, n_actions)]
    R = [R[k:k + n_actions].tolist() for k in range(0, n_states * n_actions, n_actions)]
    slipped = [b != 0 for b in stdin.read(budget)] if task["slip"] else [False] * budget
    stdin.close()
    os.close(0)

    if task["memory_bytes"]:
        _limit(resource.RLIMIT_AS, (task["memory_bytes"], task["memory_bytes"]))
    if task["cpu_seconds"]:
        _limit(resource.RLIMIT_CPU, (task["cpu_seconds"], task["cpu_seconds"] + 2))
    sys.meta_path.insert(0, _NoCourse())
    seed = task["seed"]
    random.seed(seed)  # an agent that forgets its seed still gives the same scores run after run (NumPy's below)

    watchdog = _Watchdog()
    watchdog.budget = task["startup_seconds"]
    watchdog.start(task["tick_seconds"])
    rewards = array("d", bytes(8 * budget))
    status = dict(status="ok", kind=None, reason=None, step=None, steps=0, startup_seconds=None, loop_seconds=None)
    greedy = None
    started = time.perf_counter()
    try:
        try:
            module = _load(task["agent_path"])
        except StepTimeout:
            raise AgentFailure("startup-time", f"importing the agent's file took longer than {watchdog.budget:g} s") from None
        except MemoryError:
            raise AgentFailure("memory", "importing the agent's file ran out of memory") from None
        except BaseException as error:
            raise AgentFailure("import", f"the agent's file failed to import: {type(error).__name__}: {error}\n"
                               f"{_describe(error)}") from None
        if "numpy" in sys.modules:  # the file imported NumPy: its global generator is seeded too
            sys.modules["numpy"].random.seed(seed % 2**32)
        make = getattr(module, "make_agent", None)
        if not callable(make):
            raise AgentFailure("protocol", "the agent's file defines no make_agent(n_states, n_actions, seed)")
        try:
            parameters = inspect.signature(make).parameters
        except (TypeError, ValueError):
            parameters = {}
        takes_info = "info" in parameters or any(p.kind is p.VAR_KEYWORD for p in parameters.values())
        args = (n_states, n_actions, seed)
        agent = _call(watchdog, "startup-time", "make_agent", (lambda *a: make(*a, info=task["info"])) if takes_info else make, *args)
        agent = _protocol(agent)
        status["startup_seconds"] = time.perf_counter() - started
        watchdog.budget = task["step_seconds"]
        loop_started = time.perf_counter()
        status["steps"] = _episode(agent, T, R, task["start"], budget, task["slip_action"], slipped, watchdog, rewards)
        status["loop_seconds"] = time.perf_counter() - loop_started
        greedy = _greedy_mask(agent, n_states, n_actions, watchdog)
        status["greedy_seconds"] = time.perf_counter() - loop_started - status["loop_seconds"]
    except AgentFailure as failure:
        status.update(status="failed", kind=failure.kind, reason=failure.message, step=failure.step)
        if failure.step is not None:
            status["steps"] = failure.step
    finally:
        watchdog.stop()
    agent = module = None  # free the agent's memory before writing (after a MemoryError especially)
    status["seconds"] = time.perf_counter() - started
    status["greedy"] = greedy is not None
    with open(task["result_path"], "wb") as out:
        out.write(json.dumps(status).encode() + b"\n")
        out.write(rewards[: status["steps"]].tobytes())
        if greedy is not None:
            out.write(greedy)
    return 0


if __name__ == "__main__":
    sys.exit(main())
