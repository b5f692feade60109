"""Act 8, Scaling laws: its exercises, each checker with its title and hint."""

from __future__ import annotations

import numpy as np

from .base import call, close, exercise


@exercise("8.1", "a power-law fit",
          hint="Take logs: log y = log a + b log B is a straight line. np.polyfit(log B, log y, 1) gives (b, log a).")
def power_law(answer):
    B = np.array([10_000, 25_000, 50_000, 100_000, 250_000], dtype=float)
    y = 645 * B ** 0.39 * np.array([1.05, 0.97, 1.02, 0.96, 1.01])
    b, log_a = np.polyfit(np.log(B), np.log(y), 1)
    truth = (float(np.exp(log_a)), float(b))
    got = call(answer, B.copy(), y.copy())
    try:
        a_got, b_got = (float(v) for v in got)
    except (TypeError, ValueError):
        return False, f"expected a pair (a, b), got {got!r}"
    if np.isclose(a_got, truth[0], rtol=1e-6) and np.isclose(b_got, truth[1], rtol=1e-6):
        return True, f"a = {truth[0]:.1f}, b = {truth[1]:.3f}: a least-squares line in log-log space"
    if np.isclose(a_got, truth[1], rtol=1e-6) and np.isclose(b_got, truth[0], rtol=1e-6):
        return False, "a and b are swapped: y = a·B^b, and the slope in log-log space is b"
    if np.isclose(a_got, log_a, rtol=1e-6):
        return False, f"you returned log a ({log_a:.3f}); a is its exponential, {truth[0]:.1f}"
    return False, f"expected (a, b) ≈ ({truth[0]:.1f}, {truth[1]:.3f}), got ({a_got:.4g}, {b_got:.4g}); fit log y = log a + b log B"

@exercise("8.2", "the saturation law",
          hint="T∞·B/(B + K): what happens when B is much smaller than K, and when it is much larger?")
def saturation(answer):
    for B, t_inf, k in ((10_000, 42_000, 30_000), (250_000, 42_000, 30_000), (1e9, 50_000, 10_000)):
        truth = t_inf * B / (B + k)
        got = call(answer, B, t_inf, k)
        if close(got, truth, 1e-6 * truth):
            continue
        if close(got, t_inf * k / (B + k), 1e-6 * truth):
            return False, "B and K are swapped in the numerator: decay* = T∞·B/(B + K) grows with B towards T∞"
        return False, f"B = {B:,}: expected {truth:,.0f}, got {float(got):,.0f}"
    return True, "decay*(B) = T∞·B/(B + K): proportional to B when B ≪ K, T∞ when B ≫ K"


EXERCISES = (power_law, saturation)
