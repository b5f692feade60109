"""Act 5, Bayesian optimization: its exercises, each checker with its title and hint."""

from __future__ import annotations

import math

import numpy as np

from .base import call, choice, close, exercise, matching, real


def _cdf(z):
    return 0.5 * (1 + math.erf(z / math.sqrt(2)))


def _pdf(z):
    return math.exp(-z * z / 2) / math.sqrt(2 * math.pi)


def _ei(mean, std, best):
    z = (mean - best) / std
    return (mean - best) * _cdf(z) + std * _pdf(z)


POINTS = ((0.5, 0.2, 0.4), (0.3, 0.1, 0.4), (0.2, 0.5, 0.25), (0.9, 0.05, 0.4), (0.4, 0.3, 0.4), (0.1, 0.02, 0.3))


@exercise("5.1", "Expected Improvement at a point", signature="expected_improvement_at(mean, std, best)",
          answer_in=("hpo.bayesopt.expected_improvement",),
          forms=("(mean - best) * normal_cdf(z) + std * normal_pdf(z)", "(mean - best) * norm.cdf(z) + std * norm.pdf(z)",
                 "(mean - best) * ndtr(z) + std * normal_pdf(z)"),
          hint="Φ and φ are the standard normal's cumulative distribution and density (scipy.special has erf; "
               "scipy.stats.norm has both). Try a point far above the incumbent and a very uncertain one below it: "
               "what should EI be?")
def ei(answer):
    answers = [real(call(answer, mean, std, best), "EI, a number") for mean, std, best in POINTS]
    truth = [_ei(*p) for p in POINTS]
    if all(close(g, t, 1e-9) for g, t in zip(answers, truth)):
        return True, "EI = (μ − best)·Φ(z) + σ·φ(z) right at 6 points, z = (μ − best)/σ"

    def z(m, s, b):
        return (m - b) / s

    variants = {
        "the σ·φ(z) term is missing, so a point below the incumbent but very uncertain gets no credit for what it "
        "might turn out to be": [(m - b) * _cdf(z(m, s, b)) for m, s, b in POINTS],
        "that is the probability of improvement, Φ(z); EI weighs it by how much is gained":
            [_cdf(z(m, s, b)) for m, s, b in POINTS],
        "you used the variance where the standard deviation σ belongs":
            [(m - b) * _cdf((m - b) / s ** 2) + s ** 2 * _pdf((m - b) / s ** 2) for m, s, b in POINTS],
        "that is EI for minimisation (improvement = best − μ); this act's BO maximises the velocity":
            [(b - m) * _cdf(-z(m, s, b)) + s * _pdf(-z(m, s, b)) for m, s, b in POINTS],
        "Φ and φ are swapped: the gain (μ − best) is weighted by the probability Φ(z), the spread σ by the density φ(z)":
            [(m - b) * _pdf(z(m, s, b)) + s * _cdf(z(m, s, b)) for m, s, b in POINTS],
        "z is not standardised: z = (μ − best)/σ, the gain in units of the spread":
            [(m - b) * _cdf(m - b) + s * _pdf(m - b) for m, s, b in POINTS],
    }
    likely = matching(answers, variants, lambda a, b: close(a, b, 1e-9))
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not close(g, t, 1e-9))
    mean, std, best = POINTS[k]
    return False, (f"μ = {mean}, σ = {std}, best = {best}: " + (likely if likely else
                   f"expected EI = {truth[k]:.5f}, got {answers[k]:.5f}"))


# ---------------------------------------------------------------- 5.2: Robbins–Monro, derived

EXPONENTS = (0.0, 0.25, 0.5, 0.51, 0.7, 1.0, 1.2, 2.0, 3.0)


def _robbins_monro(p: float) -> bool:
    """Whether α_t = 1/(t + 1)^p has Σ α = ∞ (p ≤ 1) and Σ α² < ∞ (2p > 1)."""
    return 0.5 < p <= 1.0


@exercise("5.2", "which step sizes Robbins–Monro allows", signature="satisfies_robbins_monro(p)",
          hint="For α_t = 1/(t + 1)^p, both sums are p-series: Σ 1/t^q diverges exactly when q ≤ 1. Which q does Σ α "
               "have, and which does Σ α²?")
def satisfies_robbins_monro(answer):
    answers = [call(answer, p) for p in EXPONENTS]
    answers = [bool(a) if isinstance(a, (bool, np.bool_)) else choice(a, (True, False), "True or False:") for a in answers]
    truth = [_robbins_monro(p) for p in EXPONENTS]
    if answers == truth:
        return True, ("right: α_t = 1/t^p satisfies both conditions exactly for 1/2 < p ≤ 1; a constant or rising α (p = 0) "
                      "fails the second, as the act's 7-D winners do")
    variants = {
        "at p = 1/2, α² = 1/t: the harmonic series diverges, so Σ α² = ∞ (the bound is strict: p > 1/2)":
            [0.5 <= p <= 1.0 for p in EXPONENTS],
        "at p = 1, Σ 1/t diverges (the harmonic series) and Σ 1/t² converges: both conditions hold (p ≤ 1, not p < 1)":
            [0.5 < p < 1.0 for p in EXPONENTS],
        "for p > 1, Σ α converges: the steps add up to a finite distance, and the estimate may never reach its target "
        "(the first condition needs p ≤ 1)":
            [p > 0.5 for p in EXPONENTS],
        "you swapped the conditions: Σ α must diverge and Σ α² converge": [p <= 0.5 or p > 1.0 for p in EXPONENTS],
    }
    likely = matching(answers, variants, lambda a, b: a == b)
    if likely:
        return False, likely
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if g != t)
    p = EXPONENTS[k]
    if p == 0.0:
        return False, "p = 0 is a constant α: it never shrinks, so Σ α² = ∞ and the second condition fails"
    return False, f"p = {p}: expected {truth[k]}, got {answers[k]} (Σ α is the p-series with q = p, Σ α² with q = 2p)"


EXERCISES = (ei, satisfies_robbins_monro)
