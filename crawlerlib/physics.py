"""The crawler's continuous geometry: joint angles, the hand's tip, and the body's displacement.

Everything here works elementwise on arrays (NumPy, with the course's own cos, sin and hypot), so the MDP tables are built in
one vectorised call. Lengths are in the CS188 drawing units (the body is 80 wide).

The tip of the hand, relative to the body's ground corner, is

    x(θ, φ) = La·cos θ + Lh·cos φ + W,      y(θ, φ) = La·sin θ + Lh·sin φ + H,

and ``y < 0`` means the tip is pressed into the ground. When the tip is on the ground it acts as
a pivot: the body is dragged so that the tip's distance from the body corner is what changes.
"""

from __future__ import annotations

import numpy as np

from . import _validate, elementary

BODY_WIDTH = 80.0
BODY_HEIGHT = 40.0
ARM_LENGTH = 60.0
HAND_LENGTH = 40.0

ARM_RANGE = (-np.pi / 6, np.pi / 6)
HAND_RANGE = (-5 * np.pi / 6, 0.0)

ARM_UP, ARM_DOWN, HAND_UP, HAND_DOWN = 0, 1, 2, 3
#: the finest resolution of one joint (the study uses 36 and 52; 10,000 is already far beyond use)
MAX_BUCKETS = 10_000
ACTION_NAMES = ("arm up", "arm down", "hand up", "hand down")
#: (Δi, Δj) of each action on the (arm bucket, hand bucket) grid
ACTION_DELTAS = np.array([(1, 0), (-1, 0), (0, 1), (0, -1)], dtype=np.int64)
#: the action that undoes each action
INVERSE_ACTION = np.array([ARM_DOWN, ARM_UP, HAND_DOWN, HAND_UP], dtype=np.int64)
#: on a slippery floor, the move carried out instead of each commanded one: the next in the cycle
#: arm up → hand up → arm down → hand down → arm up
SLIP_ACTION = np.array([HAND_UP, HAND_DOWN, ARM_DOWN, ARM_UP], dtype=np.int64)


def arm_angles(n_arm: int) -> np.ndarray:
    """The ``n_arm`` evenly spaced arm angles θ_i, both ends of [−π/6, π/6] included."""
    n_arm = _validate.integer("n_arm", n_arm, low=2, high=MAX_BUCKETS)
    return np.linspace(*ARM_RANGE, n_arm)


def hand_angles(n_hand: int) -> np.ndarray:
    """The ``n_hand`` evenly spaced hand angles φ_j, both ends of [−5π/6, 0] included."""
    n_hand = _validate.integer("n_hand", n_hand, low=2, high=MAX_BUCKETS)
    return np.linspace(*HAND_RANGE, n_hand)


def tip_position(theta, phi):
    """Position (x, y) of the hand's tip relative to the body's ground corner."""
    theta, phi = _validate.float_array("theta", theta), _validate.float_array("phi", phi)
    # the course's own correctly rounded cos and sin, so the MDP's tables are the same on every machine
    x = ARM_LENGTH * elementary.cos(theta) + HAND_LENGTH * elementary.cos(phi) + BODY_WIDTH
    y = ARM_LENGTH * elementary.sin(theta) + HAND_LENGTH * elementary.sin(phi) + BODY_HEIGHT
    return x, y


def displacement(theta0, phi0, theta1, phi1):
    """Forward displacement Δ of the body when the joints move from (θ0, φ0) to (θ1, φ1).

    The four cases of the specification, with d(x, y) = √(x² + y²) the tip's distance from the
    body's ground corner:

    * tip on the ground before and after (y1 < 0, y0 ≤ 0): Δ = d0 − d1
    * tip comes down (y1 < 0, y0 > 0): Δ = x_c − d1, x_c where the segment crosses y = 0
    * tip in the air throughout (y1 ≥ 0, y0 ≥ 0): Δ = 0
    * tip lifts off (y1 ≥ 0, y0 < 0): Δ = d0 − x_c

    Works elementwise on arrays; returns a float or an array of the broadcast shape.
    """
    angles = [_validate.float_array(name, v) for name, v in
              (("theta0", theta0), ("phi0", phi0), ("theta1", theta1), ("phi1", phi1))]
    try:
        np.broadcast_shapes(*(a.shape for a in angles))
    except ValueError:
        raise ValueError(f"the angles' shapes {[a.shape for a in angles]} are invalid: they must broadcast together "
                         "(theta0, phi0, theta1, phi1)") from None
    x0, y0 = tip_position(angles[0], angles[1])
    x1, y1 = tip_position(angles[2], angles[3])
    d0, d1 = elementary.hypot(x0, y0), elementary.hypot(x1, y1)
    with np.errstate(divide="ignore", invalid="ignore"):
        # where the straight segment between the two tips crosses the ground line y = 0,
        # written from the end that is in the air (the specification's two forms)
        coming_down = x0 - y0 * (x1 - x0) / (y1 - y0)
        lifting_off = x1 - y1 * (x0 - x1) / (y0 - y1)
    delta = np.where(
        y1 < 0,
        np.where(y0 <= 0, d0 - d1, coming_down - d1),
        np.where(y0 >= 0, 0.0, d0 - lifting_off),
    )
    return delta[()] if delta.ndim == 0 else delta
