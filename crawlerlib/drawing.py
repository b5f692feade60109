"""Drawing the crawler: its body, arm and hand in a given state, for figures and animations.

The geometry follows the physics exactly. The arm is mounted on the body's front top corner
(W, H); the tip of the hand is at (x, y) relative to the body's rear ground corner. When the tip
would go below the ground, the body tips back about its rear corner until the tip touches the
ground, which puts the tip at distance d = √(x² + y²) from that corner: the same distance the
displacement formula uses, so a drawn gait and the rewards agree.
"""

from __future__ import annotations

import numpy as np

from . import physics

BODY_COLOR = "#4c72b0"
ARM_COLOR = "#dd8452"
HAND_COLOR = "#c44e52"
GROUND_COLOR = "#555555"


def robot_points(theta: float, phi: float, x: float = 0.0) -> dict:
    """World coordinates of the robot's parts with its rear ground corner at (``x``, 0).

    Returns a dict with ``body`` (5×2 closed polygon), ``shoulder``, ``elbow``, ``tip`` (each
    (2,)) and ``tilt`` (the body's rotation in radians, > 0 when the hand props it up).
    """
    W, H, La, Lh = physics.BODY_WIDTH, physics.BODY_HEIGHT, physics.ARM_LENGTH, physics.HAND_LENGTH
    shoulder = np.array([W, H])
    elbow = shoulder + La * np.array([np.cos(theta), np.sin(theta)])
    tip = elbow + Lh * np.array([np.cos(phi), np.sin(phi)])
    tilt = float(np.arctan2(-tip[1], tip[0])) if tip[1] < 0 else 0.0
    c, s = np.cos(tilt), np.sin(tilt)
    rotate = np.array([[c, -s], [s, c]])
    body = np.array([[0, 0], [W, 0], [W, H], [0, H], [0, 0]], dtype=float)
    shift = np.array([x, 0.0])
    return {
        "body": body @ rotate.T + shift,
        "shoulder": rotate @ shoulder + shift,
        "elbow": rotate @ elbow + shift,
        "tip": rotate @ tip + shift,
        "tilt": tilt,
    }


class CrawlerArtist:
    """The robot drawn on a matplotlib ``Axes``, updated in place for animations and widgets.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    mdp : CrawlerMDP
    state : int
        State to draw first (default ``mdp.start``).
    x : float
        Position of the body's rear ground corner.
    """

    def __init__(self, ax, mdp, state=None, x: float = 0.0):
        self.ax, self.mdp = ax, mdp
        self.ground = ax.axhline(0.0, color=GROUND_COLOR, lw=2, zorder=1)
        (self.body,) = ax.fill([], [], color=BODY_COLOR, alpha=0.85, zorder=2)
        (self.arm,) = ax.plot([], [], color=ARM_COLOR, lw=5, solid_capstyle="round", zorder=3)
        (self.hand,) = ax.plot([], [], color=HAND_COLOR, lw=4, solid_capstyle="round", zorder=3)
        (self.joints,) = ax.plot([], [], "o", color="black", ms=4, zorder=4)
        ax.set_aspect("equal")
        self.update(mdp.start if state is None else state, x)

    def update(self, state: int, x: float = 0.0):
        """Redraw in ``state`` with the body at ``x``; returns the changed artists."""
        theta, phi = self.mdp.angles(state)
        p = robot_points(theta, phi, x)
        self.body.set_xy(p["body"])
        self.arm.set_data(*np.column_stack([p["shoulder"], p["elbow"]]))
        self.hand.set_data(*np.column_stack([p["elbow"], p["tip"]]))
        self.joints.set_data(*np.column_stack([p["shoulder"], p["elbow"]]))
        return self.body, self.arm, self.hand, self.joints


def draw_crawler(ax, mdp, state=None, x: float = 0.0, view=(-20, 220, -60, 130)):
    """Draw the crawler in ``state`` (default the start state) and return its :class:`CrawlerArtist`."""
    artist = CrawlerArtist(ax, mdp, state, x)
    left, right, bottom, top = view
    ax.set_xlim(x + left, x + right)
    ax.set_ylim(bottom, top)
    return artist


def animate_gait(mdp, states, positions, title: str = "", interval: int = 80, view_width: float = 260.0):
    """An animation of the crawler through ``states`` with its body at ``positions``.

    ``positions[k]`` is the body's x before step k (the running sum of the rewards), so frame k
    shows the robot in ``states[k]`` at ``positions[k]``. The camera follows the body.
    Returns a ``matplotlib.animation.FuncAnimation``; save it with :func:`crawlerlib.plotting.save_animation`.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    states, positions = np.asarray(states), np.asarray(positions, dtype=float)
    if states.shape != positions.shape or states.ndim != 1 or len(states) == 0:
        raise ValueError(f"states {states.shape} and positions {positions.shape} must be equal-length 1-D arrays")
    fig, ax = plt.subplots(figsize=(6.4, 2.8))
    artist = CrawlerArtist(ax, mdp, int(states[0]), positions[0])
    ax.set_ylim(-30, 120)
    ticks = np.arange(0, positions.max() + view_width, 50)
    ax.vlines(ticks, -8, 0, color=GROUND_COLOR, lw=1)
    label = ax.text(0.01, 0.95, "", transform=ax.transAxes, va="top", family="monospace")
    ax.set_title(title)
    ax.set_xlabel("x (distance units)")
    ax.set_yticks([])
    fig.tight_layout()

    def frame(k):
        x = positions[k]
        ax.set_xlim(x - 40, x - 40 + view_width)
        artist.update(int(states[k]), x)
        velocity = x / k if k else 0.0
        label.set_text(f"step {k:4d}   x = {x:6.1f}   x/step = {velocity:.3f}")
        return (*artist.update(int(states[k]), x), label)

    return FuncAnimation(fig, frame, frames=len(states), interval=interval, blit=False)
