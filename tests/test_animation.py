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
    path = plotting.save_animation(anim, "moving.gif", fps=5)
    gif = Image.open(path)
    assert gif.n_frames == 4
    assert gif.size[0] < 4 * 120 and gif.size[1] <= 3 * 120  # cropped from the 480 × 360 canvas
    frames = []
    for k in range(4):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB")))
    assert not np.array_equal(frames[0], frames[3])  # the line moved
    assert fig.get_dpi() == 100  # the writer put the figure's dpi back
