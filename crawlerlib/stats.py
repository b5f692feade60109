"""Statistics of a measurement over seeds: percentile-bootstrap intervals, the exact interval of a
share, and the arithmetic of ``(estimate, low, high)`` triples.

Every interval of the course comes from here, with one default confidence, :data:`CONFIDENCE`:
the bootstraps of the claims, of :func:`crawlerlib.metrics.summarize`, of a sweep's optimum and of
the scaling-law fits all resample with :func:`resample` and read their interval with
:func:`percentile_interval`.
"""

from __future__ import annotations

import numpy as np

from . import _validate

#: the confidence of every interval the course reports unless a caller asks for another
CONFIDENCE = 0.90


def resample(rng: np.random.Generator, n: int, n_boot: int) -> np.ndarray:
    """Indices of ``n_boot`` bootstrap resamples of ``n`` values (with replacement): shape (n_boot, n)."""
    return rng.integers(0, n, size=(n_boot, n))


def percentile_interval(replicates, confidence: float = CONFIDENCE, axis=None) -> np.ndarray:
    """The central ``confidence`` interval of bootstrap ``replicates``, ``[low, high]`` (along ``axis``:
    shape (2,) + the other axes)."""
    return np.quantile(replicates, [(1 - confidence) / 2, (1 + confidence) / 2], axis=axis)


#: the most bootstrap resamples one interval may draw: far more than any interval needs (the course draws
#: 2,000), few enough that a call ends in seconds
MAX_BOOT = 1_000_000


def trimmed_mean(values, trim: float, axis: int = -1) -> np.ndarray:
    """The mean along ``axis`` after cutting ``int(trim · n)`` of the n values from each end: what
    ``scipy.stats.trim_mean`` computes (tested), without importing ``scipy.stats`` (0.4 s)."""
    trim = _validate.real("trim", trim, low=0.0, high=0.5, high_open=True)
    values = np.asarray(values, dtype=float)
    if values.ndim == 0 or values.shape[axis] == 0:
        raise ValueError(f"values of shape {values.shape} is invalid: expected at least one value along axis {axis}")
    n = values.shape[axis]
    cut = int(trim * n)
    return np.mean(np.take(np.sort(values, axis=axis), np.arange(cut, n - cut), axis=axis), axis=axis)


def _checked_n_boot(n_boot) -> int:
    return _validate.integer("n_boot", n_boot, low=1, high=MAX_BOOT)


def _statistic(statistic):
    if not callable(statistic):
        raise ValueError(f"statistic={statistic!r} is invalid: expected a function of the values, e.g. np.median")
    return statistic


def _finite_result(statistic, estimate, low, high) -> tuple[float, float, float]:
    """The triple, refused if the statistic gave NaN or an infinity (on the values or on a resample)."""
    triple = tuple(float(x) for x in (estimate, low, high))
    if not all(np.isfinite(triple)):
        raise ValueError(f"statistic={getattr(statistic, '__name__', statistic)!r} is invalid for these values: it "
                         f"returned NaN or an infinity (estimate, low, high = {triple}); expected finite numbers")
    return triple


def bootstrap_interval(values, statistic=np.median, confidence: float = CONFIDENCE, n_boot: int = 2000,
                       seed: int = 0) -> tuple[float, float, float]:
    """``(estimate, low, high)``: ``statistic`` of ``values`` with a percentile-bootstrap interval over them.

    ``statistic`` takes an array and ``axis`` (as ``np.median`` does) and must give finite numbers.
    """
    v = _validate.float_array("values", values, min_size=1).ravel()
    statistic = _statistic(statistic)
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    n_boot = _checked_n_boot(n_boot)
    _validate.memory(n_boot * v.size * 16.0, f"n_boot={n_boot} with {v.size} values")  # the indices, the values
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    replicates = np.asarray(statistic(v[resample(rng, v.size, n_boot)], axis=1), dtype=float)
    if replicates.shape != (n_boot,):
        raise ValueError(f"statistic={getattr(statistic, '__name__', statistic)!r} is invalid: along axis=1 of "
                         f"({n_boot}, {v.size}) resamples it gave shape {replicates.shape}, expected ({n_boot},)")
    low, high = percentile_interval(replicates, confidence)
    return _finite_result(statistic, statistic(v), low, high)


def bootstrap_groups(groups, statistic, confidence: float = CONFIDENCE, n_boot: int = 2000,
                     seed: int = 0) -> tuple[float, float, float]:
    """``(estimate, low, high)`` of ``statistic(*groups)``, resampling each group independently.

    For a comparison of independent samples, e.g. a ratio of medians
    ``bootstrap_groups([a, b], lambda a, b: np.median(a) / np.median(b))``.
    """
    if isinstance(groups, (str, bytes, dict)) or not hasattr(groups, "__iter__"):
        raise ValueError(f"groups={groups!r} is invalid: expected a list of samples, e.g. [a, b]")
    arrays = [_validate.float_array(f"groups[{k}]", g, min_size=1).ravel() for k, g in enumerate(groups)]
    if not arrays:
        raise ValueError("groups=[] is invalid: expected at least one sample")
    statistic = _statistic(statistic)
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    n_boot = _checked_n_boot(n_boot)
    rng = np.random.default_rng(_validate.integer("seed", seed, low=0))
    # one resample of every group per replicate, in turn (the order the draws were always made in)
    replicates = [statistic(*(g[rng.integers(0, g.size, g.size)] for g in arrays)) for _ in range(n_boot)]
    low, high = percentile_interval(replicates, confidence)
    estimate = float(statistic(*arrays))
    return _finite_result(statistic, estimate, min(low, estimate), max(high, estimate))


def proportion(outcomes, confidence: float = CONFIDENCE) -> tuple[float, float, float]:
    """``(share, low, high)`` of the true outcomes among ``outcomes`` (bools), with the exact
    Clopper-Pearson interval of a binomial proportion.

    For a share of seeds, unlike a bootstrap: none of 10 seeds failing does not prove a failure
    rate of 0, it bounds it (below 26 % at 90 % confidence), and the interval says so.

    The bounds are the quantiles of Beta distributions, ``scipy.stats.beta.ppf`` exactly (the same
    function underneath, without importing scipy.stats: 0.4 s). Not
    ``scipy.stats.binomtest(k, n).proportion_ci(method="exact")``: in scipy 1.17 it finds the bounds by
    root-finding on the binomial's tails, and its bounds differ from these by up to 4.8e-13 over
    every k of n in {1, 5, 7, 10, 20, 60} at 90 %, so a verdict on a band edge could move.
    """
    from scipy.special import betaincinv

    x = np.asarray(outcomes)
    if x.ndim != 1 or x.size == 0 or x.dtype != np.bool_:
        raise ValueError(f"outcomes={outcomes!r} is invalid: expected a non-empty 1-D array of bools")
    confidence = _validate.real("confidence", confidence, low=0.0, high=1.0, low_open=True, high_open=True)
    k, n, tail = int(x.sum()), int(x.size), (1 - confidence) / 2
    low = 0.0 if k == 0 else float(betaincinv(k, n - k + 1, tail))
    high = 1.0 if k == n else float(betaincinv(k + 1, n - k, 1 - tail))
    return k / n, low, high


def grid_optimum(grid, index: int, ci) -> tuple[float, float, float]:
    """``(estimate, low, high)`` of an optimum found on a grid: the winner's bootstrap interval ``ci``,
    widened to the neighbouring grid points.

    The best point of a sweep only says the optimum lies somewhere between its two neighbours:
    the grid's resolution is part of the measurement's uncertainty, however many seeds there are.
    """
    g = _validate.float_array("grid", grid, ndim=1, min_size=1)
    if not np.all(np.diff(g) > 0):
        raise ValueError("grid is invalid: expected strictly increasing values")
    index = _validate.integer("index", index, low=0, high=g.size - 1)
    if isinstance(ci, (str, bytes, dict)) or not hasattr(ci, "__len__") or len(ci) != 2:
        raise ValueError(f"ci={ci!r} is invalid: expected an interval (low, high) of two numbers")
    low, high = (_validate.real(f"ci[{k}]", x) for k, x in enumerate(ci))
    if low > high:
        raise ValueError(f"ci={ci!r} is invalid: expected (low, high) with low <= high")
    return float(g[index]), float(min(low, g[max(index - 1, 0)])), float(max(high, g[min(index + 1, g.size - 1)]))


def parabola_vertex(grid, values) -> float:
    """The argmax of ``values`` over ``grid``, read between grid points: the vertex of the parabola through
    the best point and its two neighbours (the best point itself at an edge of the grid, or where the three
    points do not bend down). NaN values are skipped by the argmax.

    An optimum on a grid is known only to a grid step; where the curve is smooth near its top, the vertex
    places it between the points (acts 8 and 9 read their optimal decays so, on a log-decay grid).
    """
    x = _validate.float_array("grid", grid, ndim=1, min_size=1)
    if not np.all(np.diff(x) > 0):
        raise ValueError("grid is invalid: expected strictly increasing values")
    y = _validate.float_array("values", values, shape=(x.size,), finite=False)
    if np.isnan(y).all() or np.isinf(y).any():
        raise ValueError("values is invalid: expected finite numbers (NaN allowed, not all of them)")
    i = int(np.nanargmax(y))
    if i in (0, len(y) - 1):
        return float(x[i])
    (x0, x1, x2), (y0, y1, y2) = x[i - 1:i + 2], y[i - 1:i + 2]
    d = (x0 - x1) * (x0 - x2) * (x1 - x2)
    a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d
    b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d
    return float(min(max(-b / (2 * a), x0), x2)) if a < 0 else float(x[i])


def first_reaching(grid, values, threshold: float):
    """The first point of ``grid`` (in its order) whose value reaches ``threshold`` (≥), or None if none does:
    where a sweep's curve first gets over a line (act 7's cliff is the first ε decay at which half the seeds
    crawl)."""
    g = _validate.float_array("grid", grid, ndim=1, min_size=1)
    v = _validate.float_array("values", values, shape=(g.size,))
    threshold = _validate.real("threshold", threshold)
    reached = np.flatnonzero(v >= threshold)
    if not reached.size:
        return None
    first = np.asarray(grid)[reached[0]]
    return first.item() if isinstance(first, np.generic) else first


def measurement(name: str, measured) -> tuple[float, float, float]:
    """``(estimate, low, high)`` of a float (exact), per-seed values (their median with a bootstrap
    interval) or an ``(estimate, low, high)`` triple (checked)."""
    if isinstance(measured, tuple) and len(measured) == 3:
        est, low, high = (_validate.real(f"{name}[{k}]", x) for k, x in enumerate(measured))
        if not low <= est <= high:
            raise ValueError(f"{name}={measured!r} is invalid: expected (estimate, low, high) with low <= estimate <= high")
        return est, low, high
    if np.ndim(measured) == 0:
        x = _validate.real(name, measured)
        return x, x, x
    return bootstrap_interval(_validate.float_array(name, measured, min_size=1))


def ratio_of(a, b) -> tuple[float, float, float]:
    """``(a/b, low, high)`` for two positive ``(estimate, low, high)`` measurements: the widest ratio their intervals allow."""
    (ae, al, ah), (be, bl, bh) = measurement("a", a), measurement("b", b)
    if min(al, bl) <= 0:
        raise ValueError(f"a={a!r}, b={b!r} is invalid: a ratio of intervals needs positive values")
    ratio = (ae / be, al / bh, ah / bl)
    if not all(np.isfinite(ratio)):  # a b so close to 0 that a / b overflows
        raise ValueError(f"b={b!r} is invalid for a={a!r}: the ratio a / b overflows a float (b too close to 0)")
    return ratio
