"""Shared figure style and saving, so every act's figures look like one course."""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import AbstractMovieWriter

from . import _validate
from .paths import figures_dir
from .progress import progress_bar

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
    """Save ``fig`` as ``figures/<name>`` and return the path.

    In a notebook (matplotlib's inline backend) the saved file is also shown, at the size the inline
    backend would show the figure, and the figure is closed: drawing a large figure a second time
    for the notebook costs as much as saving it, and the picture is the same.
    """
    path = figures_dir() / name
    fig.savefig(path)
    if "inline" in mpl.get_backend():
        from IPython.display import Image, display
        from PIL import Image as PILImage

        with PILImage.open(path) as image:
            pixels = image.size[0]
        # the inline backend draws at figure.dpi: the same inches, in fewer pixels than the file
        display(Image(filename=str(path), width=round(pixels * mpl.rcParams["figure.dpi"] / _savefig_dpi(fig))))
        plt.close(fig)
    return path


def _savefig_dpi(fig) -> float:
    dpi = mpl.rcParams["savefig.dpi"]
    return fig.dpi if dpi == "figure" else float(dpi)


class _GifWriter(AbstractMovieWriter):
    """A matplotlib movie writer that draws each frame on the figure's own canvas and encodes the GIF with
    one palette, taken from the first frame.

    matplotlib's ``PillowWriter`` calls ``savefig`` for every frame (a fresh layout and a copy of the
    whole image each time) and lets Pillow choose a palette per frame; drawing on the canvas and sharing
    one palette makes the same GIF about four times faster.
    """

    def setup(self, fig, outfile, dpi=None):
        super().setup(fig, outfile, dpi or _savefig_dpi(fig))
        self._frames, self._figure_dpi = [], fig.get_dpi()
        fig.set_dpi(self.dpi)

    def grab_frame(self, **savefig_kwargs):
        self.fig.canvas.draw()
        self.add_frame(np.asarray(self.fig.canvas.buffer_rgba()))

    def add_frame(self, rgba) -> None:
        self._frames.append(rgba[..., :3].copy())

    def finish(self):
        from PIL import Image

        self.fig.set_dpi(self._figure_dpi)
        # crop the white margins every frame shares, as savefig's bbox="tight" would (a few pixels kept)
        background = np.asarray(mpl.colors.to_rgb(self.fig.get_facecolor())) * 255
        # a pixel is inked if in some frame a channel is more than 8 off the background: if the channel's
        # least value over the frames is below b − 8 or its largest above b + 8 (in the frames' integers)
        least, largest = self._frames[0].copy(), self._frames[0].copy()
        for frame in self._frames[1:]:
            np.minimum(least, frame, out=least)
            np.maximum(largest, frame, out=largest)
        inked = np.zeros(least.shape[:2], bool)
        for channel, b in enumerate(background):
            inked |= (least[..., channel] < np.ceil(b - 8)) | (largest[..., channel] > np.floor(b + 8))
        rows, cols = np.flatnonzero(inked.any(axis=1)), np.flatnonzero(inked.any(axis=0))
        if rows.size:
            pad = 6
            top, bottom = max(rows[0] - pad, 0), rows[-1] + pad + 1
            left, right = max(cols[0] - pad, 0), cols[-1] + pad + 1
            self._frames = [frame[top:bottom, left:right] for frame in self._frames]
        images = [Image.fromarray(np.ascontiguousarray(frame)) for frame in self._frames]
        palette = images[0].quantize(colors=255, method=Image.Quantize.MEDIANCUT)
        frames = [image.quantize(palette=palette, dither=Image.Dither.NONE) for image in images]
        frames[0].save(self.outfile, save_all=True, append_images=frames[1:], duration=int(1000 / self.fps), loop=0)


def save_animation(animation, name: str, fps: int = 12, progress: bool = False):
    """Save a matplotlib animation as a GIF under ``figures/`` (drawn on its canvas, encoded by Pillow).

    ``progress`` shows a bar over the frames.
    """
    path = figures_dir() / name
    canvas = animation._fig.canvas
    # Animation.save asks the canvas for an idle redraw after every frame, and the writer then draws
    # the frame it grabs: two full draws per frame. Muting the idle redraw leaves one.
    canvas.draw_idle = lambda *args, **kwargs: None
    bar = progress_bar(_validate.flag("progress", progress), getattr(animation, "_save_count", None), "frames", "frame")
    try:
        animation.save(path, writer=_GifWriter(fps=fps), progress_callback=lambda frame, total: bar.update())
    finally:
        del canvas.draw_idle
        bar.close()
    plt.close(animation._fig)
    return path


def save_frames(fig, update, n_frames: int, name: str, fps: int = 12):
    """Save the GIF of ``update(k)``, k = 0 … n_frames − 1, under ``figures/``, redrawing only what changes.

    ``update`` changes some artists of ``fig`` and returns them; everything else (axes, ticks,
    colour bar, labels) must stay as it is, so it is drawn once and each frame only redraws the
    returned artists over that background (matplotlib's blitting). For an animation whose axes
    move, use :func:`save_animation`.
    """
    n_frames = _validate.positive_int("n_frames", n_frames)
    path = figures_dir() / name
    writer = _GifWriter(fps=fps)
    writer.setup(fig, path)
    canvas = fig.canvas
    try:
        changing = update(0)
        for artist in changing:
            artist.set_animated(True)  # left out of the background
        canvas.draw()
        background = canvas.copy_from_bbox(fig.bbox)
        # the spines of the axes the changing artists live in are drawn over them, as a full draw does
        spines = [spine for ax in {artist.axes for artist in changing if artist.axes is not None}
                  for spine in ax.spines.values() if spine.get_visible()]
        for k in range(n_frames):
            canvas.restore_region(background)
            for artist in [*update(k), *spines]:
                fig.draw_artist(artist)
            writer.add_frame(np.asarray(canvas.buffer_rgba()))
        writer.finish()
    finally:
        plt.close(fig)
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
    i, j = mdp.decode(np.arange(mdp.n_states))
    d = ACTION_ARROWS[np.asarray(policy)]
    colors = np.array(ACTION_COLORS)[np.asarray(policy)]
    style = dict(angles="xy", scale_units="xy", scale=1.6, width=0.004) | kwargs
    return ax.quiver(j, i, d[:, 0], d[:, 1], color=colors, **style)


def path_on_grid(ax, mdp, states, closed=True, **kwargs):
    """Draw a sequence of states (e.g. a limit cycle) as a path on the state grid."""
    i, j = mdp.decode(np.asarray(states))
    if closed:
        i, j = np.r_[i, i[:1]], np.r_[j, j[:1]]
    style = dict(color="white", lw=2.5, marker="o", ms=4) | kwargs
    return ax.plot(j, i, **style)
