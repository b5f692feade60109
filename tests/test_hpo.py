import warnings

import numpy as np
import pytest

from crawlerlib import hpo, metrics
from crawlerlib.agents import q_learning
from crawlerlib.hpo.sweeps import SweepResult


def test_power_law_fit_recovers_known_parameters():
    rng = np.random.default_rng(0)
    B = np.array([1e4, 3e4, 1e5, 3e5, 1e6])
    y = 645 * B ** 0.39
    fit = hpo.fit_power_law(B, y)
    assert fit.a == pytest.approx(645, rel=1e-6) and fit.b == pytest.approx(0.39, rel=1e-6)
    replicates = y * np.exp(rng.normal(0, 0.05, (300, len(B))))
    noisy = hpo.fit_power_law(B, y, replicates)
    assert noisy.b_ci[0] < 0.39 < noisy.b_ci[1]


def test_saturation_fit_recovers_known_parameters():
    B = np.array([1e4, 2.5e4, 5e4, 1e5, 2.5e5])
    y = 42_000 * B / (B + 30_000)
    fit = hpo.fit_saturation(B, y)
    assert fit.t_inf == pytest.approx(42_000, rel=1e-4) and fit.k == pytest.approx(30_000, rel=1e-4)
    assert fit(1e9) == pytest.approx(42_000, rel=1e-3)


def test_fits_reject_bad_input():
    with pytest.raises(ValueError, match="at least 2 budgets"):
        hpo.fit_power_law([1.0], [2.0])
    with pytest.raises(ValueError, match="> 0"):
        hpo.fit_saturation([1.0, 2.0], [0.0, 1.0])


def _result(values):
    values = np.asarray(values, dtype=float)
    configs = [dict(budget=100, eps_decay=d) for d in (10, 20, 30)]
    nan = np.full(values.shape, np.nan)
    return SweepResult(configs, np.arange(values.shape[1]), values, values, nan, nan)


def test_best_config_uses_the_seed_average_not_the_luckiest_run():
    # config 0 has the single best run, config 1 the best mean
    result = _result([[0.0, 0.0, 0.0, 8.0], [2.0, 2.0, 2.0, 2.5], [1.0, 1.0, 1.0, 1.0]])
    best = hpo.best_config(result, key="eps_decay", metric="mean_v")
    assert best.index == 1 and best.value == pytest.approx(2.125)
    assert best.p_best.sum() == pytest.approx(1.0) and best.p_best[1] > 0.5
    assert best.ci[0] <= 20 <= best.ci[1]


def test_a_trimmed_best_config_is_not_moved_by_one_lucky_run():
    # act 8's case on base 150000: a decay that barely explores, one seed of ten lucks into a gait at 0.4
    lone = [0.002] * 9 + [0.4]
    explores = [0.0, 0.0, 0.01, 0.02, 0.03, 0.03, 0.04, 0.05, 0.05, 0.06]
    result = _result([lone, explores, [0.001] * 10])
    assert hpo.best_config(result, key="eps_decay").index == 0  # the plain mean: 0.0418 against 0.029
    trimmed = hpo.best_config(result, key="eps_decay", trim=0.1)
    assert trimmed.index == 1 and trimmed.value == pytest.approx(np.mean(sorted(explores)[1:-1]))
    winners = hpo.bootstrap_winners(result, n_boot=400, seed=1, trim=0.1)
    same_resamples = hpo.best_config(result, key="eps_decay", n_boot=400, seed=1, trim=0.1)
    assert np.array_equal(np.bincount(winners, minlength=3) / 400, same_resamples.p_best)
    assert trimmed.p_best[1] > hpo.best_config(result, key="eps_decay").p_best[1]
    # trim = 0 is the plain mean, winners and all
    assert np.array_equal(hpo.bootstrap_winners(result, n_boot=50, seed=2, trim=0.0), hpo.bootstrap_winners(result, n_boot=50, seed=2))


@pytest.mark.parametrize("trim, match", [(0.5, "trim=0.5 is invalid"), (-0.1, "trim=-0.1 is invalid"),
                                         (float("nan"), "trim=nan is invalid"), ("0.1", "trim='0.1' is invalid")])
def test_trim_is_validated(trim, match):
    result = _result([[1.0, 2.0], [2.0, 3.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match=match):
        hpo.best_config(result, key="eps_decay", trim=trim)
    with pytest.raises(ValueError, match=match):
        hpo.bootstrap_winners(result, trim=trim)


def test_a_trimmed_mean_needs_every_seeds_value():
    result = _result([[1.0, np.nan, 2.0], [2.0, 3.0, 1.0], [0.0, 1.0, 1.0]])
    assert hpo.best_config(result, key="eps_decay").index == 1  # NaN skipped by the plain mean
    with pytest.raises(ValueError, match="missing values"):
        hpo.best_config(result, key="eps_decay", trim=0.2)


@pytest.mark.parametrize("n_seeds", [3, 8, 10, 17])
def test_bootstrap_winners_are_the_resample_by_resample_argmax(n_seeds):
    """All resamples in one array give the winners of the plain loop, NaN (a run that never got there) included."""
    rng = np.random.default_rng(n_seeds)
    values = rng.normal(size=(3, n_seeds))
    values[0, : n_seeds // 2] = np.nan  # configuration 0 often has no value in a resample
    result = SweepResult([dict(budget=100, eps_decay=d) for d in (10, 20, 30)], np.arange(n_seeds), values, values,
                         values, values)
    picks = np.random.default_rng(4).integers(0, n_seeds, size=(300, n_seeds))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "mean of empty slice" where a resample has only NaN
        plain = [np.nanargmax(np.nanmean(values[:, p], axis=1)) for p in picks]
    assert np.array_equal(hpo.bootstrap_winners(result, "t85", n_boot=300, seed=4), plain)
    nothing = SweepResult(result.configs, result.seeds, values, values, values, np.full(values.shape, np.nan))
    with pytest.raises(ValueError, match="no value for any configuration"):
        hpo.bootstrap_winners(nothing, "t85")


def test_sweep_matches_direct_runs(small_mdp):
    configs = [dict(budget=3000, eps_decay=d) for d in (500, 2000)]
    result = hpo.sweep(small_mdp, configs, seeds=[0, 1], progress=False, v_star=1.0)
    direct = q_learning(small_mdp, budget=3000, seeds=[0, 1], eps_decay=2000)
    assert np.allclose(result.max_v[1], metrics.max_velocity(direct.rewards))
    assert result.max_v.shape == (2, 2) and len(result.rows()) == 4
    assert result.column("eps_decay").tolist() == [500, 2000]
    with pytest.raises(ValueError, match="greedy=True"):  # not computed unless asked: it costs a solve per run
        result.values("greedy_v")
    asked = hpo.sweep(small_mdp, configs, seeds=[0, 1], progress=False, greedy=True)
    assert np.allclose(asked.values("greedy_v")[1], metrics.greedy_velocity(small_mdp, direct.Q))
    assert np.array_equal(asked.max_v, result.max_v)


def test_sweep_rejects_bad_input(small_mdp):
    with pytest.raises(ValueError, match="configs"):
        hpo.sweep(small_mdp, [], seeds=[0])
    with pytest.raises(ValueError, match="agent"):
        hpo.sweep(small_mdp, [dict(budget=10)], seeds=[0], agent="sarsa")
    with pytest.raises(ValueError, match="budget"):
        hpo.sweep(small_mdp, [dict(budget=-1)], seeds=[0], progress=False)


def test_an_error_while_training_keeps_its_own_message_and_names_the_configuration(small_mdp):
    # a step size the spec allows but training diverges with (a value outside the spec is refused before any
    # configuration trains: tests/test_spec.py)
    configs = [dict(budget=2000, horizon=10), dict(budget=2000, horizon=10, baseline_lr=1e300)]
    with pytest.raises(ValueError, match="baseline_lr") as raised:
        hpo.sweep(small_mdp, configs, seeds=[0], agent="reinforce", progress=False)
    assert "configs" not in str(raised.value)  # the agent's message, not a sweep's verdict on it
    assert raised.value.__notes__ == [f"(while hpo.sweep trained configs[1] = {configs[1]!r})"]
    assert any(entry.name == "reinforce" for entry in raised.traceback)  # the traceback reaches into the agent
    with pytest.raises(ValueError, match="metric"):
        _result([[1.0]]).values("reward")


def test_band_contracts_around_the_optimum():
    trajectory = hpo.evolve_band(lambda x: -np.abs(np.log(x) - np.log(3e4)), 1e3, 1e6, population=12, generations=5)
    widths = [np.log(hi) - np.log(lo) for lo, hi in trajectory.bands]
    assert widths[-1] < widths[0] / 3
    assert trajectory.centre[-1] == pytest.approx(3e4, rel=0.5)
    assert len(trajectory.samples) == 5 and all(len(s) == 12 for s in trajectory.samples)


def test_band_rejects_bad_bounds():
    with pytest.raises(ValueError, match="low < high"):
        hpo.evolve_band(lambda x: x, 10.0, 5.0)
    with pytest.raises(ValueError, match="population"):
        hpo.evolve_band(lambda x: x, 1.0, 5.0, population=1)
