"""The class challenge: students write an agent, the course grades it against the exact optimum.

* :mod:`.protocol`: the agent file a student writes (``make_agent``, ``act``, ``observe``, ``greedy``)
  and what it is told (:func:`~.protocol.agent_info`);
* :mod:`.splits`: the public split (published seeds) and the held-out one (seeds from a secret, variants
  unseen);
* :mod:`.harness`: one run in a process of its own, with wall-clock, CPU, memory, start-up, per-step
  and output limits (not a security sandbox);
* :mod:`.scoring`: t85, max_v and greedy_v against v*, medians with the course's intervals, and the
  conservative ranking score;
* :mod:`.grader`: every run of a split, on this machine's cores or any ``concurrent.futures.Executor``;
* :mod:`.leaderboard`: the append-only board, and its ranked views;
* :mod:`.baselines`: the course's agents as baseline rows; ``agents/``: the example agent and the
  course's reference agent (files, as a student's).

The challenge depends on the library (mdp, planning, metrics, agents) and never on the course layer.
"""

from . import baselines, harness, leaderboard, protocol, scoring, splits
from .grader import Grading, example_path, grade, grade_baseline
from .harness import Limits
from .protocol import AgentFile, agent_info, bundled
from .splits import Split, Variant, heldout_split, public_split

__all__ = [
    "AgentFile", "Grading", "Limits", "Split", "Variant", "agent_info", "baselines", "bundled", "example_path", "grade",
    "grade_baseline", "harness", "heldout_split", "leaderboard", "protocol", "public_split", "scoring", "splits",
]
