"""Act 2, The setup: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ... import physics
from ...mdp import CrawlerMDP
from .base import call, close, exercise, matching, real, whole


def _moves(n: int = 400, seed: int = 2):
    rng = np.random.default_rng(seed)
    th = rng.uniform(*physics.ARM_RANGE, (n, 2))
    ph = rng.uniform(*physics.HAND_RANGE, (n, 2))
    return th[:, 0], ph[:, 0], th[:, 1], ph[:, 1]


@exercise("2.1", "the four cases of the displacement", signature="my_displacement(theta0, phi0, theta1, phi1)",
          answer_in=("physics.displacement",),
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
    answers = np.array([real(call(answer, float(th0[k]), float(ph0[k]), float(th1[k]), float(ph1[k])), "Δ, a number")
                        for k in range(len(th0))])
    wrong = np.flatnonzero(~np.isclose(answers, truth, rtol=0, atol=1e-7))
    if not wrong.size:
        return True, f"all {len(th0)} moves, across the four cases, give the right Δ"
    bad_cases = [name for name, mask in cases.items() if mask[wrong].any()]
    k = wrong[0]
    got = answers[k]
    sign = " (the sign is flipped: Δ is d0 − d1 when the tip pushes back)" if close(got, -truth[k], 1e-7) else ""
    return False, (f"{len(wrong)} of {len(th0)} moves are wrong, in the case(s): {'; '.join(bad_cases)}. "
                   f"For example θ0={th0[k]:.3f}, φ0={ph0[k]:.3f} → θ1={th1[k]:.3f}, φ1={ph1[k]:.3f}: "
                   f"expected {truth[k]:.4f}, got {got:.4f}{sign}")

@exercise("2.2", "the state index", signature="encode(i, j, n_arm, n_hand)", answer_in=("mdp.CrawlerMDP.encode",),
          hint="Count the states in order: all the hand buckets of arm bucket 0 first, then those of arm bucket 1, "
               "and so on. How many states come before arm bucket i?")
def encode(answer):
    cases = [(i, j, n_arm, n_hand) for n_arm, n_hand in ((36, 52), (9, 13), (5, 3))
             for i, j in ((0, 0), (n_arm - 1, n_hand - 1), (n_arm // 2, n_hand // 2), (1, 2 % n_hand), (n_arm - 1, 0))]
    answers = [whole(call(answer, *case), "a state index (an int)") for case in cases]
    truth = [CrawlerMDP(n_arm, n_hand).encode(i, j) for i, j, n_arm, n_hand in cases]
    if answers == truth:
        return True, "the state index is right at three resolutions, corners included"
    variants = {
        "you ran the arm fastest; the course runs the hand fastest (each arm bucket covers n_hand consecutive states)":
            [j * n_arm + i for i, j, n_arm, n_hand in cases],
        "you multiplied by n_arm: each arm bucket covers n_hand states, one per hand bucket":
            [i * n_arm + j for i, j, n_arm, n_hand in cases],
        "states count from 0: the first state, arm bucket 0 and hand bucket 0, is state 0":
            [t + 1 for t in truth],
    }
    likely = matching(answers, variants, lambda a, b: a == b)
    k = next(k for k, (got, want) in enumerate(zip(answers, truth)) if got != want)
    i, j, n_arm, n_hand = cases[k]
    return False, (f"{likely + ': ' if likely else ''}({i}, {j}) on {n_arm} × {n_hand}: expected state {truth[k]}, "
                   f"got {answers[k]}")


# ---------------------------------------------------------------- 2.3: predict, then look

PAIR_TOLERANCE = 0.1  # a prediction, not a measurement


def _pair_and_state_shares():
    from ...mdp import CrawlerMDP

    R = CrawlerMDP().R
    return float(np.mean(R <= 1e-12)), float(np.mean(R.max(axis=1) <= 1e-12))


@exercise("2.3", "predict how many moves pay nothing", signature="predicted_share()",
          hint="Count moves, not states. From a state with the tip in the air, which of the four moves can earn anything? "
               "From a state with the tip on the ground, how many of the four drag the body forward, and what do the others do?")
def predicted_share(answer):
    got = real(call(answer), "a share between 0 and 1")
    pairs, states = _pair_and_state_shares()
    if 1 < got <= 100:
        return False, f"you returned {got:g}: the question asks for a share between 0 and 1 (measured {pairs:.2f})"
    if not 0 <= got <= 1:
        return False, f"a share is between 0 and 1; you returned {got:g}"
    if abs(got - pairs) <= PAIR_TOLERANCE:
        return True, (f"you predicted {got:.0%}, the map says {pairs:.0%} of the moves earn nothing or slide the body back: "
                      f"most actions, from most states, do nothing useful, as the study says")
    if abs(got - states) <= 0.05:
        return False, (f"you predicted {got:.0%}, close to the share of *states* from which no move pays ({states:.0%}); "
                       f"counted by move it is {pairs:.0%}: even where one move pays, the other three mostly do not "
                       "(lifting the hand, or pushing back)")
    if got < pairs:
        return False, (f"you predicted {got:.0%}, measured {pairs:.0%}: fewer moves pay than that. Each move changes one joint "
                       "by one bucket; with the tip in the air nothing pays, and on the ground only the moves that drag the "
                       "body forward do, not the ones that lift or push back")
    return False, (f"you predicted {got:.0%}, measured {pairs:.0%}: more moves pay than that. Wherever the tip is on the "
                   "ground some move drags the body forward, and the tip is on the ground in a large part of the grid")


EXERCISES = (displacement, encode, predicted_share)
