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


@exercise("A1.2", "how often m visits show no slip", signature="none_slipped(p, m)",
          hint="Each visit of a pair slips with probability p, independently of the others. What must happen on every "
               "one of the m visits for the model to have seen no slip at all, and how do the chances of independent "
               "events combine?")
def none_slipped(answer):
    for p in (0.05, 0.1, 0.2, 0.3, 0.5):
        for m in (3, 5, 2, 1):  # m = 1 last: there several mistakes give the right number
            truth = (1 - p) ** m
            got = real(call(answer, p, m), "a probability (a number)")
            if close(got, truth, 1e-12):
                continue
            ways = [(p ** m, "that is the chance that all m visits slipped: the model needs all m not to"),
                    (1 - (1 - p) ** m, "that is the chance that at least one visit slipped: the question is the opposite"),
                    (1 - p * m, "the m visits are independent: their chances multiply, they do not add"),
                    ((1 - p) * m, "the m visits are independent: their chances multiply, they do not add"),
                    (1 - p, "that is one visit: the model averages m, and every one of them must show no slip"),
                    ((1 - p) ** (m - 1), "off by one: m visits, each without a slip, is (1 − p) taken m times"),
                    (m * p * (1 - p) ** (m - 1), "that is the chance that exactly one of the m visits slipped")]
            for value, why in ways:
                if close(got, value, 1e-12) and not close(value, truth, 1e-12):
                    return False, f"p = {p}, m = {m}: {why}"
            if not 0 <= got <= 1:
                return False, f"p = {p}, m = {m}: got {got:.4g}, which is not a probability (it must lie in [0, 1])"
            return False, f"p = {p}, m = {m}: expected {truth:.4f}, got {got:.4f}"
    return True, "right on 20 cases: m independent visits show no slip with probability (1 − p)^m"


EXERCISES = (slippery_backup, none_slipped)
