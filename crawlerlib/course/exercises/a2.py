"""Appendix A2, Policy gradients: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from ...agents.policy_gradient import log_policy_gradient, policy_probabilities
from .base import Wrong, array, call, close, exercise, real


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


def _majority(q, n, low):
    """P(at least ``low`` of n independent seeds escape), each with probability q."""
    from math import comb

    return sum(comb(n, k) * q ** k * (1 - q) ** (n - k) for k in range(low, n + 1))


@exercise("A2.2", "the chance that a median of n seeds escapes", signature="median_escapes(q, n)",
          hint="The median of n seeds (n odd) is an escape exactly when more than half of them escape. How many seeds "
               "is that, and in how many ways can k of the n seeds be the ones that escape?")
def median_escapes(answer):
    from math import comb

    for n in (3, 5, 7, 9, 1):  # n = 1 last: there several mistakes give the right number
        for q in (0.2, 0.1, 0.5, 0.8):
            need = (n + 1) // 2
            truth = _majority(q, n, need)
            got = real(call(answer, q, n), "a probability (a number)")
            if close(got, truth, 1e-12):
                continue
            ways = [(q ** n, "that is the chance that all n escape: the median needs only more than half"),
                    (1 - (1 - q) ** n, "that is the chance that at least one escapes: the median needs more than half"),
                    (q, "that is one seed: the median of n is an escape when more than half of the n are"),
                    (comb(n, need) * q ** need * (1 - q) ** (n - need),
                     "that counts exactly (n + 1)/2 escapes; more than that is a majority too: sum k from (n + 1)/2 to n"),
                    (_majority(q, n, need + 1), "off by one: (n + 1)/2 escapes out of n are already a majority"),
                    (_majority(q, n, need - 1), "off by one: (n − 1)/2 escapes are not a majority"),
                    (sum(q ** k * (1 - q) ** (n - k) for k in range(need, n + 1)),
                     "each count k of escapes happens in C(n, k) ways (which seeds escape): multiply by comb(n, k)")]
            for value, why in ways:
                if close(got, value, 1e-12) and not close(value, truth, 1e-12):
                    return False, f"q = {q}, n = {n}: {why}"
            if not 0 <= got <= 1:
                return False, f"q = {q}, n = {n}: got {got:.4g}, which is not a probability (it must lie in [0, 1])"
            return False, f"q = {q}, n = {n}: expected {truth:.4f}, got {got:.4f}"
    return True, ("right on 20 cases: the median of n seeds escapes when at least (n + 1)/2 do, "
                  "Σ_k C(n, k) q^k (1 − q)^(n − k)")


EXERCISES = (log_softmax_gradient, median_escapes)
