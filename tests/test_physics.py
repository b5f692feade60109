import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, physics

ANGLES = dict(
    theta=st.floats(-np.pi / 6, np.pi / 6, allow_nan=False),
    phi=st.floats(-5 * np.pi / 6, 0.0, allow_nan=False),
)


def test_tip_position_at_hand_worked_angles():
    # θ = 0, φ = 0: arm and hand straight out from the shoulder at (80, 40)
    assert physics.tip_position(0.0, 0.0) == pytest.approx((80 + 60 + 40, 40))
    # θ = 0, φ = −π/2: hand hangs straight down, 40 below the shoulder: tip on the ground line
    x, y = physics.tip_position(0.0, -np.pi / 2)
    assert (x, y) == pytest.approx((140.0, 0.0), abs=1e-12)


def test_displacement_in_the_air_is_zero():
    assert physics.displacement(0.0, 0.0, 0.1, -0.2) == 0.0


def test_displacement_on_the_ground_is_the_change_of_tip_distance():
    # both tips below ground: Δ = d0 − d1, computed by hand here
    th0, ph0, th1, ph1 = -0.5, -2.0, -0.45, -2.0
    x0, y0 = 60 * np.cos(th0) + 40 * np.cos(ph0) + 80, 60 * np.sin(th0) + 40 * np.sin(ph0) + 40
    x1, y1 = 60 * np.cos(th1) + 40 * np.cos(ph1) + 80, 60 * np.sin(th1) + 40 * np.sin(ph1) + 40
    assert y0 < 0 and y1 < 0
    assert physics.displacement(th0, ph0, th1, ph1) == pytest.approx(np.hypot(x0, y0) - np.hypot(x1, y1))


def test_displacement_when_the_tip_comes_down_uses_the_ground_crossing():
    # arm at −π/6 puts the elbow at height 10; the hand swings from φ = −0.1 (tip 6 above the
    # ground) to φ = −π/2 (tip 30 below): the tip lands where the segment crosses y = 0
    th, ph0, ph1 = -np.pi / 6, -0.1, -np.pi / 2
    x0, y0 = 60 * np.cos(th) + 40 * np.cos(ph0) + 80, 60 * np.sin(th) + 40 * np.sin(ph0) + 40
    x1, y1 = 60 * np.cos(th) + 80, -30.0
    assert y0 > 0
    crossing = x0 - y0 * (x1 - x0) / (y1 - y0)
    expected = crossing - np.hypot(x1, y1)
    assert physics.displacement(th, ph0, th, ph1) == pytest.approx(expected)
    # and lifting the hand back up returns the body exactly
    assert physics.displacement(th, ph1, th, ph0) == pytest.approx(-expected)


def test_displacement_broadcasts_elementwise():
    th = np.linspace(-0.5, 0.5, 7)
    out = physics.displacement(th, -2.0, th + 0.01, -2.0)
    assert out.shape == (7,)
    assert np.allclose(out, [physics.displacement(t, -2.0, t + 0.01, -2.0) for t in th])


@given(**{k + "0": v for k, v in ANGLES.items()}, **{k + "1": v for k, v in ANGLES.items()})
def test_every_move_is_undone_by_its_reverse(theta0, phi0, theta1, phi1):
    forward = physics.displacement(theta0, phi0, theta1, phi1)
    backward = physics.displacement(theta1, phi1, theta0, phi0)
    assert forward == pytest.approx(-backward, abs=1e-9)


@pytest.mark.parametrize("shape", [(36, 52), (9, 13), (2, 2)])
def test_tables_are_reversible(shape):
    mdp = CrawlerMDP(*shape)
    s = np.arange(mdp.n_states)
    for a in range(4):
        s2 = mdp.T[s, a]
        moved = s2 != s
        back = physics.INVERSE_ACTION[a]
        assert (mdp.T[s2[moved], back] == s[moved]).all()
        assert np.allclose(mdp.R[s2[moved], back], -mdp.R[s[moved], a], atol=1e-12)
        assert (mdp.R[~moved, a] == 0).all()


def test_angle_grids_include_both_ends():
    assert physics.arm_angles(36)[[0, -1]] == pytest.approx([-np.pi / 6, np.pi / 6])
    assert physics.hand_angles(52)[[0, -1]] == pytest.approx([-5 * np.pi / 6, 0.0])


@pytest.mark.parametrize("n", [1, 0, -3, 2.5, "9"])
def test_bad_bucket_counts_raise(n):
    with pytest.raises(ValueError, match="n_arm"):
        physics.arm_angles(n)
    with pytest.raises(ValueError, match="n_hand"):
        physics.hand_angles(n)
