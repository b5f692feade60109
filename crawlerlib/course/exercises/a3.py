"""Appendix A3, Learned world models: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, exercise, whole


@exercise("A3.1", "a model's prediction as a table entry", signature="predicted_next_state(s, d_arm, d_hand, n_arm, n_hand)",
          answer_in=("agents.world_model.WorldModel.tables",),
          forms=("np.clip(np.rint(arm + d_arm), 0, n_arm - 1)",),
          hint="Undo the state index first: which arm and hand buckets does s stand for? Then move each by its "
               "predicted change to the nearest bucket, keep it on the grid, and index the result again.")
def predicted_next_state(answer):
    rng = np.random.default_rng(23)
    cases = [(0, -0.8, -0.9), (6 * 7 - 1, 0.9, 0.7)]  # corners pushed outwards: the clip matters
    cases += [(int(rng.integers(42)), float(rng.uniform(-1.4, 1.4)), float(rng.uniform(-1.4, 1.4))) for _ in range(30)]
    n_arm, n_hand = 6, 7
    for s, d_arm, d_hand in cases:
        d_arm, d_hand = (d if abs(abs(d) % 1 - 0.5) > 0.05 else d + 0.1 for d in (d_arm, d_hand))  # no ties at .5
        i, j = divmod(s, n_hand)
        i2, j2 = min(max(int(np.rint(i + d_arm)), 0), n_arm - 1), min(max(int(np.rint(j + d_hand)), 0), n_hand - 1)
        truth = i2 * n_hand + j2
        got = whole(call(answer, s, d_arm, d_hand, n_arm, n_hand), "a state index (an int)")
        if got == truth:
            continue
        raw_i, raw_j = int(np.rint(i + d_arm)), int(np.rint(j + d_hand))
        if got == raw_i * n_hand + raw_j or not 0 <= got < n_arm * n_hand:
            return False, (f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): a joint cannot go past its last bucket; "
                           "clip each angle to its range before combining them")
        if got == int(np.clip(np.floor(i + d_arm), 0, n_arm - 1)) * n_hand + int(np.clip(np.floor(j + d_hand), 0, n_hand - 1)):
            return False, (f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): round to the nearest bucket (np.rint), do not "
                           "truncate (int() and floor cut the fraction off)")
        if got == i2 * n_arm + j2 or got == j2 * n_arm + i2:
            return False, "the state index is arm · n_hand + hand (the hand varies fastest)"
        k, m = divmod(s, n_arm)
        if got == min(max(int(np.rint(k + d_arm)), 0), n_arm - 1) * n_hand + min(max(int(np.rint(m + d_hand)), 0), n_hand - 1):
            return False, "s = arm · n_hand + hand, so divmod(s, n_hand) gives (arm, hand), not divmod(s, n_arm)"
        return False, f"s = {s}, Δ = ({d_arm:.2f}, {d_hand:.2f}): expected state {truth}, got {got}"
    return True, "the predicted next state (rounded, clipped, re-indexed) is right on 32 cases, corners included"


EXERCISES = (predicted_next_state,)
