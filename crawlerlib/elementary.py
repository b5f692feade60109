"""exp, log, sin, cos and power that give the same bits on every machine.

The elementary functions of the platform are not the same everywhere. glibc picks another code path
for ``exp``, ``log``, ``sin``, ``cos`` and ``pow`` on a CPU with FMA than on one without, and the two
disagree in the last bit on about one argument in 1,500 (measured on 600,000 arguments). macOS ships
another library, and NumPy's ufuncs take a SIMD implementation of their own on CPUs with AVX-512. A
learning run amplifies a last-bit difference into other rewards, so a course whose numbers depend on
the seed alone cannot call any of them where a result feeds a learning run.

These functions are computed in double-double arithmetic (a value is an unevaluated sum hi + lo of
two doubles, about 106 significant bits), from additions, multiplications and divisions only, in a
fixed order, with no fused multiply-add: IEEE 754 defines every one of those operations to the bit,
so the result is the same on every machine that follows it (x86-64 and arm64 do, and numba never
fuses or reorders floating-point operations unless asked to with ``fastmath``, which the course never
does). The double-double result has a relative error below 2^-95, so rounding it to a double gives
the correctly rounded value for all but astronomically rare arguments: the same bits that a correctly
rounded library would give, and almost always the same as glibc's (tests/test_elementary.py compares
both, and checks correct rounding against exact rational arithmetic).

The cost is about ten times glibc's (tens of nanoseconds a call), which is nothing where the course
uses them: tables built once, a few calls per learning step, a Gaussian process of a few dozen points.

Every function is a NumPy ufunc (``numba.vectorize``): it takes scalars or arrays, broadcasts, and
can be called inside numba kernels. ``sin`` and ``cos`` reduce their argument by π/2 in extended
precision up to |x| = 2^28 (a quarter of a billion radians, far beyond any angle here); beyond that
they use the platform's ``math.sin``/``math.cos``, which are accurate but not guaranteed the same
everywhere.
"""

from __future__ import annotations

import math
import struct
from decimal import Decimal, getcontext

import numba
import numpy as np

from . import _validate
from ._numba import CACHE, jit_inline

# --- constants, as double-double pairs (hi, lo) computed from exact decimals -------------------------

getcontext().prec = 80
_PI = Decimal("3.14159265358979323846264338327950288419716939937510582097494459230781640628620899863")


def _split_decimal(value: Decimal, parts: int) -> tuple[float, ...]:
    """``value`` as a sum of ``parts`` doubles, each the nearest double to what the earlier ones left."""
    out = []
    for _ in range(parts):
        out.append(float(value))
        value -= Decimal(out[-1])
    return tuple(out)


LN2_HI, LN2_LO = _split_decimal(Decimal(2).ln(), 2)
INV_LN2 = 1.0 / math.log(2.0)  # only to choose n in x = n ln 2 + r: any nearby value would do
PIO2_1, PIO2_2, PIO2_3 = _split_decimal(_PI / 2, 3)
TWO_OVER_PI = 2.0 / math.pi     # only to choose k in x = k π/2 + r
PI_OVER_4 = math.pi / 4
SQRT_HALF = math.sqrt(0.5)
#: 1/k! for k = 0 … 30, as (hi, lo) rows
_INV_FACTORIAL = np.array([_split_decimal(Decimal(1) / math.factorial(k), 2) for k in range(31)])
INV_FACT_HI, INV_FACT_LO = np.ascontiguousarray(_INV_FACTORIAL[:, 0]), np.ascontiguousarray(_INV_FACTORIAL[:, 1])
_SPLITTER = 134217729.0  # 2^27 + 1: Veltkamp's split of a double into two halves of 26 bits
#: the largest x with a finite exp(x), and the x below which exp(x) rounds to 0
EXP_OVERFLOW, EXP_UNDERFLOW = 709.782712893384, -745.1332191019412
#: |x| up to which sin and cos reduce their argument themselves
TRIG_LIMIT = 2.0 ** 28

# --- double-double arithmetic (Dekker 1971; Shewchuk 1997; Hida, Li & Bailey's QD library) --------


@jit_inline
def two_sum(a, b):
    """s, e with s = fl(a + b) and a + b = s + e exactly."""
    s = a + b
    v = s - a
    return s, (a - (s - v)) + (b - v)


@jit_inline
def fast_two_sum(a, b):
    """s, e with a + b = s + e exactly, for |a| ≥ |b|."""
    s = a + b
    return s, b - (s - a)


@jit_inline
def _split(a):
    """Veltkamp's split: (hi, lo) with hi + lo = a exactly, each with half of a's significand bits."""
    c = _SPLITTER * a
    hi = c - (c - a)
    return hi, a - hi


@jit_inline
def two_prod(a, b):
    """p, e with p = fl(a·b) and a·b = p + e exactly (Dekker's product: no fused multiply-add needed)."""
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@jit_inline
def dd_add(ah, al, bh, bl):
    """(ah + al) + (bh + bl), normalised."""
    s, e = two_sum(ah, bh)
    t, f = two_sum(al, bl)
    e += t
    s, e = fast_two_sum(s, e)
    e += f
    return fast_two_sum(s, e)


@jit_inline
def dd_mul(ah, al, bh, bl):
    """(ah + al) · (bh + bl), normalised."""
    p, e = two_prod(ah, bh)
    e += ah * bl + al * bh
    return fast_two_sum(p, e)


@jit_inline
def dd_mul_d(ah, al, b):
    """(ah + al) · b, normalised."""
    p, e = two_prod(ah, b)
    e += al * b
    return fast_two_sum(p, e)


# --- the functions on double-double values ------------------------------------------------------


@numba.njit(cache=CACHE, nogil=True)
def exp_dd(xh, xl):
    """exp(xh + xl) = 2^n (h + l), for |xh| ≤ 746: returns n, h, l.

    x = n ln 2 + r with |r| ≤ ln 2 / 2; exp(r) = exp(r/256)^256, with exp(r/256) from 11 terms of its
    Taylor series (|r/256| < 0.0014, so the first term left out is below 2^-110) and eight squarings.
    """
    n = math.floor(xh * INV_LN2 + 0.5)
    ph, pl = dd_mul_d(LN2_HI, LN2_LO, n)
    rh, rl = dd_add(xh, xl, -ph, -pl)
    rh, rl = rh * 0.00390625, rl * 0.00390625  # r / 256, exact
    sh, sl = INV_FACT_HI[10], INV_FACT_LO[10]
    for k in range(9, -1, -1):
        sh, sl = dd_mul(sh, sl, rh, rl)
        sh, sl = dd_add(sh, sl, INV_FACT_HI[k], INV_FACT_LO[k])
    for _ in range(8):
        sh, sl = dd_mul(sh, sl, sh, sl)
    return int(n), sh, sl


@numba.njit(cache=CACHE, nogil=True)
def log_dd(x):
    """log(x) for a finite x > 0, as a double-double (h, l).

    x = 2^e m with m in [√½, √2); a first value y0 of log m from its series
    2 atanh((m − 1)/(m + 1)) in plain doubles (error ~1e-16), then one Newton step on exp(y) = m in
    double-double, y = y0 + m e^(−y0) − 1, which squares the error; log x = e ln 2 + y.
    """
    m, e = math.frexp(x)
    if m < SQRT_HALF:
        m *= 2.0
        e -= 1
    s = (m - 1.0) / (m + 1.0)
    s2 = s * s
    series = 1.0 / 21.0
    for k in range(19, 0, -2):
        series = series * s2 + 1.0 / k
    y0 = 2.0 * s * series
    n, eh, el = exp_dd(-y0, 0.0)
    scale = math.ldexp(1.0, n)
    th, tl = dd_mul_d(eh * scale, el * scale, m)
    th, tl = dd_add(th, tl, -1.0, 0.0)
    yh, yl = dd_add(y0, 0.0, th, tl)
    lh, ll = dd_mul_d(LN2_HI, LN2_LO, float(e))
    return dd_add(lh, ll, yh, yl)


@numba.njit(cache=CACHE, nogil=True)
def _sin_cos_reduced(rh, rl, want_sin):
    """sin or cos of a double-double r with |r| ≤ π/4 (plus a hair), from Taylor series in r²."""
    qh, ql = dd_mul(rh, rl, rh, rl)
    if want_sin:  # r Σ (−1)^i r^2i / (2i + 1)!, i ≤ 14
        sh, sl = INV_FACT_HI[29], INV_FACT_LO[29]
        for i in range(13, -1, -1):
            sh, sl = dd_mul(sh, sl, -qh, -ql)
            sh, sl = dd_add(sh, sl, INV_FACT_HI[2 * i + 1], INV_FACT_LO[2 * i + 1])
        return dd_mul(sh, sl, rh, rl)
    sh, sl = INV_FACT_HI[30], INV_FACT_LO[30]  # Σ (−1)^i r^2i / (2i)!, i ≤ 15
    for i in range(14, -1, -1):
        sh, sl = dd_mul(sh, sl, -qh, -ql)
        sh, sl = dd_add(sh, sl, INV_FACT_HI[2 * i], INV_FACT_LO[2 * i])
    return sh, sl


@numba.njit(cache=CACHE, nogil=True)
def _sin_or_cos(x, want_sin):
    """sin x (``want_sin``) or cos x, correctly rounded (see the module docstring): x reduced by k·π/2 in double-double arithmetic,
    then the reduced argument's series in the quadrant's sine or cosine.
    """
    if abs(x) <= PI_OVER_4:
        h, _ = _sin_cos_reduced(x, 0.0, want_sin)
        return h
    # x = k π/2 + r: π/2 in three parts (159 bits), every product k · part exact
    k = math.floor(x * TWO_OVER_PI + 0.5)
    a, b = two_prod(k, PIO2_1)
    c, d = two_prod(k, PIO2_2)
    rh, rl = two_sum(x, -a)
    rh, rl = dd_add(rh, rl, -b, 0.0)
    rh, rl = dd_add(rh, rl, -c, 0.0)
    rh, rl = dd_add(rh, rl, -d, -k * PIO2_3)
    quadrant = int(k - 4.0 * math.floor(k / 4.0))
    if not want_sin:
        quadrant = (quadrant + 1) % 4  # cos x = sin(x + π/2)
    if quadrant == 0:
        h, _ = _sin_cos_reduced(rh, rl, True)
    elif quadrant == 1:
        h, _ = _sin_cos_reduced(rh, rl, False)
    elif quadrant == 2:
        h, _ = _sin_cos_reduced(rh, rl, True)
        h = -h
    else:
        h, _ = _sin_cos_reduced(rh, rl, False)
        h = -h
    return h


@numba.vectorize(["float64(float64, float64)"], cache=CACHE, nopython=True)
def hypot(x, y):
    """√(x² + y²), correctly rounded: x² + y² in double-double, then one Newton step on its square root."""
    if x != x or y != y:
        return math.inf if abs(x) == math.inf or abs(y) == math.inf else math.nan
    x, y = abs(x), abs(y)
    if x < y:
        x, y = y, x
    if x == math.inf:
        return x
    if y == 0.0:
        return x
    # scale into a range where the squares neither overflow nor lose bits to underflow (exact: powers of 2)
    scale = 1.0
    if x > 1e150:
        scale = 2.0 ** 600
    elif x < 1e-150:
        scale = 2.0 ** -600
    x, y = x / scale, y / scale
    ah, al = two_prod(x, x)
    bh, bl = two_prod(y, y)
    sh, sl = dd_add(ah, al, bh, bl)
    r = math.sqrt(sh)
    # r + (s − r²) / (2r), with s − r² exact in double-double
    ph, pl = two_prod(r, r)
    dh, dl = dd_add(sh, sl, -ph, -pl)
    h, _ = fast_two_sum(r, dh / (2.0 * r))
    return h * scale


# --- the fast functions: fdlibm's algorithms ------------------------------------------------------
#
# Sun's fdlibm (1993) is the library Java's StrictMath specifies, for this very reason: its results are
# defined by its C source, the same on every IEEE 754 machine. Its polynomials are accurate to within
# one unit in the last place, not always correctly rounded, at a few nanoseconds a call. The constants
# below are fdlibm's, given by their bit patterns (high and low 32-bit words) as fdlibm gives them.


def _from_words(high: int, low: int) -> float:
    return struct.unpack(">d", struct.pack(">II", high, low))[0]


_EXP_P = tuple(_from_words(*w) for w in ((0x3FC55555, 0x5555553E), (0xBF66C16C, 0x16BEBD93), (0x3F11566A, 0xAF25DE2C),
                                         (0xBEBBBD41, 0xC5D26BF1), (0x3E663769, 0x72BEA4D0)))
_LN2_HI_FDLIBM, _LN2_LO_FDLIBM = _from_words(0x3FE62E42, 0xFEE00000), _from_words(0x3DEA39EF, 0x35793C76)
_LOG_LG = tuple(_from_words(*w) for w in ((0x3FE55555, 0x55555593), (0x3FD99999, 0x9997FA04), (0x3FD24924, 0x94229359),
                                          (0x3FCC71C5, 0x1D8E78AF), (0x3FC74664, 0x96CB03DE), (0x3FC39A09, 0xD078C69F),
                                          (0x3FC2F112, 0xDF3E5244)))
_SIN_S = tuple(_from_words(*w) for w in ((0xBFC55555, 0x55555549), (0x3F811111, 0x1110F8A6), (0xBF2A01A0, 0x19C161D5),
                                         (0x3EC71DE3, 0x57B1FE7D), (0xBE5AE5E6, 0x8A2B9CEB), (0x3DE5D93A, 0x5ACFD57C)))
_COS_C = tuple(_from_words(*w) for w in ((0x3FA55555, 0x5555554C), (0xBF56C16C, 0x16C15177), (0x3EFA01A0, 0x19CB1590),
                                         (0xBE927E4F, 0x809C52AD), (0x3E21EE9E, 0xBDB4B1C4), (0xBDA8FAE9, 0xBE8838D4)))
P1, P2, P3, P4, P5 = _EXP_P
LG1, LG2, LG3, LG4, LG5, LG6, LG7 = _LOG_LG
S1, S2, S3, S4, S5, S6 = _SIN_S
C1, C2, C3, C4, C5, C6 = _COS_C


#: 2^k for k = −1074 … 1023, so that scaling by 2^k is one multiplication (exact, or one rounding into
#: the subnormals, as ldexp)
_POWERS_OF_TWO = np.array([math.ldexp(1.0, k) for k in range(-1074, 1024)])


@jit_inline
def fast_exp_scalar(x):
    """fdlibm's exp: x = k ln 2 + r, e^r by its rational approximation, scaled by 2^k (the same bits on
    every CPU: no platform libm). The scalar of :func:`fast_exp`, inlined where a kernel calls it.
    """
    if x != x:
        return x
    if x > EXP_OVERFLOW:
        return math.inf
    if x < EXP_UNDERFLOW:
        return 0.0
    k = math.floor(x * INV_LN2 + 0.5)
    hi = x - k * _LN2_HI_FDLIBM  # exact: the high part of ln 2 ends in 21 zero bits, |k| < 1100
    lo = k * _LN2_LO_FDLIBM
    r = hi - lo
    t = r * r
    c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))))
    y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi)
    n = int(k)
    if n > 1023:  # y < 1 here: y · 2^1024 = (y · 2^1023) · 2, both steps exact or overflowing
        return y * _POWERS_OF_TWO[1023 + 1074] * 2.0
    if n < -1021:  # a subnormal result: y · 2^(n+54) is exact and normal, then one rounding by 2^-54
        return y * _POWERS_OF_TWO[n + 54 + 1074] * _POWERS_OF_TWO[-54 + 1074]
    return y * _POWERS_OF_TWO[n + 1074]


@jit_inline
def _fast_log(x):
    """fdlibm's log: x = 2^k (1 + f), log(1 + f) by its series in s = f / (2 + f), plus k ln 2."""
    if x != x or x < 0.0:
        return math.nan
    if x == 0.0:
        return -math.inf
    if x == math.inf:
        return x
    m, e = math.frexp(x)
    if m < SQRT_HALF:
        m *= 2.0
        e -= 1
    f = m - 1.0
    k = float(e)
    s = f / (2.0 + f)
    z = s * s
    w = z * z
    R = z * (LG1 + w * (LG3 + w * (LG5 + w * LG7))) + w * (LG2 + w * (LG4 + w * LG6))
    hfsq = 0.5 * f * f
    return k * _LN2_HI_FDLIBM - ((hfsq - (s * (hfsq + R) + k * _LN2_LO_FDLIBM)) - f)


@jit_inline
def _kernel_sin(x, y):
    """fdlibm's __kernel_sin: sin(x + y) for |x| ≤ π/4, y the tail of the reduced argument."""
    z = x * x
    v = z * x
    r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))
    return x - ((z * (0.5 * y - v * r) - y) - v * S1)


@jit_inline
def _kernel_cos(x, y):
    """fdlibm's __kernel_cos: cos(x + y) for |x| ≤ π/4."""
    z = x * x
    r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))))
    if abs(x) < 0.3:
        return 1.0 - (0.5 * z - (z * r - x * y))
    if abs(x) > 0.78125:
        qx = 0.28125
    else:  # |x|/4 to a multiple of 2^-24, so that 1 − qx is exact (fdlibm cuts its low word instead)
        qx = (abs(x) * 0.25 + 268435456.0) - 268435456.0
    hz = 0.5 * z - qx
    a = 1.0 - qx
    return a - (hz - (z * r - x * y))


_PIO2_1, _PIO2_1T = _from_words(0x3FF921FB, 0x54400000), _from_words(0x3DD0B461, 0x1A626331)
_PIO2_2, _PIO2_2T = _from_words(0x3DD0B461, 0x1A600000), _from_words(0x3BA3198A, 0x2E037073)
_PIO2_3, _PIO2_3T = _from_words(0x3BA3198A, 0x2E000000), _from_words(0x397B839A, 0x252049C1)
#: below this |x|, fdlibm's medium-size reduction: π/2 in pieces of 33 bits, so k · piece is exact for k < 2^20
_MEDIUM = 2.0 ** 19 * (math.pi / 2)


@jit_inline
def _fast_sin_or_cos(x, want_sin):
    """fdlibm's sin x (``want_sin``) or cos x: the medium-argument reduction by π/2 in up to three rounds,
    then fdlibm's kernels; very large arguments take the correctly rounded :func:`sin`/:func:`cos`.
    """
    if x != x or abs(x) == math.inf:
        return math.nan
    if abs(x) > _MEDIUM:
        return sin(x) if want_sin else cos(x)
    if abs(x) <= PI_OVER_4:
        return _kernel_sin(x, 0.0) if want_sin else _kernel_cos(x, 0.0)
    # fdlibm's __ieee754_rem_pio2 for medium arguments: x = k π/2 + (y0 + y1), a second and a third
    # round of π/2's bits only where the first round cancelled more than 16 (then 49) bits
    k = math.floor(x * TWO_OVER_PI + 0.5)
    r = x - k * _PIO2_1
    w = k * _PIO2_1T
    y0 = r - w
    if abs(y0) < abs(x) * 1.52587890625e-05:  # 2^-16
        t = r
        w = k * _PIO2_2
        r = t - w
        w = k * _PIO2_2T - ((t - r) - w)
        y0 = r - w
        if abs(y0) < abs(x) * 1.7763568394002505e-15:  # 2^-49
            t = r
            w = k * _PIO2_3
            r = t - w
            w = k * _PIO2_3T - ((t - r) - w)
            y0 = r - w
    y1 = (r - y0) - w
    quadrant = int(k - 4.0 * math.floor(k / 4.0))
    if not want_sin:
        quadrant = (quadrant + 1) % 4
    if quadrant == 0:
        return _kernel_sin(y0, y1)
    if quadrant == 1:
        return _kernel_cos(y0, y1)
    if quadrant == 2:
        return -_kernel_sin(y0, y1)
    return -_kernel_cos(y0, y1)


# --- the public ufuncs ----------------------------------------------------------------------------


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def exp(x):
    """e^x, correctly rounded (see the module docstring); inf above 709.78, 0 below −745.13."""
    if x != x:
        return x
    if x > EXP_OVERFLOW:
        return math.inf
    if x < EXP_UNDERFLOW:
        return 0.0
    n, h, _ = exp_dd(x, 0.0)
    return math.ldexp(h, n)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def log(x):
    """The natural logarithm: NaN below 0, −inf at 0, inf at inf."""
    if x != x or x < 0.0:
        return math.nan
    if x == 0.0:
        return -math.inf
    if x == math.inf:
        return x
    h, _ = log_dd(x)
    return h


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def sin(x):
    """sin x (x in radians); NaN for ±inf and NaN."""
    if x != x or abs(x) == math.inf:
        return math.nan
    if abs(x) > TRIG_LIMIT:
        return math.sin(x)
    return _sin_or_cos(x, True)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def cos(x):
    """cos x (x in radians); NaN for ±inf and NaN."""
    if x != x or abs(x) == math.inf:
        return math.nan
    if abs(x) > TRIG_LIMIT:
        return math.cos(x)
    return _sin_or_cos(x, False)


@numba.vectorize(["float64(float64, float64)"], cache=CACHE, nopython=True)
def power(x, y):
    """x^y for x ≥ 0 (NaN for a negative x): exp(y log x), both in double-double."""
    if x != x or y != y or x < 0.0:
        return math.nan
    if y == 0.0 or x == 1.0:
        return 1.0
    if x == 0.0:
        return 0.0 if y > 0.0 else math.inf
    if x == math.inf:
        return math.inf if y > 0.0 else 0.0
    lh, ll = log_dd(x)
    zh, zl = dd_mul_d(lh, ll, y)
    if zh > EXP_OVERFLOW:
        return math.inf
    if zh < EXP_UNDERFLOW:
        return 0.0
    n, h, _ = exp_dd(zh, zl)
    return math.ldexp(h, n)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def fast_exp(x):
    """e^x by fdlibm's algorithm: within one unit in the last place, the same bits everywhere."""
    return fast_exp_scalar(x)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def fast_log(x):
    """log x by fdlibm's algorithm (NaN below 0, −inf at 0)."""
    return _fast_log(x)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def fast_sin(x):
    """sin x by fdlibm's kernel, on the exact functions' argument reduction."""
    return _fast_sin_or_cos(x, True)


@numba.vectorize(["float64(float64)"], cache=CACHE, nopython=True)
def fast_cos(x):
    """cos x by fdlibm's kernel, on the exact functions' argument reduction."""
    return _fast_sin_or_cos(x, False)


def geomspace(start: float, stop: float, num: int) -> np.ndarray:
    """``num`` numbers from ``start`` to ``stop`` (both > 0), evenly spaced on a log scale, as ``np.geomspace``.

    NumPy's goes through its SIMD ``log10`` and ``power``, whose last bits depend on the CPU (its AVX-512
    loops differ from its AVX2 ones); a grid of decays cut to integers could then differ by one step from
    one machine to another. This one is ``exp`` of evenly spaced ``log`` values, both correctly rounded,
    with the endpoints exactly ``start`` and ``stop``: the same bits everywhere.
    """
    start = _validate.real("start", start, low=0.0, low_open=True)
    stop = _validate.real("stop", stop, low=0.0, low_open=True)
    num = _validate.integer("num", num, low=1, high=10_000_000)
    out = exp(np.linspace(float(log(start)), float(log(stop)), num))
    out[0] = start
    if num > 1:
        out[-1] = stop
    return out
