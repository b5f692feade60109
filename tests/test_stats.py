"""Statistics of measurements over seeds (crawlerlib.stats): bootstrap intervals, the exact interval
of a share, and intervals on a grid and of a ratio."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from crawlerlib import stats
from crawlerlib.course import claims
from crawlerlib.course.claims import INCONCLUSIVE


def test_an_optimum_on_a_grid_is_known_to_its_neighbours():
    grid = [1_000, 2_000, 4_000, 8_000]
    assert stats.grid_optimum(grid, 2, (4_000, 4_000)) == (4_000, 2_000, 8_000)
    assert stats.grid_optimum(grid, 0, (1_000, 4_000)) == (1_000, 1_000, 4_000)   # the bootstrap may say more
    assert stats.grid_optimum(grid, 3, (8_000, 8_000)) == (8_000, 4_000, 8_000)   # an edge stays an edge
    with pytest.raises(ValueError, match="grid"):
        stats.grid_optimum([3, 2, 1], 0, (1, 1))
    with pytest.raises(ValueError, match="index"):
        stats.grid_optimum(grid, 4, (1, 1))


def test_a_ratio_of_intervals_is_the_widest_they_allow():
    assert stats.ratio_of((8.0, 6.0, 10.0), (2.0, 1.0, 4.0)) == (4.0, 1.5, 10.0)
    assert stats.ratio_of(3.0, 1.5) == (2.0, 2.0, 2.0)
    with pytest.raises(ValueError, match="positive"):
        stats.ratio_of((1.0, -1.0, 2.0), 1.0)


def test_a_share_of_seeds_gets_an_exact_binomial_interval():
    share, low, high = stats.proportion(np.zeros(10, dtype=bool))
    assert share == 0 and low == 0 and high == pytest.approx(1 - 0.05 ** (1 / 10))  # the rule of three's cousin
    share, low, high = stats.proportion(np.ones(10, dtype=bool))
    assert share == 1 and high == 1 and low == pytest.approx(0.05 ** (1 / 10))
    share, low, high = stats.proportion(np.array([True, False] * 20))
    assert share == 0.5 and low < 0.5 < high and high - low < 0.3
    # none failing of 10 cannot establish "never": the verdict is inconclusive, not holds
    assert claims.at_most("failures", stats.proportion(np.zeros(10, dtype=bool)), 0.0).verdict == INCONCLUSIVE
    with pytest.raises(ValueError, match="outcomes"):
        stats.proportion([0.5, 1.0])
    with pytest.raises(ValueError, match="outcomes"):
        stats.proportion(np.array([], dtype=bool))


@pytest.mark.parametrize("n", [1, 7, 10, 60])
def test_the_clopper_pearson_interval_is_scipy_stats_beta_quantiles(n):
    from scipy.stats import beta

    tail = (1 - 0.9) / 2
    for k in range(n + 1):
        share, low, high = stats.proportion(np.arange(n) < k, confidence=0.9)
        assert share == k / n
        assert low == (0.0 if k == 0 else beta.ppf(tail, k, n - k + 1))
        assert high == (1.0 if k == n else beta.ppf(1 - tail, k + 1, n - k))


def test_every_bootstrap_of_the_package_is_the_one_resample_and_percentile_interval():
    from crawlerlib import metrics

    v = np.random.default_rng(5).normal(size=11)
    est, low, high = stats.bootstrap_interval(v, np.median, confidence=0.8, n_boot=500, seed=3)
    replicates = np.median(v[stats.resample(np.random.default_rng(3), v.size, 500)], axis=1)
    assert (low, high) == tuple(np.quantile(replicates, [0.1, 0.9])) and est == np.median(v)
    summary = metrics.summarize(v, confidence=0.8, n_boot=500, seed=3)
    assert (summary.ci_low, summary.ci_high) == (low, high)
    # the draws are numpy's Generator.choice with replacement, as summarize always made them
    drawn = np.random.default_rng(3).choice(v, size=(500, v.size), replace=True)
    assert np.array_equal(drawn, v[stats.resample(np.random.default_rng(3), v.size, 500)])
    assert stats.percentile_interval(np.arange(12.0).reshape(6, 2), 0.5, axis=0).shape == (2, 2)


def test_the_latin_hypercube_keeps_one_point_per_stratum():
    from crawlerlib import hpo

    points = hpo.latin_hypercube(9, 3, seed=4)
    assert all(sorted(np.floor(points[:, k] * 9).astype(int)) == list(range(9)) for k in range(3))


def test_first_reaching_is_the_first_grid_point_at_or_over_the_line():
    grid = [10_000, 20_000, 30_000, 40_000]
    assert stats.first_reaching(grid, [0.0, 0.5, 0.2, 0.9], 0.5) == 20_000   # reaching counts (≥), the first one
    assert isinstance(stats.first_reaching(np.array(grid), [0, 0, 1, 1], 0.5), int)
    assert stats.first_reaching(grid, [0.1, 0.2, 0.3, 0.4], 0.5) is None
    with pytest.raises(ValueError, match="values of shape"):
        stats.first_reaching(grid, [0.1, 0.2], 0.5)
    with pytest.raises(ValueError, match="threshold"):
        stats.first_reaching(grid, [0.1, 0.2, 0.3, 0.4], np.nan)


def test_parabola_vertex_reads_the_optimum_between_grid_points():
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    assert stats.parabola_vertex(x, -(x - 2.3) ** 2) == pytest.approx(2.3)  # exact on a parabola
    assert stats.parabola_vertex(x, x) == 4.0                                # the best point at an edge
    assert stats.parabola_vertex(x, [0, 1, np.nan, 1.5, 0]) == 3.0          # a NaN neighbour: the argmax itself
    assert stats.parabola_vertex(x, [0, 1, 1, 1, 0]) == 1.5                  # first of a flat top: between it and the next
    assert stats.parabola_vertex(x, [0, 1, 3, 5, 0]) == pytest.approx(39 / 14)  # through (2, 3), (3, 5), (4, 0)
    with pytest.raises(ValueError, match="grid is invalid"):
        stats.parabola_vertex([1.0, 0.5, 2.0], [0, 1, 0])
    with pytest.raises(ValueError, match="values of shape"):
        stats.parabola_vertex(x, [0, 1])
    with pytest.raises(ValueError, match="values is invalid"):
        stats.parabola_vertex(x, [np.nan] * 5)


@given(st.integers(1, 30), st.sampled_from([0.0, 0.05, 0.1, 0.2, 0.25, 0.49]), st.integers(0, 2**32 - 1))
def test_the_trimmed_mean_is_scipy_stats_trim_mean(n, trim, seed_):
    from scipy import stats as scipy_stats

    values = np.random.default_rng(seed_).standard_normal((4, n, 3))
    for axis in (0, 1, 2):
        assert np.allclose(stats.trimmed_mean(values, trim, axis=axis), scipy_stats.trim_mean(values, trim, axis=axis),
                           rtol=0, atol=1e-12)
    outlier = np.r_[np.zeros(9), 1e6]  # one run in ten, however large, does not move a 10 % trimmed mean
    assert stats.trimmed_mean(outlier, 0.1) == 0.0


@pytest.mark.parametrize("values, trim, match", [([1.0, 2.0, 3.0], 0.7, "trim=0.7 is invalid"),
                                                 ([1.0, 2.0], float("nan"), "trim=nan is invalid"),
                                                 ([1.0, 2.0], True, "trim=True is invalid"),
                                                 ([], 0.1, "at least one value"), (3.0, 0.1, "at least one value")])
def test_a_trimmed_mean_refuses_what_it_cannot_average(values, trim, match):
    with pytest.raises(ValueError, match=match):
        stats.trimmed_mean(values, trim)
