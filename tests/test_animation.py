"""GIFs drawn on the figure's canvas (plotting.save_animation): every frame kept, margins cropped, the
figure's dpi restored."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from PIL import Image  # noqa: E402

from crawlerlib import plotting  # noqa: E402


def test_a_gif_has_every_frame_cropped_margins_and_moving_content(tmp_path, monkeypatch):
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    fig, ax = plt.subplots(figsize=(4, 3), dpi=100)
    ax.set_aspect("equal")  # a narrow axes in a wide figure: white margins to crop
    ax.set(xlim=(0, 1), ylim=(0, 2))
    (line,) = ax.plot([0, 1], [0, 0], lw=4)
    anim = FuncAnimation(fig, lambda k: line.set_ydata([k / 2, k / 2]) or (line,), frames=4)
    path = plotting.save_animation(anim, "moving.gif", fps=5, progress=True)  # with a bar over the frames
    gif = Image.open(path)
    assert gif.n_frames == 4
    assert gif.size[0] < 4 * 120 and gif.size[1] <= 3 * 120  # cropped from the 480 × 360 canvas
    frames = []
    for k in range(4):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB")))
    assert not np.array_equal(frames[0], frames[3])  # the line moved
    assert fig.get_dpi() == 100  # the writer put the figure's dpi back


def test_blitted_frames_redraw_what_changes_over_one_background(tmp_path, monkeypatch):
    import pytest

    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    fig, ax = plt.subplots(figsize=(4, 3), dpi=100)
    grid = np.zeros((5, 6))
    image = ax.imshow(grid, vmin=0, vmax=4, cmap="viridis")  # 0 dark purple, 4 yellow
    title = ax.set_title("")
    ax.set_xlabel("a static label")

    def update(k):
        grid[:] = 0
        grid[k % 5, :] = 4  # a bright row that moves down
        image.set_data(grid)
        title.set_text(f"frame {k}")
        return image, title

    path = plotting.save_frames(fig, update, 5, "blit.gif", fps=5)
    gif = Image.open(path)
    assert gif.n_frames == 5
    frames = []
    for k in range(5):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB"), dtype=int))
    yellow = [(f[..., 0] > 200) & (f[..., 1] > 200) & (f[..., 2] < 100) for f in frames]
    bright_rows = [np.flatnonzero(mask.sum(axis=1) > 20) for mask in yellow]
    assert all(rows.size for rows in bright_rows) and bright_rows[0].mean() < bright_rows[4].mean()  # the row moved
    sizes = [rows.size for rows in bright_rows]  # one cell high (to a pixel): no trail of earlier frames
    assert max(sizes) - min(sizes) <= 2
    bottom = slice(frames[0].shape[0] - 15, None)  # the x label's strip: drawn once, the same in every frame
    assert all(np.array_equal(frames[0][bottom], f[bottom]) for f in frames)
    assert not plt.fignum_exists(fig.number)
    with pytest.raises(ValueError, match="n_frames"):
        plotting.save_frames(plt.figure(), update, 0, "none.gif")
