"""Appendix A3, Learned world models: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise, real, whole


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


@exercise("A3.2", "how many pairs a random walk tries", signature="expected_share_seen(n_steps, n_pairs)",
          hint="Pretend every step tries one of the n_pairs pairs at random, each as likely, independently of the "
               "other steps. What is the chance that one given pair is missed by every one of the n_steps steps? "
               "And what share of the pairs is then tried at least once?")
def expected_share_seen(answer):
    cases = [(300, 7488), (3000, 7488), (10_000, 7488), (30_000, 7488), (1000, 468), (5000, 1872), (200, 500)]
    for n_steps, n_pairs in cases:
        truth = 1 - (1 - 1 / n_pairs) ** n_steps
        got = real(call(answer, n_steps, n_pairs), "a share (a number between 0 and 1)")
        if close(got, truth, 1e-9 * max(1.0, truth)):
            continue
        exponential = 1 - np.exp(-n_steps / n_pairs)
        if abs(got - exponential) <= 1e-12 + 1e-3 * truth and abs(exponential - truth) <= 1e-3 * truth:
            continue  # the same law written with e: exact to within the walk's own uncertainty
        ways = [(min(1.0, n_steps / n_pairs), "no repeats: that counts every step as a new pair, but random steps "
                                              "re-try pairs they have tried; count the pairs never tried instead"),
                (n_steps / n_pairs, "no repeats: that counts every step as a new pair; count the pairs never tried instead"),
                ((1 - 1 / n_pairs) ** n_steps, "that is the share of pairs *never* tried: the question asks for the rest"),
                (1 - (1 / n_pairs) ** n_steps, "(1/n_pairs)^n_steps is the chance that every step hits one given pair; a "
                                               "pair is missed by a step with probability 1 − 1/n_pairs")]
        for value, why in ways:
            if close(got, value, 1e-12) and not close(value, truth, 1e-12):
                return False, f"n_steps = {n_steps:,}, n_pairs = {n_pairs:,}: {why}"
        return False, f"n_steps = {n_steps:,}, n_pairs = {n_pairs:,}: expected {truth:.4f}, got {got:.4f}"
    return True, ("right on 7 cases: each pair is missed by a step with probability 1 − 1/K, by all N steps with "
                  "(1 − 1/K)^N, so a share 1 − (1 − 1/K)^N is tried")


EXERCISES = (predicted_next_state, expected_share_seen)
