"""Act 10, Function approximation: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, array, call, close, exercise, matching, real, show


@exercise("10.1", "the TD targets of a batch", signature="td_targets(rewards, q_next, gamma)",
          forms=("rewards + gamma * np.max(q_next, axis=1)",),
          hint="One target per transition: row j of q_next holds the target network's value of every action in "
               "transition j's next state. Which of them does Q-learning bootstrap from?")
def td_targets(answer):
    rng = np.random.default_rng(10)
    rewards, q_next, gamma = rng.normal(size=8), rng.normal(size=(8, 4)), 0.99
    truth = rewards + gamma * q_next.max(axis=1)
    got = call(answer, rewards.copy(), q_next.copy(), gamma)
    shape = np.shape(got) if isinstance(got, (np.ndarray, list, tuple)) else None
    if shape == (4,):
        raise Wrong("you got one number per action (4), not one per transition (8): take the max over each "
                    "row's actions, axis=1, not over the transitions, axis=0")
    if shape == (8, 1):
        raise Wrong("expected one target per transition, shape (8,); got (8, 1): drop keepdims")
    if shape == (8, 4):
        raise Wrong("expected one target per transition, shape (8,); got (8, 4), a value per action: Q-learning's "
                    "target takes the best action of the next state (the max over axis 1)")
    got = array(got, truth.shape, "the targets, one per transition,")
    if close(got, truth):
        return True, "y_j = r_j + γ max_a Q⁻(s′_j, a) for the 8 transitions of the batch"
    variants = {"γ is missing from the targets": [rewards + q_next.max(axis=1)],
                "you averaged over the next actions; Q-learning's target takes the max": [rewards + gamma * q_next.mean(axis=1)],
                "you took the largest Q-value of the whole batch; each transition bootstraps from its own next state "
                "(the max of its row, axis=1)": [rewards + gamma * q_next.max()],
                "you took the min over the next actions; Q-learning's target takes the max": [rewards + gamma * q_next.min(axis=1)],
                "you added up the next state's Q-values; the target takes their max": [rewards + gamma * q_next.sum(axis=1)]}
    likely = matching([got], variants)
    return False, likely or f"expected {np.round(truth, 3).tolist()}, got {np.round(got, 3).tolist()}"


@exercise("10.2", "the Huber loss's gradient", signature="huber_grad(delta)", answer_in=("agents.deep_q._huber_grad",),
          hint="Differentiate each piece of the loss on its own: ½δ² inside |δ| ≤ 1, |δ| − ½ outside. What does "
               "each derivative look like, and do they meet at |δ| = 1?")
def huber_grad(answer):
    delta = np.array([-3.0, -1.0, -0.4, 0.0, 0.2, 0.99, 1.0, 1.5, 10.0])
    truth = np.clip(delta, -1.0, 1.0)
    got = call(answer, delta.copy())
    if not isinstance(got, (np.ndarray, list, tuple)) or np.shape(got) == ():
        raise Wrong(f"expected one gradient per error, an array of shape {delta.shape} (elementwise); got "
                    f"{show(got)}")
    got = array(got, delta.shape, "the gradient, one per error,")
    if close(got, truth):
        return True, "the Huber loss's gradient is the error clipped to [−1, 1]: large errors cannot blow up a step"
    variants = {"that is the squared error's gradient (the error itself); Huber clips it at ±1": [delta],
                "you returned the loss itself; the exercise asks for its gradient with respect to the error":
                    [np.where(np.abs(delta) <= 1, 0.5 * delta ** 2, np.abs(delta) - 0.5)],
                "that is the gradient of |δ| everywhere; inside |δ| ≤ 1 the loss is ½δ², whose gradient is δ":
                    [np.sign(delta)],
                "beyond −1 the gradient is −1, not +1: the slope of |δ| − ½ has the sign of δ":
                    [np.where(np.abs(delta) <= 1, delta, 1.0)],
                "outside |δ| ≤ 1 the gradient is ±1 (the slope of |δ| − ½), not 0": [np.where(np.abs(delta) <= 1, delta, 0.0)]}
    likely = matching([got], variants)
    return False, likely or f"for δ = {delta.tolist()}: expected {truth.tolist()}, got {np.round(got, 4).tolist()}"


# ---------------------------------------------------------------- 10.3: how often a transition is replayed, derived

#: (batch, train_every, capacity) of a replay buffer that is full
BUFFERS = ((32, 4, 50_000), (32, 4, 1_000), (64, 1, 10_000), (16, 8, 5_000), (128, 2, 100_000), (32, 3, 12_000))


@exercise("10.3", "how often a stored transition is replayed", signature="replays_per_transition(batch, train_every, capacity)",
          forms=("batch / train_every",),
          hint="Follow one transition. How many steps does it stay in a full ring buffer of `capacity` before it is "
               "overwritten? How many training steps happen meanwhile, how many draws does each make, and what is "
               "the chance that one draw picks this transition?")
def replays_per_transition(answer):
    answers = [real(call(answer, *case), "the expected number of replays, a number") for case in BUFFERS]
    truth = [batch / train_every for batch, train_every, _ in BUFFERS]
    if all(close(g, t, 1e-9) for g, t in zip(answers, truth)):
        return True, ("right: a transition stays `capacity` steps, meets capacity/train_every training steps of "
                      "`batch` draws, each picking it with chance 1/capacity; the capacity cancels: batch/train_every "
                      "replays, whatever the buffer's size")
    variants = {
        "that counts the draws made while it is stored, but each draw picks this transition only with chance "
        "1/capacity": [batch * capacity / train_every for batch, train_every, capacity in BUFFERS],
        "that is the chance that one training step's draws pick it, times one step; it meets capacity/train_every "
        "training steps before it is overwritten": [batch / (train_every * capacity) for batch, train_every, capacity in BUFFERS],
        "a training step comes every train_every steps, so divide by train_every, not multiply":
            [batch * train_every for batch, train_every, _ in BUFFERS],
        "that is how many training steps it stays for; each draws `batch` transitions out of `capacity`":
            [capacity / train_every for _, train_every, capacity in BUFFERS],
        "that is the batch size alone: a training step comes only every train_every steps":
            [batch for batch, _, _ in BUFFERS],
        "integer division: 32 draws every 3 steps is 10.67 a stored transition, not 10 (use /, not //)":
            [batch // train_every for batch, train_every, _ in BUFFERS],
        "that counts the minibatches it appears in at least once; a minibatch draws with replacement, and the "
        "question counts every draw (twice in one minibatch counts twice)":
            [capacity / train_every * (1 - (1 - 1 / capacity) ** batch) for batch, train_every, capacity in BUFFERS],
        "that is train_every/batch, upside down: more draws per step means more replays":
            [train_every / batch for batch, train_every, _ in BUFFERS],
    }
    likely = matching(answers, variants, lambda x, y: close(x, y, 1e-9 * max(1.0, abs(y))))
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not close(g, t, 1e-9))
    where = "batch {}, train_every {}, capacity {:,}".format(*BUFFERS[k])
    return False, f"{likely} ({where}: expected {truth[k]:g}, got {show(answers[k])})" if likely else (
        f"{where}: expected {truth[k]:g} replays, got {show(answers[k])}")


EXERCISES = (td_targets, huber_grad, replays_per_transition)
