import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import agents, metrics, widgets
from crawlerlib.widgets import bandits, policies

Q_VALUES = st.lists(st.floats(-5, 5, allow_nan=False), min_size=2, max_size=8)


@settings(max_examples=50, deadline=None)
@given(Q_VALUES, st.floats(1e-3, 100))
def test_softmax_is_a_distribution(q, tau):
    p = policies.softmax_probabilities(q, tau)
    assert np.isclose(p.sum(), 1.0) and (p >= 0).all()
    assert 0.0 <= policies.normalized_entropy(p) <= 1.0 + 1e-12


@settings(max_examples=50, deadline=None)
@given(Q_VALUES, st.floats(0, 1))
def test_epsilon_greedy_is_a_distribution(q, eps):
    p = policies.epsilon_greedy_probabilities(q, eps)
    assert np.isclose(p.sum(), 1.0) and (p >= eps / len(q) - 1e-12).all()


def test_limits_of_tau_and_epsilon():
    q = np.array([0.1, 0.9, 0.5])
    assert policies.softmax_probabilities(q, 1e-4) == pytest.approx([0, 1, 0], abs=1e-12)
    assert policies.softmax_probabilities(q, 1e6) == pytest.approx([1 / 3] * 3, abs=1e-5)
    assert policies.epsilon_greedy_probabilities(q, 1.0) == pytest.approx([1 / 3] * 3)
    assert policies.epsilon_greedy_probabilities([1.0, 1.0, 0.0], 0.0) == pytest.approx([0.5, 0.5, 0.0])
    assert policies.normalized_entropy([1 / 3] * 3) == pytest.approx(1.0)
    assert policies.normalized_entropy([1.0, 0.0]) == 0.0


def test_policy_functions_reject_bad_input():
    with pytest.raises(ValueError, match="tau"):
        policies.softmax_probabilities([1, 2], 0)
    with pytest.raises(ValueError, match="epsilon"):
        policies.epsilon_greedy_probabilities([1, 2], 1.5)
    with pytest.raises(ValueError, match="q="):
        policies.softmax_probabilities([1.0], 1.0)
    with pytest.raises(ValueError, match="p="):
        policies.normalized_entropy([0.5, 0.6])


def test_eps_tau_explorer_follows_its_sliders():
    ex = widgets.EpsilonTauExplorer()
    first, renders = ex.widget.children[1].value, ex.view.renders
    ex.tau.value = 1e-3
    assert ex.softmax[np.argmax(ex.q)] == pytest.approx(1.0) and ex.entropy["softmax"] == pytest.approx(0, abs=1e-9)
    assert ex.view.renders == renders + 1 and ex.view.image.value != first
    ex.epsilon.value = 1.0
    assert ex.greedy == pytest.approx(np.full(len(ex.q), 1 / len(ex.q))) and ex.entropy["ε-greedy"] == pytest.approx(1.0)
    assert len(ex.view.figure.axes) == 3  # redrawn in place, never stacked


def test_eps_tau_explorer_on_a_crawler_state(small_mdp):
    Q = agents.q_learning(small_mdp, 5000, seeds=[0]).Q[0]
    ex = widgets.EpsilonTauExplorer(Q=Q, mdp=small_mdp)
    second = ex.state.options[1][1]
    ex.state.value = second
    assert np.array_equal(ex.q, Q[second]) and np.isclose(ex.softmax.sum(), 1.0)


def test_testbed_is_seeded():
    a, b, c = bandits.testbed(10, 0), bandits.testbed(10, 0), bandits.testbed(10, 1)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a.max() == 1.0 and ((a[a < 1] >= 0) & (a[a < 1] < 1)).all()


@pytest.mark.parametrize("strategy", bandits.STRATEGIES)
def test_regret_curves_are_non_decreasing(strategy):
    regret = bandits.cumulative_regret(bandits.testbed(), strategy, horizon=500, runs=20)
    assert (np.diff(regret) >= -1e-12).all() and regret[0] >= 0


def test_ucb_regret_grows_sub_linearly():
    regret = bandits.cumulative_regret(bandits.testbed(10, 3), "UCB", horizon=4000, runs=100, c=2.0)
    first_half, second_half = regret[1999], regret[-1] - regret[1999]
    assert second_half < 0.8 * first_half


def test_greedy_without_exploration_has_linear_regret_but_thompson_does_not():
    means = bandits.testbed(10, 3)
    greedy = bandits.cumulative_regret(means, "ε-greedy", horizon=3000, runs=100, epsilon=0.0)
    thompson = bandits.cumulative_regret(means, "Thompson", horizon=3000, runs=100)
    assert thompson[-1] < greedy[-1]


def test_bandit_explorer_buttons_and_sliders():
    ex = widgets.BanditExplorer(horizon=300, runs=20)
    means, image = ex.means.copy(), ex.view.image.value
    ex.new_arms.click()
    assert ex.seed == 1 and not np.array_equal(means, ex.means) and ex.view.image.value != image
    ex.horizon.value = 600
    assert all(len(curve) == 600 for curve in ex.regret.values())
    before = ex.regret["ε-greedy"][-1]
    ex.epsilon.value = 0.5
    assert ex.regret["ε-greedy"][-1] != before
    assert len(ex.ax_regret.lines) == 3


def _pixels(view):
    return np.asarray(view.canvas.buffer_rgba()).copy()


def _blitted_equals_full_draw(view):
    blitted = _pixels(view)
    for artist in view._changing:
        artist.set_animated(False)
    view.canvas.draw()
    full = _pixels(view)
    for artist in view._changing:
        artist.set_animated(True)
    return np.array_equal(blitted, full)


def test_the_explorers_redraw_only_what_changed_and_the_picture_is_a_full_draws(mdp):
    """The ε/τ explorer (both modes: fixed Q-values, and a Q-table whose state picks the scale) blits too."""
    fixed = widgets.EpsilonTauExplorer()
    for change in (lambda: setattr(fixed.tau, "value", 0.01), lambda: setattr(fixed.epsilon, "value", 0.9)):
        change()
        assert _blitted_equals_full_draw(fixed.view)
    Q = np.random.default_rng(0).normal(size=mdp.T.shape) * np.linspace(0.1, 3, mdp.n_states)[:, None]
    table = widgets.EpsilonTauExplorer(Q=Q, mdp=mdp)
    for state in [option[1] for option in table.state.options[:4]]:
        table.state.value = state
        assert _blitted_equals_full_draw(table.view)
    schedule = widgets.ScheduleExplorer(mdp, seeds=range(2))
    for change in (lambda: setattr(schedule.budget, "value", 20_000), lambda: setattr(schedule.decay, "value", 5_000),
                   lambda: setattr(schedule.budget, "value", 60_000)):
        change()
        assert _blitted_equals_full_draw(schedule.view)


def test_the_bandit_explorer_draws_only_what_changed_and_the_picture_is_a_full_draws():
    """Its render restores a background drawn once and redraws only the changing artists (lines, legend,
    title, the regret axes' ticks, the bars); after any sequence of changes the picture must be, pixel for
    pixel, what drawing the whole figure gives (nothing stale, nothing missing)."""
    ex = widgets.BanditExplorer(horizon=300, runs=20)
    assert ex.view._background is not None and ex.lines["UCB"].get_animated()
    for change in (ex.new_arms.click, lambda: setattr(ex.c, "value", 3.0), lambda: setattr(ex.horizon, "value", 1200),
                   lambda: setattr(ex.epsilon, "value", 0.4), ex.new_arms.click):
        change()
        assert _blitted_equals_full_draw(ex.view)


def test_bandit_arguments_are_checked():
    with pytest.raises(ValueError, match="strategy"):
        bandits.cumulative_regret(bandits.testbed(), "softmax")
    with pytest.raises(ValueError, match="horizon"):
        bandits.cumulative_regret(bandits.testbed(), "UCB", horizon=0)
    with pytest.raises(ValueError, match="n_arms"):
        bandits.testbed(1)


def test_be_the_crawler_position_is_the_sum_of_table_rewards(mdp):
    ex = widgets.BeTheCrawler(mdp)
    pressed = [3, 3, 3, 3, 3, 3, 1, 3, 3, 2]
    expected_state, expected_x = mdp.start, 0.0
    for a in pressed:
        ex.buttons[a].click()
        expected_x += mdp.R[expected_state, a]
        expected_state = mdp.T[expected_state, a]
    assert ex.state == expected_state and ex.x == pytest.approx(expected_x)
    assert f"{expected_x:.2f}" in ex.readout.value
    ex.reset_button.click()
    assert (ex.state, ex.x, ex.rewards) == (mdp.start, 0.0, [])


def test_be_the_crawler_plays_the_optimal_gait(mdp):
    ex = widgets.BeTheCrawler(mdp)
    ex.play_optimal(21)  # the transient of π* from the start
    x0 = ex.x
    ex.play.click()      # one full 16-step cycle
    assert (ex.x - x0) / 16 == pytest.approx(0.8935, abs=5e-4)


def test_schedule_explorer_matches_q_learning(mdp):
    ex = widgets.ScheduleExplorer(mdp, seeds=range(3))
    ex.budget.value, ex.decay.value = 20_000, 12_000
    runs = agents.q_learning(mdp, budget=20_000, seeds=range(3), alpha=0.5, gamma=0.95, eps_decay=12_000)
    expected = np.median(metrics.trailing_mean(runs.rewards, 1000), axis=0)
    assert np.array_equal(ex.curve, expected) and np.array_equal(ex.max_v, metrics.max_velocity(runs.rewards))
    assert ex.line.get_xdata()[-1] <= 20_000


def test_show_offers_the_widget_and_a_static_fallback(monkeypatch):
    shown = []
    monkeypatch.setattr("IPython.display.display", lambda obj, raw=False: shown.append((obj, raw)))
    widgets.EpsilonTauExplorer().show()
    bundle, raw = shown[0]
    assert raw and {"application/vnd.jupyter.widget-view+json", "image/png", "text/html", "text/plain"} <= set(bundle)
    assert "live widget" in bundle["text/html"] and bundle["image/png"] in bundle["text/html"]


def test_regrets_of_several_strategies_in_one_pass_are_each_strategys_own():
    means = bandits.testbed(10, 4)
    together = bandits.cumulative_regrets(means, ["Thompson", "ε-greedy"], horizon=300, runs=7, epsilon=0.2, seed=9)
    assert list(together) == ["Thompson", "ε-greedy"]
    for strategy, curve in together.items():
        alone = bandits.cumulative_regret(means, strategy, horizon=300, runs=7, epsilon=0.2, seed=9)
        np.testing.assert_array_equal(curve, alone)
    with pytest.raises(ValueError, match="strategies"):
        bandits.cumulative_regrets(means, "UCB")
    with pytest.raises(ValueError, match="strategy"):
        bandits.cumulative_regrets(means, ["UCB", "softmax"])


def test_the_bandit_explorer_recomputes_only_the_curves_whose_inputs_changed(monkeypatch):
    ex = widgets.BanditExplorer(horizon=200, runs=10)
    asked = []
    original = bandits.cumulative_regrets
    monkeypatch.setattr(bandits, "cumulative_regrets", lambda means, strategies, *a, **k: asked.append(list(strategies))
                        or original(means, strategies, *a, **k))
    ex.c.value = 2.0
    ex.epsilon.value = 0.3
    ex.new_arms.click()
    assert asked == [["UCB"], ["ε-greedy"], list(bandits.STRATEGIES)]
