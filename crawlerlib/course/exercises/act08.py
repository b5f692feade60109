"""Act 8, Scaling laws: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import Wrong, call, close, exercise, kind, matching, real, show


def _pair(got):
    if isinstance(got, (str, bytes, dict)) or not hasattr(got, "__len__"):
        raise Wrong(f"expected a pair (a, b), got {kind(got)}: {show(got)}")
    if len(got) != 2:
        raise Wrong(f"expected a pair (a, b), got {kind(got)}: {show(got)}")
    return real(got[0], "a, a number"), real(got[1], "b, a number")


@exercise("8.1", "a power-law fit", signature="power_law(B, y)", answer_in=("hpo.fit_power_law",),
          hint="Take the logarithm of both sides of y = a·B^b. What kind of curve is log y as a function of log B, "
               "and which of its two numbers is b? np.polyfit fits such curves.")
def power_law(answer):
    B = np.array([10_000, 25_000, 50_000, 100_000, 250_000], dtype=float)
    y = 645 * B ** 0.39 * np.array([1.05, 0.97, 1.02, 0.96, 1.01])
    b, log_a = np.polyfit(np.log(B), np.log(y), 1)
    truth = (float(np.exp(log_a)), float(b))
    a_got, b_got = _pair(call(answer, B.copy(), y.copy()))
    if np.isclose(a_got, truth[0], rtol=1e-6) and np.isclose(b_got, truth[1], rtol=1e-6):
        return True, f"a = {truth[0]:.1f}, b = {truth[1]:.3f}: a least-squares line in log-log space"
    b10, c10 = np.polyfit(np.log10(B), np.log10(y), 1)
    slope_lin, intercept_lin = np.polyfit(B, y, 1)
    inverse, _ = np.polyfit(np.log(y), np.log(B), 1)
    variants = {
        "a and b are swapped: y = a·B^b, and the slope in log-log space is b": [(truth[1], truth[0])],
        f"you returned log a ({log_a:.3f}); a is its exponential, {truth[0]:.1f}": [(log_a, truth[1])],
        "you fitted with log10 but undid the intercept with exp: use the same base for both": [(np.exp(c10), b10)],
        "that is a straight line through y against B; a power law is straight in log-log space":
            [(slope_lin, intercept_lin)],
        "that is a straight line through y against B (its intercept and slope); a power law is straight in log-log "
        "space": [(intercept_lin, slope_lin)],
    }
    likely = matching([(a_got, b_got)], variants, lambda g, v: bool(np.allclose(g, v, rtol=1e-6, atol=0)))
    if likely:
        return False, likely
    if np.isclose(b_got, inverse, rtol=1e-6):
        return False, "you regressed log B on log y: the budget B is the variable, log y = log a + b·log B"
    return False, (f"expected (a, b) ≈ ({truth[0]:.1f}, {truth[1]:.3f}), got ({a_got:.4g}, {b_got:.4g}); "
                   "fit log y = log a + b log B")


@exercise("8.2", "the saturation law", signature="saturation_law(B, t_inf, k)",
          answer_in=("hpo.fit_saturation", "hpo.fits.Saturation.__call__"),
          hint="Write the formula of the task as it stands, then check it: for B much smaller than K it should grow "
               "in proportion to B, and for B much larger than K it should level off at T∞.")
def saturation(answer):
    cases = ((10_000, 42_000, 30_000), (250_000, 42_000, 30_000), (1e9, 50_000, 10_000), (5_000, 20_000, 80_000))
    answers = [real(call(answer, B, t_inf, k), "decay*, a number") for B, t_inf, k in cases]
    truth = [t_inf * B / (B + k) for B, t_inf, k in cases]
    if all(close(g, t, max(1e-6 * t, 0.5)) for g, t in zip(answers, truth)):  # a budget rounded to whole steps is right
        return True, "decay*(B) = T∞·B/(B + K): proportional to B when B ≪ K, T∞ when B ≫ K"
    variants = {
        "B and K are swapped in the numerator: decay* = T∞·B/(B + K) grows with B towards T∞":
            [t_inf * k / (B + k) for B, t_inf, k in cases],
        "T∞ is missing: B/(B + K) is the fraction of T∞ reached": [B / (B + k) for B, t_inf, k in cases],
        "T∞ and K are swapped": [k * B / (B + t_inf) for B, t_inf, k in cases],
        "the law saturates: divide by B + K, not by K": [t_inf * B / k for B, t_inf, k in cases],
    }
    likely = matching(answers, variants, lambda a, b: close(a, b, 1e-6 * max(1.0, abs(b))))
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not close(g, t, max(1e-6 * t, 0.5)))
    return False, likely or f"B = {cases[k][0]:,}: expected {truth[k]:,.0f}, got {answers[k]:,.0f}"


# ---------------------------------------------------------------- 8.3: where the power law outgrows its budget

#: (a, b) of a power law decay*(B) = a·B^b
LAWS = ((645.0, 0.39), (100.0, 0.5), (2.0, 0.9), (1000.0, 0.2), (30.0, 0.7))


@exercise("8.3", "where a power law's decay outgrows its budget", signature="budget_where_decay_fills_it(a, b)",
          forms=("a ** (1 / (1 - b))",),
          hint="The decay fills the budget where a·B^b = B. Divide both sides by B^b and solve for B. Then ask which "
               "side of that budget the law asks for a decay longer than the run.")
def budget_where_decay_fills_it(answer):
    answers = [real(call(answer, a, b), "a budget, a number") for a, b in LAWS]
    truth = [a ** (1 / (1 - b)) for a, b in LAWS]
    if all(close(g, t, max(1e-6 * t, 0.5)) for g, t in zip(answers, truth)):  # a budget rounded to whole steps is right
        return True, (f"right: a·B^b = B at B = a^(1/(1 − b)); the study's 645·B^0.39 fills its budget at "
                      f"B = {truth[0]:,.0f}, and below that it asks for a decay longer than the run")
    variants = {
        "a^(1/b) solves B^b = a, not a·B^b = B: divide by B^b, which leaves B^(1 − b) = a":
            [a ** (1 / b) for a, b in LAWS],
        "the exponent's sign is flipped: B^(1 − b) = a gives B = a^(1/(1 − b)), not a^(1/(b − 1))":
            [a ** (1 / (b - 1)) for a, b in LAWS],
        "a^(1 − b) raises a to the power instead of taking its (1 − b)-th root": [a ** (1 - b) for a, b in LAWS],
        "you returned log B; return the budget itself": [np.log(a) / (1 - b) for a, b in LAWS],
        "a/(1 − b) divides where the equation asks for a root: B^(1 − b) = a, so B = a^(1/(1 − b))":
            [a / (1 - b) for a, b in LAWS],
    }
    likely = matching(answers, variants, lambda x, y: close(x, y, 1e-6 * abs(y)))
    k = next(k for k, (g, t) in enumerate(zip(answers, truth)) if not close(g, t, max(1e-6 * t, 0.5)))
    where = f"a = {LAWS[k][0]}, b = {LAWS[k][1]}"
    return False, f"{likely} ({where}: expected {truth[k]:,.1f}, got {show(answers[k])})" if likely else (
        f"{where}: expected {truth[k]:,.1f}, got {show(answers[k])}")


EXERCISES = (power_law, saturation, budget_where_decay_fills_it)
