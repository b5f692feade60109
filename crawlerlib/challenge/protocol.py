"""The agent protocol of the challenge: what a student's file defines, and what it is told.

An agent is **one Python file** that defines ::

    def make_agent(n_states, n_actions, seed, *, info=None):   # info is optional: omit it if unused
        return MyAgent(...)

returning an object with two methods, and optionally a third::

    agent.act(state) -> action                        # an int in 0 … n_actions − 1
    agent.observe(state, action, reward, next_state)  # what the step did
    agent.greedy(state) -> action or list of actions  # optional: the policy it would follow now

The harness owns the loop and counts the steps: from the start state it calls ``act``, carries out
the move (on a slippery floor, perhaps another one), and calls ``observe`` with the reward, for the
split's budget. States are ints ``0 … n_states − 1``. The agent never sees the tables ``T`` and
``R``, the optimum v*, the floor's slip probability or which variant it is on; it may not import
``crawlerlib`` (the harness refuses it). A Gymnasium-style agent works too: an object with
``get_action(obs)`` and ``update(obs, action, reward, terminated, next_obs)`` (``terminated`` is
always False: the crawler never ends).

**What the agent is told** (``info``, a dict, passed only if ``make_agent`` accepts ``info``): the
structure a student could read off the course's pages, and nothing measured:

* ``n_arm``, ``n_hand``: the grid of joint buckets, state ``s = i · n_hand + j``;
* ``actions`` and ``deltas``: each action's name and its (Δi, Δj) on the grid; a move past the end
  of a range leaves the state unchanged with reward 0 (``edge``);
* ``budget``: the steps the run will last (an ε schedule can be scaled to it).

**greedy(state)** answers "what would you do now, without exploring?". The harness calls it once
for every state after the last step, and scores that policy exactly: greedy_v, the long-run velocity
from the start state. Returning several actions means "any of these, uniformly" (the course's tie
rule). An agent without ``greedy`` gets no greedy_v; act() is not used for it, because an exploring
act() is not the policy the agent has learned, and calling it would change the agent.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

from ..physics import ACTION_DELTAS, ACTION_NAMES

#: the largest agent file accepted (a student's agent is a page of code; this stops a wrong path early)
MAX_SOURCE_BYTES = 1_000_000

EDGE_RULE = "a move past the end of a range leaves the state unchanged, with reward 0"


def agent_info(mdp, budget: int) -> dict:
    """The ``info`` every agent may receive for a run on ``mdp`` of ``budget`` steps (JSON-ready)."""
    return dict(n_arm=int(mdp.n_arm), n_hand=int(mdp.n_hand), budget=int(budget), actions=list(ACTION_NAMES),
                deltas=ACTION_DELTAS.tolist(), state="s = i * n_hand + j (i: arm bucket, j: hand bucket)",
                edge=EDGE_RULE)


@dataclass(frozen=True)
class AgentFile:
    """An agent's source, read once: its ``name``, ``source`` text and ``sha256`` (of the bytes)."""

    name: str
    source: str
    sha256: str

    @classmethod
    def read(cls, path, name: str | None = None) -> AgentFile:
        """Read the agent at ``path`` (a ``.py`` file); ``name`` defaults to the file's stem."""
        p = Path(path) if isinstance(path, (str, Path)) else None
        if p is None or p.suffix != ".py" or not p.is_file():
            raise ValueError(f"path={path!r} is invalid: expected an existing agent file ending in .py")
        data = p.read_bytes()
        if len(data) > MAX_SOURCE_BYTES:
            raise ValueError(f"path={path!r} is invalid: {len(data):,} bytes, at most {MAX_SOURCE_BYTES:,} are accepted")
        try:
            source = data.decode("utf-8")
        except UnicodeDecodeError:
            raise ValueError(f"path={path!r} is invalid: expected a UTF-8 text file") from None
        return cls(_name(p.stem if name is None else name), source, hashlib.sha256(data).hexdigest())

    @classmethod
    def from_source(cls, source: str, name: str) -> AgentFile:
        """An agent given as text (tests, the course's page)."""
        if not isinstance(source, str) or not source.strip():
            raise ValueError(f"source={source!r:.60} is invalid: expected the non-empty text of an agent file")
        data = source.encode("utf-8")
        if len(data) > MAX_SOURCE_BYTES:
            raise ValueError(f"source is invalid: {len(data):,} bytes, at most {MAX_SOURCE_BYTES:,} are accepted")
        return cls(_name(name), source, hashlib.sha256(data).hexdigest())


def _name(name) -> str:
    if not isinstance(name, str) or not name.strip() or len(name) > 80 or any(c in name for c in "\n\r\t"):
        raise ValueError(f"name={name!r} is invalid: expected a one-line name of 1 to 80 characters")
    return name.strip()


def bundled(name: str) -> Path:
    """The path of one of the course's own agent files: ``"q_learning_example"`` or ``"reference"``."""
    folder = Path(__file__).with_name("agents")
    if not isinstance(name, str) or not name.isidentifier() or name.startswith("_") or not (folder / f"{name}.py").is_file():
        raise ValueError(f"name={name!r} is invalid: expected one of {sorted(p.stem for p in folder.glob('[a-z]*.py'))}")
    return folder / f"{name}.py"
