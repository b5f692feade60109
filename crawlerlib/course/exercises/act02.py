"""Act 2, The setup: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import physics
from ...mdp import CrawlerMDP
from .base import call, close, exercise


def _moves(n: int = 400, seed: int = 2):
    rng = np.random.default_rng(seed)
    th = rng.uniform(*physics.ARM_RANGE, (n, 2))
    ph = rng.uniform(*physics.HAND_RANGE, (n, 2))
    return th[:, 0], ph[:, 0], th[:, 1], ph[:, 1]


@exercise("2.1", "the four cases of the displacement",
          hint="Compute the tip before and after with physics.tip_position, then d = √(x² + y²). Decide the case from "
               "the signs of y0 and y1 as in the table of section 1; the crossing point x_c comes from the end that is "
               "in the air.")
def displacement(answer):
    th0, ph0, th1, ph1 = _moves()
    x0, y0 = physics.tip_position(th0, ph0)
    x1, y1 = physics.tip_position(th1, ph1)
    truth = physics.displacement(th0, ph0, th1, ph1)
    cases = {"on the ground throughout (y1 < 0, y0 ≤ 0)": (y1 < 0) & (y0 <= 0),
             "coming down (y1 < 0, y0 > 0)": (y1 < 0) & (y0 > 0),
             "in the air throughout (y1 ≥ 0, y0 ≥ 0)": (y1 >= 0) & (y0 >= 0),
             "lifting off (y1 ≥ 0, y0 < 0)": (y1 >= 0) & (y0 < 0)}
    wrong = []
    for k in range(len(th0)):
        got = call(answer, float(th0[k]), float(ph0[k]), float(th1[k]), float(ph1[k]))
        if not close(got, truth[k], 1e-7):
            wrong.append(k)
    if not wrong:
        return True, f"all {len(th0)} moves, across the four cases, give the right Δ"
    bad_cases = [name for name, mask in cases.items() if mask[wrong].any()]
    k = wrong[0]
    got = float(call(answer, float(th0[k]), float(ph0[k]), float(th1[k]), float(ph1[k])))
    sign = " (the sign is flipped: Δ is d0 − d1 when the tip pushes back)" if close(got, -truth[k], 1e-7) else ""
    return False, (f"{len(wrong)} of {len(th0)} moves are wrong, in the case(s): {'; '.join(bad_cases)}. "
                   f"For example θ0={th0[k]:.3f}, φ0={ph0[k]:.3f} → θ1={th1[k]:.3f}, φ1={ph1[k]:.3f}: "
                   f"expected {truth[k]:.4f}, got {got:.4f}{sign}")

@exercise("2.2", "the state index",
          hint="The arm bucket i changes slowest: each i covers n_hand consecutive states.")
def encode(answer):
    for n_arm, n_hand in ((36, 52), (9, 13), (5, 3)):
        mdp = CrawlerMDP(n_arm, n_hand)
        for i, j in ((0, 0), (n_arm - 1, n_hand - 1), (n_arm // 2, n_hand // 2), (1, 2 % n_hand)):
            truth = mdp.encode(i, j)
            got = call(answer, i, j, n_arm, n_hand)
            if got == truth:
                continue
            if got == j * n_arm + i:
                return False, f"({i}, {j}) on {n_arm} × {n_hand}: you ran the arm fastest; the spec runs the hand fastest, s = i·n_hand + j"
            return False, f"({i}, {j}) on {n_arm} × {n_hand}: expected state {truth}, got {got}"
    return True, "s = i·n_hand + j right at both resolutions and the corners"


EXERCISES = (displacement, encode)
