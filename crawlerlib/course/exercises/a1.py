"""Appendix A1, A slippery floor: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import physics
from ...mdp import CrawlerMDP
from .base import call, close, exercise, real


@exercise("A1.1", "the backup of a slippery move", signature="slippery_backup(T, R, V, s, a, p, gamma)",
          answer_in=("planning.stochastic._backup",),
          hint="Two outcomes: the move a itself with probability 1 − p, and physics.SLIP_ACTION[a] with probability p. "
               "Each contributes its reward plus γ times the value of the state it leads to.")
def slippery_backup(answer):
    rng = np.random.default_rng(21)
    mdp = CrawlerMDP(5, 7)
    for _ in range(12):
        p, gamma = float(rng.uniform(0.05, 0.5)), 0.9
        V = rng.normal(size=mdp.n_states)
        s, a = int(rng.integers(mdp.n_states)), int(rng.integers(4))
        slipped = physics.SLIP_ACTION[a]
        truth = (1 - p) * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + p * (mdp.R[s, slipped] + gamma * V[mdp.T[s, slipped]])
        got = real(call(answer, mdp.T.copy(), mdp.R.copy(), V.copy(), s, a, p, gamma), "the backup, a number")
        if close(got, truth):
            continue
        if close(got, mdp.R[s, a] + gamma * V[mdp.T[s, a]]):
            return False, "you left out the slip: with probability p the move made is the next one of the cycle"
        if close(got, p * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + (1 - p) * (mdp.R[s, slipped] + gamma * V[mdp.T[s, slipped]])):
            return False, "the weights are swapped: the commanded move happens with probability 1 − p"
        inverse = physics.INVERSE_ACTION[a]
        if close(got, (1 - p) * (mdp.R[s, a] + gamma * V[mdp.T[s, a]]) + p * (mdp.R[s, inverse] + gamma * V[mdp.T[s, inverse]])):
            return False, "a slip is not the opposite move: it is the next of arm up → hand up → arm down → hand down"
        if close(got, (1 - p) * (mdp.R[s, a] + V[mdp.T[s, a]]) + p * (mdp.R[s, slipped] + V[mdp.T[s, slipped]])):
            return False, "γ is missing: each outcome is worth its reward plus γ times the value of where it leads"
        if close(got, (1 - p) * mdp.R[s, a] + p * mdp.R[s, slipped] + gamma * V[mdp.T[s, a]]):
            return False, ("the slip changes where the move leads too: the slipped outcome continues from "
                           "T[s, slipped], not T[s, a]")
        return False, f"(s, a) = ({s}, {a}), p = {p:.2f}: expected {truth:.4f}, got {got:.4f}"
    return True, "the backup of a slippery move, (1 − p)·[r + γV(s′)] + p·[r̃ + γV(s̃′)], is right on 12 cases"


EXERCISES = (slippery_backup,)
