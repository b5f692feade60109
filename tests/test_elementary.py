"""crawlerlib.elementary: correctly rounded exp/log/sin/cos/power, and fdlibm's fast ones within one ulp.

The reference is exact decimal arithmetic (Python's ``decimal`` at 60 digits; ``float()`` of a Decimal
rounds correctly), so "correctly rounded" here means: the double nearest the true value.
"""

import math
from decimal import Decimal, localcontext

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import elementary as el

PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459230781640628620899863")


def _decimal_sin_cos(x: float) -> tuple[float, float]:
    """sin x and cos x in 60-digit decimal arithmetic (reduced by 2π, then Taylor series)."""
    with localcontext() as ctx:
        ctx.prec = 70
        d = Decimal(x)
        two_pi = 2 * PI
        d -= two_pi * (d / two_pi).to_integral_value()
        term, s, k = d, Decimal(0), 1
        while abs(term) > Decimal(10) ** -65:
            s += term
            term *= -d * d / ((k + 1) * (k + 2))
            k += 2
        term, c, k = Decimal(1), Decimal(0), 0
        while abs(term) > Decimal(10) ** -65:
            c += term
            term *= -d * d / ((k + 1) * (k + 2))
            k += 2
        return float(s), float(c)


def _exact(name: str, x: float, y: float = 0.0) -> float:
    with localcontext() as ctx:
        ctx.prec = 60
        if name == "exp":
            return float(Decimal(x).exp())
        if name == "log":
            return float(Decimal(x).ln())
        if name == "power":
            return float((Decimal(y) * Decimal(x).ln()).exp())
    s, c = _decimal_sin_cos(x)
    return s if name == "sin" else c


def _arguments(name: str, n: int = 400, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if name in ("log", "power"):
        return np.concatenate([rng.uniform(1e-3, 5, n), 10 ** rng.uniform(-300, 300, n // 4), 1 + rng.uniform(-1e-6, 1e-6, n // 4)])
    if name == "exp":
        return np.concatenate([rng.uniform(-20, 20, n), rng.uniform(-740, 709, n // 4), rng.uniform(-1e-8, 1e-8, n // 8)])
    return np.concatenate([rng.uniform(-7, 7, n), rng.uniform(-1e5, 1e5, n // 4), rng.uniform(-1e-6, 1e-6, n // 8)])


@pytest.mark.parametrize("name", ["exp", "log", "sin", "cos", "power"])
def test_the_exact_functions_are_correctly_rounded(name):
    xs = _arguments(name)
    if name == "power":
        got = el.power(xs, 1.37)
        want = [_exact("power", x, 1.37) for x in xs]
    else:
        got = getattr(el, name)(xs)
        want = [_exact(name, x) for x in xs]
    wrong = [(x, g, w) for x, g, w in zip(xs, got, want) if g != w]
    assert not wrong, f"{name}: {len(wrong)} of {len(xs)} not correctly rounded, e.g. {wrong[:3]}"


def _ulps(value: float, exact: float) -> float:
    return abs(value - exact) / np.spacing(abs(exact))


@pytest.mark.parametrize("name", ["exp", "log", "sin", "cos"])
def test_the_fast_functions_are_within_one_ulp_of_the_correctly_rounded_value(name):
    xs = _arguments(name, seed=1)
    got = getattr(el, f"fast_{name}")(xs)
    errors = [_ulps(g, _exact(name, x)) for x, g in zip(xs, got)]
    assert max(errors) <= 1.0, f"fast_{name}: {max(errors):.3f} ulp at x = {xs[int(np.argmax(errors))]!r}"


def test_fdlibm_constants_are_the_polynomials_they_approximate():
    # the leading coefficients are the Taylor coefficients up to the last bits
    assert el.S1 == pytest.approx(-1 / 6, rel=1e-13) and el.C1 == pytest.approx(1 / 24, rel=1e-13)
    assert el.P1 == pytest.approx(1 / 6, rel=1e-13) and el.LG1 == pytest.approx(2 / 3, rel=1e-13)
    assert el.LN2_HI + el.LN2_LO == math.log(2.0)
    assert (el.PIO2_1 + el.PIO2_2) == math.pi / 2


@pytest.mark.parametrize("fn", [el.exp, el.fast_exp])
def test_exp_special_values(fn):
    assert np.isnan(fn(np.nan)) and fn(np.inf) == np.inf and fn(-np.inf) == 0.0
    assert fn(0.0) == 1.0 and fn(710.0) == np.inf and fn(-746.0) == 0.0
    assert np.isfinite(fn(709.78)) and fn(-745.0) > 0.0


@pytest.mark.parametrize("fn", [el.log, el.fast_log])
def test_log_special_values(fn):
    assert np.isnan(fn(-1.0)) and np.isnan(fn(np.nan)) and fn(0.0) == -np.inf and fn(np.inf) == np.inf
    assert fn(1.0) == 0.0 and fn(5e-324) == pytest.approx(-744.44007192138126, rel=1e-15)


@pytest.mark.parametrize("fn", [el.sin, el.cos, el.fast_sin, el.fast_cos])
def test_trig_special_values(fn):
    assert np.isnan(fn(np.inf)) and np.isnan(fn(-np.inf)) and np.isnan(fn(np.nan))
    assert abs(fn(1e9)) <= 1.0  # beyond the reduction's range: the platform's function, still a sine or cosine


def test_power_special_values():
    assert np.isnan(el.power(-2.0, 0.5)) and el.power(0.0, 2.0) == 0.0 and el.power(0.0, -1.0) == np.inf
    assert el.power(5.0, 0.0) == 1.0 and el.power(1.0, 1e300) == 1.0 and el.power(2.0, 10.0) == 1024.0
    assert el.power(10.0, 400.0) == np.inf and el.power(10.0, -400.0) == 0.0


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e5, 1e5, allow_nan=False))
def test_sine_is_odd_and_cosine_even(x):
    for sin, cos in ((el.sin, el.cos), (el.fast_sin, el.fast_cos)):
        assert sin(-x) == -sin(x) and cos(-x) == cos(x)
        assert abs(sin(x) ** 2 + cos(x) ** 2 - 1) < 4e-16


@settings(max_examples=300, deadline=None)
@given(st.floats(1e-300, 1e300))
def test_exp_undoes_log(x):
    assert el.exp(el.log(x)) == pytest.approx(x, rel=2e-16 * max(1.0, abs(math.log(x))))


def test_the_ufuncs_broadcast_and_run_inside_kernels():
    from crawlerlib._numba import jit

    @jit
    def total(xs):
        s = 0.0
        for x in xs:
            s += el.fast_exp(x) + el.exp(x)
        return s

    xs = np.linspace(-1, 1, 11)
    assert total(xs) == pytest.approx(2 * np.exp(xs).sum(), rel=1e-15)
    assert el.power(np.array([[2.0], [3.0]]), np.array([1.0, 2.0])).shape == (2, 2)


def test_hypot_is_correctly_rounded():
    """The double nearest √(x² + y²): its square is closer to x² + y² than either neighbour's."""
    from fractions import Fraction

    rng = np.random.default_rng(4)
    xs, ys = rng.uniform(-200, 200, 400), rng.uniform(-200, 200, 400)
    for x, y, h in zip(xs, ys, el.hypot(xs, ys)):
        exact = Fraction(float(x)) ** 2 + Fraction(float(y)) ** 2
        for neighbour in (np.nextafter(h, 0), np.nextafter(h, np.inf)):
            # h is nearest iff √exact lies within half an ulp of h: compare squared midpoints
            mid = (Fraction(float(h)) + Fraction(float(neighbour))) / 2
            assert (mid * mid - exact) * (Fraction(float(neighbour)) - Fraction(float(h))) > 0, (x, y, h)
    assert el.hypot(3.0, 4.0) == 5.0 and el.hypot(np.inf, np.nan) == np.inf and np.isnan(el.hypot(np.nan, 1.0))
    assert el.hypot(1e300, 1e300) == pytest.approx(1.4142135623730951e300) and el.hypot(0.0, -2.0) == 2.0


@pytest.mark.parametrize("fn", [el.exp, el.fast_exp])
def test_exp_into_the_subnormals_is_the_nearest_subnormal_or_its_neighbour(fn):
    """Below −708 exp(x) is subnormal; from −745 to −700 every result is within one unit in the last place
    of the exact value (in the subnormals that unit is the smallest subnormal, 5e-324)."""
    xs = np.r_[np.linspace(-745.1, -700.0, 2001), -744.44, -745.13]
    got = fn(xs)
    want = np.array([_exact("exp", x) for x in xs])
    assert np.all(np.abs(got - want) <= np.spacing(want)), xs[np.argmax(np.abs(got - want) / np.spacing(want))]
    assert np.all(got <= 1e-300) and np.all(np.diff(got[:2001]) >= 0)  # small, and increasing with x


def test_geomspace_is_numpys_grid_with_exact_endpoints_and_refuses_bad_input():
    for start, stop, num in ((5_000, 200_000, 12), (2_000, 150_000, 50), (1e-1, 1e-10, 19), (3.0, 3.0, 4), (7.0, 9.0, 1)):
        grid = el.geomspace(start, stop, num)
        assert grid.shape == (num,) and grid[0] == start and (num == 1 or grid[-1] == stop)
        assert np.allclose(grid, np.geomspace(start, stop, num), rtol=1e-14, atol=0)
    # act 8's grid of decays cut to whole steps, as NumPy drew it on the machines the course was built on (written
    # out: NumPy's own grid is what may move on another CPU)
    assert el.geomspace(1_000, 400_000, 20).astype(int).tolist() == [
        1000, 1370, 1878, 2575, 3530, 4838, 6632, 9091, 12462, 17082, 23415, 32096, 43995, 60305, 82662, 113307, 155313,
        212891, 291816, 400000]
    for bad in (dict(start=0.0), dict(stop=-1.0), dict(start=np.nan), dict(num=0), dict(num=2.5), dict(stop=True)):
        with pytest.raises(ValueError, match=next(iter(bad))):
            el.geomspace(**{**dict(start=1.0, stop=10.0, num=5), **bad})
