"""The four classroom widgets. Each is a small class: its computation lives in plain functions
(:mod:`.policies`, :mod:`.bandits`, :func:`schedule_curve`, ``CrawlerMDP.step``), and
``.widget`` is the ipywidgets layout to display. Tests drive the controls and read the state.
"""

from __future__ import annotations

import ipywidgets as w
import numpy as np
from matplotlib.ticker import MaxNLocator

from .. import _validate, agents, metrics, physics, planning
from ..drawing import CrawlerArtist
from ..mdp import CrawlerMDP
from . import bandits, policies
from ._figure import FigureImage, Shows

ILLUSTRATIVE_Q = np.array([1.0, 0.8, 0.5, 0.45, 0.2, -0.3])


class EpsilonTauExplorer(Shows):
    """ε-greedy against softmax on one set of Q-values, with the entropy of each policy.

    Parameters
    ----------
    q : array, optional
        Q-values of n ≥ 2 actions (default: six illustrative values).
    Q, mdp : optional
        A trained (n_states, 4) Q-table and its MDP: then a dropdown picks a crawler state and
        its four Q-values are shown.
    """

    def __init__(self, q=None, Q=None, mdp=None, tau: float = 0.3, epsilon: float = 0.1):
        tau = _validate.real("tau", tau, low=1e-3, high=100.0)  # the slider's range
        epsilon = _validate.real("epsilon", epsilon, low=0.0, high=1.0)
        if Q is not None:
            if not isinstance(mdp, CrawlerMDP):
                raise ValueError(f"mdp={mdp!r} is invalid: a Q-table needs its CrawlerMDP, to name the states")
            Q = _validate.float_array("Q", Q, shape=mdp.T.shape)
        elif q is not None:
            q = policies._q(q)
        self.Q, self.mdp = Q, mdp
        self.tau = w.FloatLogSlider(value=tau, base=10, min=-3, max=2, step=0.05, description="τ (softmax)",
                                    readout_format=".3g", continuous_update=True)
        self.epsilon = w.FloatSlider(value=epsilon, min=0, max=1, step=0.01, description="ε", continuous_update=True)
        controls = [self.tau, self.epsilon]
        if Q is not None:
            visited = np.flatnonzero(np.abs(Q).sum(axis=1) > 0)
            best_first = visited[np.argsort(-Q[visited].max(axis=1), kind="stable")]
            options = [(f"state {s} {mdp.decode(int(s))}", int(s)) for s in best_first[:40]]
            self.state = w.Dropdown(options=options, description="state")
            self.state.observe(lambda _: self.update(), names="value")
            controls.append(self.state)
            self.labels = list(physics.ACTION_NAMES)
        else:
            self.state = None
            self.q_fixed = np.asarray(ILLUSTRATIVE_Q if q is None else q, dtype=float)
            self.labels = [f"a{k}" for k in range(len(self.q_fixed))]
        self.view = FigureImage(figsize=(9, 2.8))
        self.axes = self.view.figure.subplots(1, 3)
        x = np.arange(len(self.q))
        self.bars = [ax.bar(x, np.zeros(len(x)), color=color) for ax, color in zip(self.axes, ["#7f7f7f", "#d62728", "#1f77b4"])]
        for ax in self.axes:
            ax.set_xticks(x, self.labels, fontsize=7, rotation=30)
        self.axes[0].set_title("Q-values", fontsize=9)
        zero = self.axes[0].axhline(0, color="k", lw=0.5)
        self.axes[0].set_ylabel("Q(s, a)", fontsize=8)
        for ax in self.axes[1:]:
            ax.set_ylim(0, 1)
            ax.set_ylabel("π(a | s), probability", fontsize=8)
        for ax in self.axes:
            ax.set_axisbelow(True)  # grid and ticks behind the bars, as bar charts draw them
        self.titles = [ax.set_title("\n", fontsize=9) for ax in self.axes[1:]]
        # What an update changes (the Q panel's scale moves with the state), and what lies on the bars' edges
        # (the zero line, the frames), redrawn over a background that holds the rest: the rotated tick labels.
        self.view.freeze_layout(changing=[self.axes[0].yaxis, *[bar for bars in self.bars for bar in bars], zero,
                                          *[spine for ax in self.axes for spine in ax.spines.values()], *self.titles])
        self.tau.observe(lambda _: self.update(), names="value")
        self.epsilon.observe(lambda _: self.update(), names="value")
        self.widget = w.VBox([w.HBox(controls), self.view.image])
        self.update()

    @property
    def q(self) -> np.ndarray:
        return self.Q[self.state.value] if self.state is not None else self.q_fixed

    def update(self) -> None:
        q = self.q
        self.softmax = policies.softmax_probabilities(q, self.tau.value)
        self.greedy = policies.epsilon_greedy_probabilities(q, self.epsilon.value)
        self.entropy = {"softmax": policies.normalized_entropy(self.softmax),
                        "ε-greedy": policies.normalized_entropy(self.greedy)}
        for bars, values in zip(self.bars, (q, self.softmax, self.greedy)):
            for bar, value in zip(bars, values):
                bar.set_height(value)
        low, high = min(q.min(), 0.0), max(q.max(), 0.0)
        self.axes[0].set_ylim(low - 0.1 * (high - low + 1e-9), high + 0.1 * (high - low + 1e-9))
        self.titles[0].set_text(f"softmax τ = {self.tau.value:.3g}\nentropy {self.entropy['softmax']:.2f}")
        self.titles[1].set_text(f"ε-greedy ε = {self.epsilon.value:.2f}\nentropy {self.entropy['ε-greedy']:.2f}")
        self.view.render()


class BanditExplorer(Shows):
    """Cumulative regret of ε-greedy, UCB and Thompson sampling on a 10-armed testbed.

    Thompson sampling uses a Gaussian model with known noise σ = 1 and prior N(0, 1) per arm
    (see :mod:`crawlerlib.widgets.bandits`). The testbed is seeded; "new arm set" changes the seed.
    """

    def __init__(self, seed: int = 0, horizon: int = 1000, runs: int = 100):
        self.seed = _validate.integer("seed", seed, low=0)
        horizon = _validate.integer("horizon", horizon, low=1, high=5000)  # the sliders' ranges
        runs = _validate.integer("runs", runs, low=1, high=500)
        style = dict(continuous_update=False)
        self.epsilon = w.FloatSlider(value=0.1, min=0, max=0.5, step=0.01, description="ε", **style)
        self.c = w.FloatSlider(value=1.0, min=0, max=5, step=0.1, description="UCB c", **style)
        self.horizon = w.IntSlider(value=horizon, min=min(100, horizon), max=5000, step=100, description="horizon", **style)
        self.runs = w.IntSlider(value=runs, min=min(10, runs), max=500, step=10, description="runs", **style)
        self._curves = {}  # strategy → (its inputs, its regret curve)
        self.new_arms = w.Button(description="new arm set", icon="refresh")
        self.new_arms.on_click(self._new_arms)
        for control in (self.epsilon, self.c, self.horizon, self.runs):
            control.observe(lambda _: self.update(), names="value")
        self.note = w.HTML("<small>Arms: best mean 1.0, others uniform in [0, 1), Gaussian noise σ = 1. "
                           "Thompson sampling: Gaussian posterior with known σ = 1, prior N(0, 1).</small>")
        self.view = FigureImage(figsize=(9, 3.2))
        self.ax_regret, self.ax_arms = self.view.figure.subplots(1, 2, width_ratios=[2, 1])
        self.lines = {s: self.ax_regret.plot([], [], color=color)[0]
                      for s, color in zip(bandits.STRATEGIES, ["#1f77b4", "#ff7f0e", "#2ca02c"])}
        self.ax_regret.set(xlabel="pull t", ylabel="cumulative regret (mean of runs)")
        self.legend = self.ax_regret.legend(list(self.lines.values()), list(self.lines), fontsize=8, loc="upper left")
        self.arm_bars = self.ax_arms.bar(np.arange(10), np.zeros(10))
        self.ax_arms.set(xlabel="the 10 arms (best in green)", ylabel="true mean", title="the testbed", ylim=(0, 1.05),
                         xticks=[], yticks=[0, 0.5, 1])
        for axis in (self.ax_regret.xaxis, self.ax_regret.yaxis):  # few tick labels: text is most of a redraw
            axis.set_major_locator(MaxNLocator(5))
        # What an update changes, in the order matplotlib lists an axes' children (a full draw sorts them by
        # zorder, ties in that order); the frame is redrawn because the curves cross it. The axis labels and
        # the testbed's axes stay in the background.
        self.view.freeze_layout(changing=[*self.lines.values(), *self.ax_regret.spines.values(), self.ax_regret.xaxis,
                                          self.ax_regret.yaxis, self.ax_regret.title, self.legend, *self.arm_bars])
        self.widget = w.VBox([w.HBox([self.epsilon, self.c]), w.HBox([self.horizon, self.runs, self.new_arms]),
                              self.note, self.view.image])
        self.update()

    def _new_arms(self, _button=None) -> None:
        self.seed += 1
        self.update()

    def _curves_now(self) -> dict:
        """Every strategy's mean regret curve. A curve is recomputed only when one of its own inputs
        changed (moving c leaves ε-greedy's and Thompson's curves as they were); the curves to
        recompute are computed together, in one pass on all cores."""
        own = {"ε-greedy": self.epsilon.value, "UCB": self.c.value, "Thompson": None}
        keys = {s: (own[s], self.horizon.value, self.runs.value, self.seed) for s in bandits.STRATEGIES}
        stale = [s for s in bandits.STRATEGIES if self._curves.get(s, (None,))[0] != keys[s]]
        if stale:
            fresh = bandits.cumulative_regrets(self.means, stale, self.horizon.value, self.runs.value,
                                               epsilon=self.epsilon.value, c=self.c.value, seed=self.seed)
            self._curves |= {s: (keys[s], curve) for s, curve in fresh.items()}
        return {s: self._curves[s][1] for s in bandits.STRATEGIES}

    def update(self) -> None:
        self.means = bandits.testbed(10, self.seed)
        self.regret = self._curves_now()
        t = np.arange(1, self.horizon.value + 1)
        labels = {"ε-greedy": f"ε-greedy (ε = {self.epsilon.value:.2f})", "UCB": f"UCB (c = {self.c.value:.1f})",
                  "Thompson": "Thompson (Gaussian)"}
        for (name, line), text in zip(self.lines.items(), self.legend.get_texts()):
            line.set_data(t, self.regret[name])
            text.set_text(labels[name])
        ax = self.ax_regret
        ax.set_xlim(0, self.horizon.value)
        ax.set_ylim(0, 1.05 * max(curve[-1] for curve in self.regret.values()) + 1e-9)
        ax.set_title(f"arm set {self.seed}, {self.runs.value} runs", fontsize=10)
        for bar, mean in zip(self.arm_bars, self.means):
            bar.set_height(mean)
            bar.set_color("#2ca02c" if mean == self.means.max() else "#aaaaaa")
        self.view.render()


class BeTheCrawler(Shows):
    """Drive the crawler with its four buttons, or let the optimal policy play a cycle."""

    def __init__(self, mdp):
        if not isinstance(mdp, CrawlerMDP):
            raise ValueError(f"mdp={mdp!r} is invalid: expected a CrawlerMDP (the widget draws its arm)")
        self.mdp = mdp
        self.policy = planning.value_iteration(mdp, gamma=0.99).policy
        self.buttons = []
        for a, name in enumerate(physics.ACTION_NAMES):
            button = w.Button(description=name)
            button.on_click(lambda _b, a=a: self.press(a))
            self.buttons.append(button)
        self.play = w.Button(description="play optimal (16 steps)", button_style="success")
        self.play.on_click(lambda _b: self.play_optimal(16))
        self.reset_button = w.Button(description="reset", icon="undo")
        self.reset_button.on_click(lambda _b: self.reset())
        self.readout = w.HTML()
        self.view = FigureImage(figsize=(7, 2.6))
        self.ax = self.view.figure.subplots()
        self.artist = CrawlerArtist(self.ax, mdp)
        self.ax.set_ylim(-30, 120)
        self.ax.set_yticks([])
        self.ax.set_xlabel("x (distance units)")
        self.view.freeze_layout()
        self.widget = w.VBox([w.HBox(self.buttons), w.HBox([self.play, self.reset_button]), self.readout, self.view.image])
        self.reset()

    def reset(self) -> None:
        self.state, self.x, self.rewards = self.mdp.start, 0.0, []
        self._draw()

    def press(self, action: int) -> float:
        """Take ``action``; returns its Δx."""
        self.state, reward = self.mdp.step(self.state, action)
        self.x += reward
        self.rewards.append(reward)
        self._draw()
        return reward

    def play_optimal(self, steps: int) -> None:
        for _ in range(steps):
            self.state, reward = self.mdp.step(self.state, int(self.policy[self.state]))
            self.x += reward
            self.rewards.append(reward)
        self._draw()

    def _draw(self) -> None:
        self.artist.update(self.state, self.x)
        self.ax.set_xlim(self.x - 40, self.x + 220)
        n = len(self.rewards)
        last = self.rewards[-1] if n else 0.0
        velocity = self.x / n if n else 0.0
        self.readout.value = (f"<b>state</b> {self.mdp.decode(self.state)} &nbsp; <b>last Δx</b> {last:+.3f} &nbsp; "
                              f"<b>position</b> {self.x:.2f} &nbsp; <b>steps</b> {n} &nbsp; <b>average velocity</b> {velocity:.3f}")
        self.view.render()


def schedule_curve(mdp, budget: int, eps_decay: int, seeds=range(5), alpha: float = 0.5, gamma: float = 0.95):
    """Q-learning with a linear ε schedule: (steps, median trailing-1000 velocity, max_v per seed)."""
    if _validate.positive_int("budget", budget) < metrics.WINDOW:
        raise ValueError(f"budget={budget} is invalid: a learning curve needs at least {metrics.WINDOW} steps")
    runs = agents.q_learning(mdp, budget=budget, seeds=seeds, alpha=alpha, gamma=gamma, eps_decay=eps_decay)
    velocity = metrics.trailing_mean(runs.rewards, window=metrics.WINDOW)
    return np.arange(metrics.WINDOW, budget + 1), np.median(velocity, axis=0), metrics.max_velocity(runs.rewards)


class ScheduleExplorer(Shows):
    """Train Q-learners live for a chosen ε decay and budget and draw their learning curve."""

    def __init__(self, mdp, seeds=range(5), alpha: float = 0.5, gamma: float = 0.95):
        self.mdp, self.seeds, self.alpha, self.gamma = mdp, seeds, alpha, gamma
        self.v_star = planning.max_mean_cycle(mdp)
        style = dict(continuous_update=False)
        self.budget = w.IntSlider(value=50_000, min=10_000, max=200_000, step=5_000, description="budget", **style)
        self.decay = w.IntSlider(value=30_000, min=1_000, max=200_000, step=1_000, description="ε decay", **style)
        self.budget.observe(lambda _: self.update(), names="value")
        self.decay.observe(lambda _: self.update(), names="value")
        self.summary = w.HTML()
        self.view = FigureImage(figsize=(8, 3))
        self.ax = self.view.figure.subplots()
        (self.line,) = self.ax.plot([], [], color="#1f77b4", label=f"median of {len(self.seeds)} seeds")
        optimum = self.ax.axhline(self.v_star, color="#2ca02c", ls="--", label=f"v* = {self.v_star:.3f}")
        self.decay_line = self.ax.axvline(0, color="k", lw=0.8, alpha=0.6, label="ε reaches 0.05")
        self.ax.set(ylim=(-0.02, 1.0), xlabel="training step", ylabel=f"velocity (trailing {metrics.WINDOW})")
        legend = self.ax.legend(loc="upper left", fontsize=8)
        # what an update changes (the curve, the decay marker, the step axis) and what is drawn over them
        # (the v* line, the frame, the legend), in the axes' order; the velocity axis stays in the background
        self.view.freeze_layout(changing=[self.line, optimum, self.decay_line, *self.ax.spines.values(), self.ax.xaxis,
                                          legend])
        self.widget = w.VBox([w.HBox([self.budget, self.decay]), self.summary, self.view.image])
        self.update()

    def update(self) -> None:
        self.steps, self.curve, self.max_v = schedule_curve(self.mdp, self.budget.value, self.decay.value, self.seeds,
                                                            self.alpha, self.gamma)
        stride = max(1, len(self.steps) // 1500)
        self.line.set_data(self.steps[::stride], self.curve[::stride])
        self.decay_line.set_xdata([min(self.decay.value, self.budget.value)] * 2)
        self.ax.set_xlim(0, self.budget.value)
        self.summary.value = (f"max_v per seed: {', '.join(f'{v:.3f}' for v in self.max_v)} &nbsp; "
                              f"<b>median {np.median(self.max_v):.3f}</b> ({100 * np.median(self.max_v) / self.v_star:.0f} % of v*)")
        self.view.render()
