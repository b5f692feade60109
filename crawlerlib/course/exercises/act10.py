"""Act 10, Function approximation: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


@exercise("10.1", "the TD targets of a batch",
          hint="One target per transition: its reward plus γ times the largest of its next state's Q-values (axis 1).")
def td_targets(answer):
    rng = np.random.default_rng(10)
    rewards, q_next, gamma = rng.normal(size=8), rng.normal(size=(8, 4)), 0.99
    truth = rewards + gamma * q_next.max(axis=1)
    got = np.asarray(call(answer, rewards.copy(), q_next.copy(), gamma), dtype=float)
    if got.shape != truth.shape:
        return False, f"expected one target per transition, shape {truth.shape}; got {got.shape} (max over the actions, axis 1)"
    if close(got, truth):
        return True, "y_j = r_j + γ max_a Q⁻(s′_j, a) for the 8 transitions of the batch"
    if close(got, rewards + q_next.max(axis=1)):
        return False, "γ is missing from the targets"
    if close(got, rewards + gamma * q_next.mean(axis=1)):
        return False, "you averaged over the next actions; Q-learning's target takes the max"
    return False, f"expected {np.round(truth, 3).tolist()}, got {np.round(got, 3).tolist()}"

@exercise("10.2", "the Huber loss's gradient",
          hint="d/dδ of ½δ² is δ; of |δ| − ½ it is sign(δ). Huber switches at |δ| = 1: np.clip.")
def huber_grad(answer):
    delta = np.array([-3.0, -1.0, -0.4, 0.0, 0.2, 0.99, 1.5, 10.0])
    truth = np.clip(delta, -1.0, 1.0)
    got = np.asarray(call(answer, delta.copy()), dtype=float)
    if got.shape == delta.shape and close(got, truth):
        return True, "the Huber loss's gradient is the error clipped to [−1, 1]: large errors cannot blow up a step"
    if got.shape == delta.shape and close(got, delta):
        return False, "that is the squared error's gradient (the error itself); Huber clips it at ±1"
    if got.shape == delta.shape and close(got, np.where(np.abs(delta) <= 1, 0.5 * delta ** 2, np.abs(delta) - 0.5)):
        return False, "you returned the loss itself; the exercise asks for its gradient with respect to the error"
    return False, f"expected {truth.tolist()}, got {got.tolist()}"


EXERCISES = (td_targets, huber_grad)
