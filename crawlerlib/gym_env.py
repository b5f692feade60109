"""The crawler as a Gymnasium environment, so other RL libraries can train on it.

After ``import crawlerlib`` (or ``gymnasium.register_envs(crawlerlib)``),
``gymnasium.make("crawlerlib/Crawler-v0")`` (36 × 52, the study's resolution) or
``"crawlerlib/CrawlerCS188-v0"`` (9 × 13). Observations are state indices (``Discrete``), with the
joint angles and the body's position in ``info``; actions are the four joint moves; the reward is
Δx; there is no terminal state, and registration sets a time limit of 1,000 steps. Each step reads
the same ``T``/``R`` tables as :class:`crawlerlib.CrawlerMDP`.
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from .mdp import CrawlerMDP

ENV_IDS = {"crawlerlib/Crawler-v0": (36, 52), "crawlerlib/CrawlerCS188-v0": (9, 13)}
MAX_EPISODE_STEPS = 1_000


class CrawlerEnv(gymnasium.Env):
    """Gymnasium view of :class:`CrawlerMDP`.

    Parameters
    ----------
    n_arm, n_hand : int
        The resolution.
    render_mode : None or "rgb_array"
        ``"rgb_array"`` draws the robot with the course's own drawing (:mod:`crawlerlib.drawing`).

    ``reset(seed=..., options={"random_start": True})`` starts from a state drawn with the
    environment's seeded generator; by default every episode starts at ``mdp.start``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, n_arm: int = 36, n_hand: int = 52, render_mode=None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r} is invalid: expected None or 'rgb_array'")
        self.mdp = CrawlerMDP(n_arm, n_hand)
        self.observation_space = spaces.Discrete(self.mdp.n_states)
        self.action_space = spaces.Discrete(self.mdp.n_actions)
        self.render_mode = render_mode
        self.state, self.x, self._canvas = self.mdp.start, 0.0, None

    def _info(self):
        theta, phi = self.mdp.angles(self.state)
        return {"theta": float(theta), "phi": float(phi), "x": self.x, "buckets": self.mdp.decode(self.state)}

    def reset(self, *, seed=None, options=None):
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
            raise ValueError(f"seed={seed!r} is invalid: expected None or a non-negative integer")
        if options is not None and not isinstance(options, dict):
            raise ValueError(f"options={options!r} is invalid: expected None or a dict")
        unknown = set(options or {}) - {"random_start"}
        if unknown:
            raise ValueError(f"options={options!r} is invalid: the only option is 'random_start'")
        random_start = (options or {}).get("random_start", False)
        if not isinstance(random_start, (bool, np.bool_)):
            raise ValueError(f"options['random_start']={random_start!r} is invalid: expected True or False")
        super().reset(seed=seed)
        self.state = int(self.np_random.integers(self.mdp.n_states)) if random_start else self.mdp.start
        self.x = 0.0
        return self.state, self._info()

    def step(self, action):
        if isinstance(action, (bool, np.bool_)) or not self.action_space.contains(action):
            raise ValueError(f"action={action!r} is invalid: expected an integer in 0..3")
        reward = float(self.mdp.R[self.state, int(action)])
        self.state = int(self.mdp.T[self.state, int(action)])
        self.x += reward
        return self.state, reward, False, False, self._info()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._canvas is None:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            from .drawing import CrawlerArtist

            figure = Figure(figsize=(4, 2), dpi=80)
            self._canvas = FigureCanvasAgg(figure)
            self._ax = figure.add_axes([0, 0, 1, 1])
            self._ax.set_axis_off()
            self._artist = CrawlerArtist(self._ax, self.mdp, self.state, self.x)
            self._ax.set_ylim(-30, 120)
        self._artist.update(self.state, self.x)
        self._ax.set_xlim(self.x - 40, self.x + 220)
        self._canvas.draw()
        return np.asarray(self._canvas.buffer_rgba())[:, :, :3].copy()


def register_envs() -> None:
    """Register the crawler's environments with Gymnasium (run by ``import crawlerlib``)."""
    for env_id, (n_arm, n_hand) in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="crawlerlib.gym_env:CrawlerEnv",
                               kwargs=dict(n_arm=n_arm, n_hand=n_hand), max_episode_steps=MAX_EPISODE_STEPS)


register_envs()
