"""Models rebuilt from experience: random walks, the determinism probe, empirical tables."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate, physics
from .._numba import jit
from ..rng import randint, seed_states, uniform
from ..tables import start_state


@dataclass(frozen=True)
class EmpiricalModel:
    """Transition tables estimated from observed (s, a, s', r) tuples.

    Attributes
    ----------
    T : ndarray of int64 (n_states, n_actions)
        Most recently observed next state; a self-loop for pairs never tried.
    R : ndarray (n_states, n_actions)
        Mean observed reward; 0 for pairs never tried.
    counts : ndarray of int64
        How often each pair was tried.
    start : int or None
        Start state, if known.
    """

    T: np.ndarray
    R: np.ndarray
    counts: np.ndarray
    start: int | None = None

    @property
    def known(self) -> np.ndarray:
        """Boolean mask of the pairs that were tried at least once."""
        return self.counts > 0

    def mismatches(self, mdp) -> int:
        """Number of tried pairs whose next state or reward differs from ``mdp``'s tables."""
        k = self.known
        wrong = (self.T[k] != np.asarray(mdp.T)[k]) | ~np.isclose(self.R[k], np.asarray(mdp.R)[k], rtol=0, atol=1e-12)
        return int(wrong.sum())


def empirical_model(states, actions, next_states, rewards, n_states: int, n_actions: int = 4, start=None):
    """Build an :class:`EmpiricalModel` from arrays of observed transitions."""
    n_states = _validate.positive_int("n_states", n_states)
    n_actions = _validate.integer("n_actions", n_actions, low=1, high=1_000)
    _validate.memory(n_states * n_actions * 40.0, f"n_states={n_states} with n_actions={n_actions}")
    s = _validate.int_array("states", states, low=0, high=n_states - 1)
    a = _validate.int_array("actions", actions, low=0, high=n_actions - 1)
    s2 = _validate.int_array("next_states", next_states, low=0, high=n_states - 1)
    r = _validate.float_array("rewards", rewards, ndim=1)
    if not (s.shape == a.shape == s2.shape == r.shape):
        raise ValueError(f"states, actions, next_states and rewards of lengths {len(s)}, {len(a)}, {len(s2)}, {len(r)} "
                         "are invalid: expected 1-D arrays of equal length")
    if start is not None:
        start = _validate.state(start, n_states, "start")
    pair = s * n_actions + a
    counts = np.bincount(pair, minlength=n_states * n_actions)
    reward_sum = np.bincount(pair, weights=r, minlength=n_states * n_actions)
    T = np.repeat(np.arange(n_states, dtype=np.int64), n_actions)  # untried pairs: self-loops
    T[pair] = s2  # fancy assignment keeps the last observation of each pair
    R = np.divide(reward_sum, counts, out=np.zeros(n_states * n_actions), where=counts > 0)
    shape = (n_states, n_actions)
    return EmpiricalModel(T.reshape(shape), R.reshape(shape), counts.reshape(shape), start)


@jit
def _walk_buckets(n_arm, n_hand, start, rng, slip, slip_action, states, actions, next_states):
    """Uniformly random joint moves on the bucket grid, by index arithmetic alone (no tables), filling the
    three arrays; returns the state reached.

    On a slippery floor the move made is, with probability ``slip``, the next one of the cycle;
    the commanded action is what gets recorded.
    """
    s = start
    for t in range(states.shape[0]):
        a = randint(rng, 4)
        move = slip_action[a] if slip > 0.0 and uniform(rng) < slip else a
        i, j = s // n_hand, s % n_hand
        if move == 0:
            i = min(i + 1, n_arm - 1)
        elif move == 1:
            i = max(i - 1, 0)
        elif move == 2:
            j = min(j + 1, n_hand - 1)
        else:
            j = max(j - 1, 0)
        states[t], actions[t] = s, a
        s = i * n_hand + j
        next_states[t] = s
    return s


#: steps of a walk per compiled call and per block of rewards (a fraction of a second), so that Ctrl-C is
#: seen between them
WALK_CHUNK = 2**22


def random_walk(mdp, steps: int, seed: int = 0, start=None):
    """A uniformly random walk, with rewards recomputed from the continuous physics.

    Returns ``(states, actions, next_states, rewards)``; on a slippery floor (``mdp.slip``) a
    move slips as the MDP says, and ``actions`` are the commanded ones. The moves use bucket arithmetic and
    the rewards :func:`crawlerlib.physics.displacement`, so nothing is read from ``mdp.T`` or
    ``mdp.R``: the walk is an independent witness of what the tables should say.
    """
    for attribute in ("n_arm", "n_hand", "angles", "n_states"):
        if not hasattr(mdp, attribute):
            raise ValueError(f"mdp={mdp!r} is invalid: a random walk needs a CrawlerMDP (its joint geometry)")
    steps = _validate.positive_int("steps", steps)
    _validate.memory(steps * 40.0, f"steps={steps}")
    seed = _validate.integer("seed", seed, low=0)
    rng = seed_states([seed])[0]
    slip = float(getattr(mdp, "slip", 0.0))
    s, a, s2 = (np.empty(steps, dtype=np.int64) for _ in range(3))
    r = np.empty(steps)
    state = start_state(mdp, start)
    for lo in range(0, steps, WALK_CHUNK):
        part = slice(lo, lo + WALK_CHUNK)
        state = _walk_buckets(mdp.n_arm, mdp.n_hand, state, rng, slip, physics.SLIP_ACTION, s[part], a[part], s2[part])
        (th0, ph0), (th1, ph1) = mdp.angles(s[part]), mdp.angles(s2[part])
        r[part] = np.where(s[part] == s2[part], 0.0, physics.displacement(th0, ph0, th1, ph1))
    return s, a, s2, r


@dataclass(frozen=True)
class DeterminismReport:
    """Outcome of :func:`determinism_probe`.

    Attributes
    ----------
    steps : int
        Length of the random walk.
    pairs_seen, pairs_total : int
        Distinct (s, a) pairs tried, and how many exist.
    pairs_repeated : int
        Pairs tried at least twice: the only ones that can show non-determinism.
    deterministic_fraction : float
        Among repeated pairs, the fraction whose every observation gave the same (s', r).
    table_mismatches : int
        Tried pairs where the observed (s', r) differs from the MDP's compiled tables.
    model : EmpiricalModel
        The tables rebuilt from the walk.
    """

    steps: int
    pairs_seen: int
    pairs_total: int
    pairs_repeated: int
    deterministic_fraction: float
    table_mismatches: int
    model: EmpiricalModel


def determinism_probe(mdp, steps: int = 500_000, seed: int = 0) -> DeterminismReport:
    """Walk at random and check that each (s, a) always leads to the same (s', r)."""
    s, a, s2, r = random_walk(mdp, steps, seed)
    n_pairs = mdp.n_states * mdp.n_actions
    pair = s * mdp.n_actions + a
    counts = np.bincount(pair, minlength=n_pairs)
    consistent = np.ones(n_pairs, dtype=bool)
    for values in (s2.astype(float), r):
        lo = np.full(n_pairs, np.inf)
        hi = np.full(n_pairs, -np.inf)
        for start in range(0, len(pair), WALK_CHUNK):  # in blocks, so that Ctrl-C is seen between them
            block = slice(start, start + WALK_CHUNK)
            np.minimum.at(lo, pair[block], values[block])
            np.maximum.at(hi, pair[block], values[block])
        consistent &= (lo == hi) | (counts == 0)
    repeated = counts >= 2
    model = empirical_model(s, a, s2, r, mdp.n_states, mdp.n_actions, start=mdp.start)
    return DeterminismReport(
        steps=steps,
        pairs_seen=int((counts > 0).sum()),
        pairs_total=n_pairs,
        pairs_repeated=int(repeated.sum()),
        deterministic_fraction=float(consistent[repeated].mean()) if repeated.any() else float("nan"),
        table_mismatches=model.mismatches(mdp),
        model=model,
    )
