"""Appendix A2, Policy gradients: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ...agents.policy_gradient import log_policy_gradient, policy_probabilities
from .base import Wrong, array, call, close, exercise


@exercise("A2.1", "the score function of a softmax policy", signature="score_function(theta, phi_s, a)",
          answer_in=("agents.policy_gradient.log_policy_gradient",),
          hint="log π(a|s) = φ(s)ᵀθ_a − log Σ_b exp(φ(s)ᵀθ_b). The first term's gradient is φ(s) in column a; the "
               "second's is φ(s) times π(b|s) in every column b.")
def log_softmax_gradient(answer):
    rng = np.random.default_rng(22)
    for _ in range(10):
        d, n_actions = int(rng.integers(2, 7)), int(rng.integers(2, 5))
        theta, phi_s, a = rng.normal(size=(d, n_actions)), rng.normal(size=d), int(rng.integers(n_actions))
        truth = log_policy_gradient(theta, phi_s, a)
        got = call(answer, theta.copy(), phi_s.copy(), a)
        p = policy_probabilities(theta, phi_s[None, :])[0]
        e = np.eye(n_actions)[a]
        if isinstance(got, (np.ndarray, list, tuple)) and np.shape(got) == truth.shape[::-1] and d != n_actions:
            raise Wrong(f"the gradient has the shape of θ, {truth.shape} (features × actions); got its transpose "
                        f"{np.shape(got)}: np.outer(φ(s), …), φ first")
        if isinstance(got, (np.ndarray, list, tuple)) and np.shape(got) == (n_actions,) and close(got, e - p):
            raise Wrong("you returned e_a − π, one number per action; the gradient with respect to θ is φ(s) times it, "
                        "an array of θ's shape (np.outer)")
        got = array(got, truth.shape, "the gradient, θ's shape,")
        if close(got, truth):
            continue
        if close(got, -truth):
            return False, "the sign is flipped: it is φ(s)(e_a − π)ᵀ, which raises the chosen action's probability"
        if close(got, np.outer(phi_s, e)):
            return False, "the −π part is missing: the log of the softmax's normaliser depends on θ too"
        if close(got, np.outer(phi_s, e - phi_s @ theta)):
            return False, "you subtracted the logits φᵀθ; subtract the probabilities π = softmax(φᵀθ)"
        if close(got, np.outer(phi_s, p * (e - p))):
            return False, "that is the gradient of π(a|s), not of log π(a|s): divide by π(a|s)"
        return False, f"θ of shape {theta.shape}, a = {a}: the largest error is {np.abs(got - truth).max():.3g}"
    return True, "∇_θ log π(a|s) = φ(s)(e_a − π(·|s))ᵀ is right on 10 random cases"


EXERCISES = (log_softmax_gradient,)
