"""Shared figure style and saving, so every act's figures look like one course."""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt

from .paths import figures_dir

OPTIMUM_COLOR = "#2ca02c"
METHOD_COLORS = {
    "optimal": OPTIMUM_COLOR,
    "q_learning": "#1f77b4",
    "dqn": "#9467bd",
    "count": "#ff7f0e",
    "ucb": "#8c564b",
    "dyna_q": "#17becf",
    "r_max": "#d62728",
}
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
