import os
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest

from crawlerlib import drawing, physics
from crawlerlib.parallel import run_all


def test_drawn_tip_never_goes_below_ground_and_keeps_its_distance(mdp):
    for s in range(0, mdp.n_states, 7):
        theta, phi = mdp.angles(s)
        p = drawing.robot_points(theta, phi, x=10.0)
        x, y = physics.tip_position(theta, phi)
        assert p["tip"][1] >= -1e-9
        assert np.hypot(*(p["tip"] - [10.0, 0.0])) == pytest.approx(np.hypot(x, y))
        assert (p["tilt"] > 0) == (y < 0)


def test_artist_updates_in_place(mdp):
    fig, ax = plt.subplots()
    artist = drawing.draw_crawler(ax, mdp)
    before = np.array(artist.hand.get_xydata())
    n_lines = len(ax.lines)
    artist.update(mdp.T[mdp.start, 3], x=5.0)
    assert len(ax.lines) == n_lines
    assert not np.allclose(before, artist.hand.get_xydata())
    plt.close(fig)


def test_the_gait_scene_moves_the_ground_under_a_robot_drawn_in_place(mdp, tmp_path, monkeypatch):
    """The camera follows the body: the robot stays put on screen, the marks and their distance labels
    slide back by the distance walked, and the GIF of the scene has one frame per state."""
    from PIL import Image

    from crawlerlib import plotting

    states = [mdp.start, int(mdp.T[mdp.start, 3]), int(mdp.T[mdp.T[mdp.start, 3], 1])]
    positions = [0.0, 12.5, 61.0]
    fig, update = drawing.gait_scene(mdp, states, positions, title="t")
    ax = fig.axes[0]

    def shown(k):
        update(k)
        labels = {t.get_text(): t.get_position()[0] for t in ax.texts if t.get_visible() and t.get_text().isdigit()}
        return labels, np.array(ax.collections[1].get_segments())[:, 0, 0]  # the ground marks' x on screen

    labels0, marks0 = shown(0)
    assert labels0 == {"0": 0.0, "50": 50.0, "100": 100.0, "150": 150.0, "200": 200.0}  # 0 … 220 in view
    labels2, marks2 = shown(2)
    assert labels2 == {"50": -11.0, "100": 39.0, "150": 89.0, "200": 139.0, "250": 189.0}  # 21 … 281 in view
    assert np.array_equal(marks2, [-11.0, 39.0, 89.0, 139.0, 189.0])
    assert any(t.get_text().startswith("step    2   x =   61.0") for t in ax.texts)
    for k in range(3):  # the body's rear ground corner, the point it tips about, stays at screen x = 0
        update(k)
        assert np.array_equal(ax.patches[0].get_xy()[0], [0.0, 0.0])
    monkeypatch.setenv("CRAWLERLIB_ROOT", str(tmp_path))
    path = plotting.save_frames(fig, update, len(states), "gait.gif", fps=5)
    gif = Image.open(path)
    assert gif.n_frames == 3
    with pytest.raises(ValueError, match="equal-length"):
        drawing.gait_scene(mdp, states, positions[:2])
    with pytest.raises(ValueError, match="finite"):
        drawing.gait_scene(mdp, states, [0.0, np.nan, 1.0])
    plt.close("all")


def test_run_all_runs_everything_and_reraises():
    done = []
    run_all(done.append, 5, workers=2)
    assert sorted(done) == list(range(5))

    def fail(k):
        if k == 3:
            raise RuntimeError("run 3 failed")

    with pytest.raises(RuntimeError, match="run 3"):
        run_all(fail, 5, workers=2)


def test_map_processes_matches_a_plain_loop(small_mdp):
    from crawlerlib.agents import map_processes, q_learning

    calls = [dict(mdp=small_mdp, budget=2000, seeds=[k]) for k in range(3)]
    parallel = map_processes(q_learning, calls, workers=2)
    serial = [q_learning(**c) for c in calls]
    assert all(np.array_equal(p.rewards, s.rewards) for p, s in zip(parallel, serial))


def test_a_recap_has_three_to_five_points():
    from crawlerlib.course import recap

    text = recap(["one 1", "two 2", "three 3"])
    assert text.startswith("**Recap") and text.count("\n* ") == 3
    with pytest.raises(ValueError, match="3 to 5"):
        recap(["one", "two"])
    with pytest.raises(ValueError, match="points"):
        recap("a single string")
    with pytest.raises(ValueError, match="points"):
        recap(["fine", "", "also fine"])


def test_importing_the_package_leaves_the_importers_objects_to_the_collector():
    """No gc.freeze at import: a cycle the importing program made before, and dropped after, is collected
    (frozen, it never would be)."""
    code = ("import gc, weakref\n"
            "class Node: pass\n"
            "a, b = Node(), Node()\n"
            "a.other, b.other = b, a\n"
            "alive = weakref.ref(a)\n"
            "import crawlerlib\n"
            "assert gc.get_freeze_count() == 0, gc.get_freeze_count()\n"
            "del a, b\n"
            "gc.collect()\n"
            "assert alive() is None\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_the_course_kernel_runs_numpy_without_huge_pages():
    """scripts/_env.sh installs the course's kernel with NUMPY_MADVISE_HUGEPAGE=0 (scripts/common.py, the reason beside
    it), and NumPy honours the switch: its import-time setting is then off."""
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    switch_off = dict(os.environ, NUMPY_MADVISE_HUGEPAGE="0")
    probe = "from numpy._core import multiarray as m; print(m._set_madvise_hugepage(False))"
    out = subprocess.run([sys.executable, "-c", probe], env=switch_off, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
    try:
        spec = KernelSpecManager().get_kernel_spec("crawlerlib")
    except NoSuchKernel:
        pytest.skip("the course's kernel is installed by scripts/_env.sh")
    assert spec.env.get("NUMPY_MADVISE_HUGEPAGE") == "0"
