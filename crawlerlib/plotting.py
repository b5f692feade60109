"""Shared figure style and saving, so every act's figures look like one course."""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from .paths import figures_dir

OPTIMUM_COLOR = "#2ca02c"
ACTION_COLORS = ("#1f77b4", "#aec7e8", "#d62728", "#ff9896")  # arm up/down, hand up/down


def use_course_style() -> None:
    """Readable defaults for lecture slides and the static site."""
    mpl.rcParams.update(
        {
            "figure.dpi": 100,
            "savefig.dpi": 120,
            "savefig.bbox": "tight",
            "axes.spines.top": False,
            "axes.spines.right": False,
            "axes.grid": True,
            "grid.alpha": 0.3,
            "axes.titleweight": "bold",
            "font.size": 10,
            "legend.frameon": False,
        }
    )


def optimum_line(ax, v_star: float, label: str = "v* (Karp, optimum)", orientation: str = "h", **kwargs):
    """Draw the optimum as a dashed reference line."""
    style = dict(color=OPTIMUM_COLOR, ls="--", lw=1.5, label=f"{label} = {v_star:.3f}") | kwargs
    return ax.axhline(v_star, **style) if orientation == "h" else ax.axvline(v_star, **style)


def save(fig, name: str):
    """Save ``fig`` as ``figures/<name>`` and return the path."""
    path = figures_dir() / name
    fig.savefig(path)
    return path


def save_animation(animation, name: str, fps: int = 12):
    """Save a matplotlib animation as a GIF under ``figures/`` (Pillow, no external tools)."""
    from matplotlib.animation import PillowWriter

    path = figures_dir() / name
    animation.save(path, writer=PillowWriter(fps=fps))
    plt.close(animation._fig)
    return path


def state_grid(mdp, values):
    """Per-state ``values`` as an (n_arm, n_hand) image."""
    return np.asarray(values).reshape(mdp.n_arm, mdp.n_hand)


def state_heatmap(ax, mdp, values, cmap="viridis", label=None, **kwargs):
    """Per-state values on the (hand bucket → x, arm bucket → y) grid, with a colour bar."""
    image = ax.imshow(state_grid(mdp, values), origin="lower", cmap=cmap, aspect="auto", **kwargs)
    ax.set_xlabel("hand bucket j")
    ax.set_ylabel("arm bucket i")
    ax.grid(False)
    if label is not None:
        ax.figure.colorbar(image, ax=ax, label=label)
    return image


#: grid direction (Δj, Δi) of each action, for arrows on the state grid
ACTION_ARROWS = np.array([(0, 1), (0, -1), (1, 0), (-1, 0)], dtype=float)


def policy_arrows(ax, mdp, policy, **kwargs):
    """One arrow per state in the direction its action moves the joints, coloured by action."""
    i, j = np.divmod(np.arange(mdp.n_states), mdp.n_hand)
    d = ACTION_ARROWS[np.asarray(policy)]
    colors = np.array(ACTION_COLORS)[np.asarray(policy)]
    style = dict(angles="xy", scale_units="xy", scale=1.6, width=0.004) | kwargs
    return ax.quiver(j, i, d[:, 0], d[:, 1], color=colors, **style)


def path_on_grid(ax, mdp, states, closed=True, **kwargs):
    """Draw a sequence of states (e.g. a limit cycle) as a path on the state grid."""
    i, j = np.divmod(np.asarray(states), mdp.n_hand)
    if closed:
        i, j = np.r_[i, i[:1]], np.r_[j, j[:1]]
    style = dict(color="white", lw=2.5, marker="o", ms=4) | kwargs
    return ax.plot(j, i, **style)
