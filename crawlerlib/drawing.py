"""Drawing the crawler: its body, arm and hand in a given state, for figures and animations.

The geometry follows the physics exactly. The arm is mounted on the body's front top corner
(W, H); the tip of the hand is at (x, y) relative to the body's rear ground corner. When the tip
would go below the ground, the body tips back about its rear corner until the tip touches the
ground, which puts the tip at distance d = √(x² + y²) from that corner: the same distance the
displacement formula uses, so a drawn gait and the rewards agree.
"""

from __future__ import annotations

import numpy as np

from . import elementary, physics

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
    # the course's own cos and sin, and the rotation written out, so a frame is the same on every machine
    elbow = shoulder + La * np.array([elementary.cos(theta), elementary.sin(theta)])
    tip = elbow + Lh * np.array([elementary.cos(phi), elementary.sin(phi)])
    tilt = float(np.arctan2(-tip[1], tip[0])) if tip[1] < 0 else 0.0
    c, s = float(elementary.cos(tilt)), float(elementary.sin(tilt))

    def rotated(points):
        points = np.asarray(points, dtype=float)
        return np.stack([c * points[..., 0] - s * points[..., 1], s * points[..., 0] + c * points[..., 1]], axis=-1)

    body = np.array([[0, 0], [W, 0], [W, H], [0, H], [0, 0]], dtype=float)
    shift = np.array([x, 0.0])
    return {
        "body": rotated(body) + shift,
        "shoulder": rotated(shoulder) + shift,
        "elbow": rotated(elbow) + shift,
        "tip": rotated(tip) + shift,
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


def gait_scene(mdp, states, positions, title: str = "", view_width: float = 260.0, mark_every: float = 50.0):
    """A figure of the crawler walking through ``states``, and ``update(k)`` that shows frame k.

    ``positions[k]`` is the body's x before step k (the running sum of the rewards), so frame k
    shows the robot in ``states[k]`` at ``positions[k]``. The camera follows the body: the robot is
    drawn in place and the ground moves under it (its marks, the grid and the distance labels),
    which keeps the axes themselves still, so each frame redraws only what moved. Save it with
    :func:`crawlerlib.plotting.save_frames`; :func:`animate_gait` plays it.

    Returns
    -------
    (figure, update)
        ``update(k)`` draws frame k and returns the artists it changed.
    """
    import matplotlib as mpl
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.transforms import offset_copy

    states, positions = np.asarray(states), np.asarray(positions, dtype=float)
    if states.shape != positions.shape or states.ndim != 1 or len(states) == 0:
        raise ValueError(f"states {states.shape} and positions {positions.shape} must be equal-length 1-D arrays")
    if not np.isfinite(positions).all():
        raise ValueError("positions is invalid: expected finite numbers")
    fig, ax = plt.subplots(figsize=(6.4, 2.8))
    left = -40.0  # the body's rear corner sits 40 units from the left edge
    artist = CrawlerArtist(ax, mdp, int(states[0]), 0.0)
    ax.set(xlim=(left, left + view_width), ylim=(-30, 120), xticks=[], yticks=[], title=title)
    label_points = mpl.font_manager.FontProperties(size=mpl.rcParams["xtick.labelsize"]).get_size_in_points()
    below = mpl.rcParams["xtick.major.size"] + mpl.rcParams["xtick.major.pad"]  # where tick labels would start
    ax.set_xlabel("x (distance units)", labelpad=below + 1.2 * label_points + mpl.rcParams["axes.labelpad"])
    n_marks = int(np.ceil(view_width / mark_every)) + 1  # the most marks the view can hold at once
    grid = LineCollection([], transform=ax.get_xaxis_transform(), colors=mpl.rcParams["grid.color"],
                          linewidths=mpl.rcParams["grid.linewidth"], alpha=mpl.rcParams["grid.alpha"], zorder=0.5)
    marks = LineCollection([], colors=GROUND_COLOR, linewidths=1, zorder=1)
    ax.add_collection(grid)
    ax.add_collection(marks)
    below_axis = offset_copy(ax.get_xaxis_transform(), fig=fig, units="points", y=-below)
    labels = [ax.text(0, 0, "", transform=below_axis, ha="center", va="top", clip_on=False, fontsize=label_points)
              for _ in range(n_marks)]
    readout = ax.text(0.01, 0.95, "", transform=ax.transAxes, va="top", family="monospace")

    def update(k):
        x = positions[k]
        first = np.ceil((x + left) / mark_every) * mark_every  # the first mark in view, in world units
        world = first + mark_every * np.arange(n_marks)
        world = world[world - x <= left + view_width]
        screen = world - x
        grid.set_segments([[(u, 0.0), (u, 1.0)] for u in screen])
        marks.set_segments([[(u, -8.0), (u, 0.0)] for u in screen])
        for i, label in enumerate(labels):  # one label per mark in view; the rest hidden
            label.set_visible(i < len(screen))
            if i < len(screen):
                label.set(x=screen[i], text=f"{world[i]:.0f}")
        velocity = x / k if k else 0.0
        readout.set_text(f"step {k:4d}   x = {x:6.1f}   x/step = {velocity:.3f}")
        return (*artist.update(int(states[k]), 0.0), grid, marks, *labels, readout)

    update(0)
    fig.tight_layout()
    return fig, update


def animate_gait(mdp, states, positions, title: str = "", interval: int = 80, view_width: float = 260.0):
    """The :func:`gait_scene` as a ``matplotlib.animation.FuncAnimation``, to play in a notebook.

    To save a GIF, pass the scene to :func:`crawlerlib.plotting.save_frames`: it redraws only what moves.
    """
    from matplotlib.animation import FuncAnimation

    fig, update = gait_scene(mdp, states, positions, title=title, view_width=view_width)
    return FuncAnimation(fig, update, frames=len(states), interval=interval, blit=True)
