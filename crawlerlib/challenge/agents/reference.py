"""The course's reference agent for the challenge: a model-based learner that uses what the crawler
offers and nothing the protocol does not give it (one file, NumPy only).

What it assumes, and where each assumption comes from:

* **The joints' structure** (the ``info`` the harness passes): the grid of (arm, hand) buckets, the
  four moves' effects on it, and that a move past the end of a range stays put and pays 0. So the
  agent knows where each *move* leads before it tries it; it does not know what a move pays, nor
  whether the floor slips.
* **Determinism of the rewards**: the reward of a move carried out from a state is always the same
  (true on a slippery floor too: what slips is the move, not its reward), so one visit learns a pair.
* **A model that generalises the reward**: a move and its inverse pay exactly opposite amounts (the
  body is dragged back by as much as it was pushed), so every step teaches two pairs.
* **Slips are learned, not assumed away**: from each observed next state the agent infers which move
  was carried out, and counts, over all states at once, how often each commanded move becomes each
  carried one. It plans in expectation over those counts (identity until a slip is seen).

Exploration is optimism, as R-MAX's, but on the reward only (the transitions are known): a pair not
yet tried is assumed to pay ``OPTIMISM`` times the largest reward seen so far (so the scale comes
from the data: the 9 x 13 crawler pays four times more per move than the 36 x 52 one). After each
new reward, ``SWEEPS`` sweeps of value iteration (γ = ``GAMMA``) update the values, warm-started.
"""

from __future__ import annotations

import numpy as np

#: an untried pair is assumed to pay this fraction of the largest |reward| seen so far
OPTIMISM = 0.25
#: discount of the planner, as every model-based agent of the course
GAMMA = 0.99
#: value-iteration sweeps after each change of the model (warm-started, as the course's R-MAX)
SWEEPS = 10
#: a positive optimism before any reward has been seen: untried pairs win ties, nothing more
TIE_BREAK = 1e-9


class ReferenceAgent:
    def __init__(self, n_arm: int, n_hand: int, deltas, seed: int):
        self.rng = np.random.default_rng(seed)
        n = n_arm * n_hand
        i, j = np.divmod(np.arange(n), n_hand)
        deltas = np.asarray(deltas, dtype=np.int64)
        self.n_actions = len(deltas)
        T = np.empty((n, self.n_actions), dtype=np.int64)
        for a, (di, dj) in enumerate(deltas):
            ni, nj = i + di, j + dj
            inside = (ni >= 0) & (ni < n_arm) & (nj >= 0) & (nj < n_hand)
            T[:, a] = np.where(inside, ni * n_hand + nj, np.arange(n))
        self.T_rows = T.tolist()
        self.T = np.ascontiguousarray(T.T)  # move-major, see _plan
        # the inverse of each move: the move whose delta is its opposite (-1 if it has none)
        self.inverse = [next((b for b in range(len(deltas)) if (deltas[b] == -deltas[a]).all()), -1)
                        for a in range(len(deltas))]
        self.known = self.T == np.arange(n)  # a move past the edge stays put and pays 0
        self.known_rows = self.known.tolist()  # the same, as lists: the per-step checks read these (no NumPy scalar)
        self.reward = np.zeros((self.n_actions, n))
        self.largest = 0.0
        self.carried = np.eye(self.n_actions).tolist()  # counts: commanded move (row) -> move carried out (column)
        self.slipped = False
        self.V = np.zeros(n)
        self.steps, self.next_refresh = 0, 1
        self.decided = {}
        self.dirty = True

    # --- the model ---------------------------------------------------------------------------------
    def _learn(self, s: int, c: int, r: float) -> None:
        if not self.known_rows[c][s]:
            self.known_rows[c][s] = True
            self.known[c, s] = True
            self.reward[c, s] = r
            self.largest = max(self.largest, abs(r))
            self.dirty = True

    def _carried_move(self, s: int, a: int, s_next: int) -> int:
        row = self.T_rows[s]
        if row[a] == s_next:
            return a
        for c in range(self.n_actions):
            if row[c] == s_next:
                return c
        return -1  # a next state no move leads to: not the crawler's structure; learn nothing from it

    def _plan(self) -> None:
        # the tables are kept move-major, (n_actions, n_states): a max over the moves is then an elementwise
        # maximum of four rows, 25 times faster in NumPy than a max along a short last axis
        optimism = max(OPTIMISM * self.largest, TIE_BREAK)
        rhat = np.where(self.known, self.reward, optimism)
        if self.slipped:
            step = self._expected_step(rhat)
        else:
            def step(V):
                return rhat + GAMMA * V[self.T]
        V = self.V
        for _ in range(SWEEPS):
            V_new = step(V).max(axis=0)
            if np.array_equal(V_new, V):
                break
            V = V_new
        self.V = V
        self.Q = step(V)
        self.decided.clear()  # each state's greedy actions, worked out when the state is visited (see greedy)
        self.dirty = False

    def _expected_step(self, rhat):
        """V ↦ Q on a slippery floor: Q(a, s) = Σ_k p_k(a) (r̂(s, c_k) + γ V(T(s, c_k))) over the moves c_k that
        the commanded a has been seen to become, with the odds p_k(a) counted. The reward part does not change
        between sweeps and is summed once; each sum runs in a fixed order (no BLAS product, the same floats on
        every CPU)."""
        counts = np.array(self.carried)
        odds = counts / counts.sum(axis=1, keepdims=True)
        outcomes = [[(c, odds[a, c]) for c in range(self.n_actions) if odds[a, c] > 0] for a in range(self.n_actions)]
        K = max(len(o) for o in outcomes)
        moves = np.tile(np.arange(self.n_actions), (K, 1))  # moves[k, a]: the k-th move a becomes (weight 0 if none)
        weights = np.zeros((K, self.n_actions, 1))
        for a, o in enumerate(outcomes):
            for k, (c, p) in enumerate(o):
                moves[k, a], weights[k, a] = c, p
        reward = weights[0] * rhat[moves[0]]
        for k in range(1, K):
            reward = reward + weights[k] * rhat[moves[k]]

        def step(V):
            after = V[self.T]  # the value after each move; outcome k of a is the row of the move it became
            future = weights[0] * after[moves[0]]
            for k in range(1, K):
                future = future + weights[k] * after[moves[k]]
            return reward + GAMMA * future

        return step

    # --- the protocol ------------------------------------------------------------------------------
    def greedy(self, state: int) -> list:
        """The greedy actions in ``state``, all of them when tied (the harness scores the tie rule).

        Worked out for a state when it is first visited after a plan, not for every state at every plan:
        while the agent explores it re-plans almost every step, and visits one state in between."""
        if self.dirty:
            self._plan()
        ties = self.decided.get(state)
        if ties is None:
            q = self.Q[:, state].tolist()
            best = max(q)
            ties = self.decided[state] = [a for a in range(self.n_actions) if q[a] == best]
        return ties

    def act(self, state: int) -> int:
        ties = self.greedy(state)
        return ties[0] if len(ties) == 1 else ties[int(self.rng.integers(len(ties)))]

    def observe(self, state: int, action: int, reward: float, next_state: int) -> None:
        c = self._carried_move(state, action, next_state)
        if c < 0:
            return
        if c != action and not self.slipped:
            self.slipped = True
            self.dirty = True
        if next_state != state or self.T_rows[state][action] == state:
            self.carried[action][c] += 1  # a stay-put outcome is ambiguous unless the move was an edge move
        self.steps += 1
        if self.slipped and self.steps == self.next_refresh:  # the slip odds, re-planned at steps 2, 4, 8, …
            self.next_refresh *= 2
            self.dirty = True
        self._learn(state, c, reward)
        back = self.inverse[c]
        if back >= 0 and next_state != state:
            self._learn(next_state, back, -reward)


def make_agent(n_states: int, n_actions: int, seed: int, *, info=None):
    if info is None:
        raise ValueError("the reference agent needs the harness's info (the grid and the moves' deltas)")
    if info["n_arm"] * info["n_hand"] != n_states or len(info["deltas"]) != n_actions:
        raise ValueError(f"info {info!r} does not match n_states={n_states}, n_actions={n_actions}")
    return ReferenceAgent(info["n_arm"], info["n_hand"], info["deltas"], seed)
