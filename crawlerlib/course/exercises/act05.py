"""Act 5, Bayesian optimization: its exercises, each checker with its title and hint."""

from __future__ import annotations

from .base import call, close, exercise


@exercise("5.1", "Expected Improvement at a point",
          hint="With z = (μ − best)/σ: EI = (μ − best)·Φ(z) + σ·φ(z). Φ(z) = ½(1 + erf(z/√2)) (scipy.special.erf) and "
               "φ(z) = exp(−z²/2)/√(2π); scipy.stats.norm's cdf and pdf are the same two functions.")
def ei(answer):
    # Φ and φ as the library's expected_improvement computes them, not scipy.stats.norm (0.4 s to import)
    from scipy.special import ndtr

    from ...hpo.bayesopt import normal_pdf

    for mean, std, best in ((0.5, 0.2, 0.4), (0.3, 0.1, 0.4), (0.2, 0.5, 0.25), (0.9, 0.05, 0.4), (0.4, 0.3, 0.4)):
        z = (mean - best) / std
        truth = (mean - best) * ndtr(z) + std * normal_pdf(z)
        got = call(answer, mean, std, best)
        if close(got, truth, 1e-9):
            continue
        if close(got, (mean - best) * ndtr(z), 1e-9):
            return False, (f"μ = {mean}, σ = {std}: the σ·φ(z) term is missing, so a point below the incumbent but very "
                           "uncertain gets no credit for what it might turn out to be")
        if close(got, ndtr(z), 1e-9):
            return False, "that is the probability of improvement, Φ(z); EI weighs it by how much is gained"
        zv = (mean - best) / std ** 2
        if close(got, (mean - best) * ndtr(zv) + std ** 2 * normal_pdf(zv), 1e-9):
            return False, "you used the variance where the standard deviation σ belongs"
        return False, f"μ = {mean}, σ = {std}, best = {best}: expected EI = {truth:.5f}, got {float(got):.5f}"
    return True, "EI = (μ − best)·Φ(z) + σ·φ(z) right at 5 points, z = (μ − best)/σ"


EXERCISES = (ei,)
