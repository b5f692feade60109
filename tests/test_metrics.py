import numpy as np
import pytest
from helpers import TinyMDP

from crawlerlib import metrics


def test_max_velocity_finds_the_best_window():
    r = np.zeros(5000)
    r[2000:3000] = 1.0
    assert metrics.max_velocity(r) == 1.0
    assert metrics.max_velocity(np.stack([r, r / 2])) == pytest.approx([1.0, 0.5])
    assert metrics.max_velocity(np.arange(10.0), window=2) == 8.5


def test_the_first_full_window_counts():
    r = np.r_[np.ones(1000), np.zeros(1000)]
    assert metrics.max_velocity(r) == 1.0


def test_mean_velocity_and_percent():
    assert metrics.mean_velocity([1.0, 2.0, 3.0]) == 2.0
    assert metrics.percent_of_optimum(0.45, 0.9) == pytest.approx(50.0)


def test_steps_to_fraction_reports_the_first_step_or_none():
    r = np.r_[np.zeros(2000), np.ones(3000)]
    # the trailing mean at step t is (t − 2000) / 1000: it reaches 0.85 at t = 2850
    assert metrics.steps_to_fraction(r, ceiling=1.0) == 2850
    assert metrics.steps_to_fraction(np.zeros(3000), ceiling=1.0) is None
    assert metrics.steps_to_fraction(np.stack([r, np.zeros(5000)]), 1.0) == [2850, None]


def test_trailing_mean_is_aligned_with_steps():
    r = np.arange(1.0, 6.0)  # steps 1..5 pay 1..5
    assert metrics.trailing_mean(r, window=2).tolist() == [1.5, 2.5, 3.5, 4.5]


def test_greedy_velocity_follows_the_table(chain):
    Q_cycle = np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
    Q_stay = np.array([[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]])
    assert metrics.greedy_velocity(chain, Q_cycle) == pytest.approx(1 / 3)
    assert metrics.greedy_velocity(chain, np.stack([Q_cycle, Q_stay])) == pytest.approx([1 / 3, 0.2])


def test_greedy_velocity_with_ties_is_a_markov_chain(chain):
    # state 0 ties its two actions: half the time it enters the 1-2-0 cycle, half it stays;
    # staying is also tied, so in the long run the chain lives on the class {0, 1, 2} with
    # state 0 choosing at random: a closed form from the stationary distribution.
    Q = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
    # chain: 0 -> 1 or 0 (½ each); 1 -> 2; 2 -> 0. π(0) = 2π(1), π(1) = π(2): π = (1/2, 1/4, 1/4)
    # reward: state 0 pays ½·0 + ½·0.2 = 0.1, state 1 pays 1, state 2 pays 0
    assert metrics.greedy_velocity(chain, Q) == pytest.approx(0.5 * 0.1 + 0.25 * 1.0)


def test_greedy_velocity_sums_over_closed_classes():
    # from 0 a tie leads to one of two absorbing states paying 1 and 0.4: the mean of the two
    T = [[1, 2], [1, 1], [2, 2]]
    R = [[0.0, 0.0], [1.0, 1.0], [0.4, 0.4]]
    Q = np.array([[5.0, 5.0], [1.0, 0.0], [1.0, 2.0]])
    assert metrics.greedy_velocity(TinyMDP(T, R), Q) == pytest.approx(0.7)


def _monte_carlo(T, R, Q, start, steps, burn, runs, rng):
    maximal = Q == Q.max(axis=1, keepdims=True)
    total = 0.0
    for _ in range(runs):
        s = start
        for t in range(steps):
            acts = np.flatnonzero(maximal[s])
            a = acts[rng.integers(len(acts))]
            if t >= burn:
                total += R[s, a]
            s = T[s, a]
    return total / (runs * (steps - burn))


@pytest.mark.parametrize("seed", range(6))
def test_greedy_velocity_agrees_with_rollouts_on_random_tables_with_ties(seed):
    rng = np.random.default_rng(seed)
    n, m = 7, 3
    T = rng.integers(0, n, size=(n, m))
    R = rng.random((n, m))
    Q = rng.integers(0, 2, size=(n, m)).astype(float)  # many ties
    exact = metrics.greedy_velocity(TinyMDP(T, R), Q)
    # the limit is the same in every run only if one closed class is reachable; average many runs
    estimate = _monte_carlo(T, R, Q, 0, steps=2000, burn=500, runs=300, rng=rng)
    assert exact == pytest.approx(estimate, abs=0.03)


def test_greedy_velocity_without_ties_is_the_limit_cycle_mean():
    from crawlerlib import CrawlerMDP
    from crawlerlib.planning import limit_cycle

    mdp = CrawlerMDP(5, 7)
    rng = np.random.default_rng(3)
    for _ in range(20):
        Q = rng.random((mdp.n_states, mdp.n_actions))
        assert metrics.greedy_velocity(mdp, Q) == pytest.approx(limit_cycle(mdp, np.argmax(Q, axis=1)).mean_reward)


def test_steps_or_never_counts_never_as_after_the_budget():
    assert metrics.steps_or_never([120, None, 80], budget=500).tolist() == [120, 501, 80]
    assert metrics.steps_or_never([None, None], budget=10).dtype == np.int64
    with pytest.raises(ValueError, match="budget"):
        metrics.steps_or_never([1], budget=0)


def test_summarize():
    s = metrics.summarize([1, 2, 3, 4, 5])
    assert (s.median, s.q25, s.q75, s.n, s.minimum, s.maximum) == (3, 2, 4, 5, 1, 5)
    assert s.ci_low <= s.median <= s.ci_high
    assert metrics.summarize([2.0] * 4).ci_low == 2.0


def test_metrics_reject_bad_arguments():
    with pytest.raises(ValueError, match="window"):
        metrics.max_velocity(np.zeros(10), window=20)
    with pytest.raises(ValueError, match="window"):
        metrics.max_velocity(np.zeros(10), window=0)
    with pytest.raises(ValueError, match="rewards"):
        metrics.max_velocity(np.zeros((2, 2, 2)))
    with pytest.raises(ValueError, match="ceiling"):
        metrics.steps_to_fraction(np.zeros(2000), ceiling=0)
    with pytest.raises(ValueError, match="fraction"):
        metrics.steps_to_fraction(np.zeros(2000), ceiling=1, fraction=1.5)
    with pytest.raises(ValueError, match="v_star"):
        metrics.percent_of_optimum(0.4, -1)
    with pytest.raises(ValueError, match="values"):
        metrics.summarize([])
    with pytest.raises(ValueError, match="Q"):
        metrics.greedy_velocity(TinyMDP([[0]], [[0.0]]), np.zeros((2, 2)))


def test_the_jitted_scans_equal_the_trailing_mean_definitions_exactly():
    rng = np.random.default_rng(11)
    for shape, window in [((4, 2500), 1000), ((3, 700), 50), ((1, 1000), 1000)]:
        r = np.abs(rng.normal(size=shape)) * (rng.random(shape) < 0.3)
        means = metrics.trailing_mean(r, window)
        assert np.array_equal(metrics.max_velocity(r, window), means.max(axis=1))
        for threshold in np.quantile(means, [0.1, 0.6, 0.99]).tolist() + [means.max() + 1.0]:
            first = [int(np.argmax(row)) + window if row.any() else None for row in means >= threshold]
            assert metrics.steps_to_fraction(r, threshold, 1.0, window) == first
    assert metrics.max_velocity(r[0], window) == means.max()  # one trace gives a float


@pytest.mark.parametrize("n_runs", [1, 2, 5, 10, 11])
def test_median_over_runs_is_numpys_median_bit_for_bit(n_runs):
    rng = np.random.default_rng(n_runs)
    values = rng.normal(size=(n_runs, 5_000))
    values[:, :100] = 0.25  # ties
    assert np.array_equal(metrics.median_over_runs(values), np.median(values, axis=0))
    with pytest.raises(ValueError, match="values"):
        metrics.median_over_runs(values[0])


def test_population_velocities_are_max_and_mean_velocity():
    rewards = np.random.default_rng(4).normal(size=(6, 3_000))
    best, mean = metrics.population_velocities(rewards)
    assert np.array_equal(best, metrics.max_velocity(rewards)) and np.array_equal(mean, metrics.mean_velocity(rewards))
    with pytest.raises(ValueError, match="rewards"):
        metrics.population_velocities(rewards[:, :10])


@pytest.mark.parametrize("n_runs", [2, 3, 7])
def test_large_populations_are_scanned_in_parallel_with_the_same_numbers(n_runs, monkeypatch):
    rng = np.random.default_rng(n_runs)
    r = np.abs(rng.normal(size=(n_runs, 4_000))) * (rng.random((n_runs, 4_000)) < 0.3)
    serial_best = metrics.max_velocity(r)
    serial_t = metrics.steps_to_fraction(r, 0.4, 1.0)
    monkeypatch.setattr(metrics, "PARALLEL_SCAN", 1)  # every population above the threshold: scanned in shares
    assert np.array_equal(metrics.max_velocity(r), serial_best)
    assert metrics.steps_to_fraction(r, 0.4, 1.0) == serial_t
    assert np.array_equal(metrics.population_velocities(r)[0], serial_best)
    assert np.array_equal(metrics.max_velocity(r[::-1]), serial_best[::-1])  # each run keeps its own answer


@pytest.mark.parametrize("parallel", [False, True])
def test_trailing_mean_is_the_numpy_formula_bit_for_bit(parallel, monkeypatch):
    """The compiled trailing mean adds what np.cumsum adds, in its order: the formula's floats exactly."""
    if parallel:
        monkeypatch.setattr(metrics, "PARALLEL_SCAN", 1)
    rng = np.random.default_rng(5)
    for shape, window in [((4, 2_500), 1000), ((3, 700), 50), ((1, 1_000), 1000), ((5, 3_001), 7)]:
        r = rng.normal(size=shape) * (rng.random(shape) < 0.4)
        x = np.concatenate([np.zeros((shape[0], 1)), np.cumsum(r, axis=1)], axis=1)
        assert np.array_equal(metrics.trailing_mean(r, window), (x[:, window:] - x[:, :-window]) / window)
    assert np.array_equal(metrics.trailing_mean(r[0], window), ((x[:, window:] - x[:, :-window]) / window)[0])
