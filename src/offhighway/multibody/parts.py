"""The multibody model's bookkeeping records and small geometry helpers, shared by
:mod:`.model` (the vehicle) and :mod:`.corners` (the per-type front corners).

Frames: chassis frame = Exudyn inertial frame in the design position (ISO 8855: x forward,
y left, z up); every body's reference rotation is the identity, so a body-fixed vector given
in design (chassis) axes is also its body-local vector.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..suspension.geometry import unit

MIRROR = np.array([1.0, -1.0, 1.0])
SIDES = ("left", "right")
FRONT_CORNERS = {"left": "fl", "right": "fr"}
REAR_CORNERS = {"left": "rl", "right": "rr"}
CORNERS = ("fl", "fr", "rl", "rr")


def frame_with_axis(axis, index: int = 2) -> np.ndarray:
    """A rotation matrix whose column ``index`` is the unit vector ``axis``."""
    a = unit(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    b = unit(np.cross(a, helper))
    c = np.cross(a, b)
    cols = [None, None, None]
    cols[index] = a
    cols[(index + 1) % 3] = b
    cols[(index + 2) % 3] = c
    return np.column_stack(cols)


def mirror_body(mass, cog, inertia):
    """(mass, CoG, inertia) of a left-side body mirrored to the right (y -> -y)."""
    M = np.diag(MIRROR)
    return mass, np.asarray(cog) * MIRROR, M @ np.asarray(inertia) @ M


@dataclass
class BodyInfo:
    """An Exudyn body of the model: its indices and the design CoG (chassis frame)."""

    name: str
    obj: int
    node: int
    mass: float
    cog: np.ndarray
    inertia: np.ndarray
    ode2: int = -1  # first ODE2 coordinate index of the node (set after Assemble)


@dataclass
class JointCheck:
    """The independent residual check of one joint: the distance [m] between body ``a``'s and
    body ``b``'s copies of each design point in ``points``.  With ``axis`` (a unit vector fixed to
    body ``a``, design = chassis axes) the gap's component along the current axis is free (a
    sliding joint): only the lateral part counts."""

    name: str
    a: BodyInfo
    b: BodyInfo
    points: tuple
    axis: np.ndarray | None = None


@dataclass
class Corner:
    """Per-wheel bookkeeping."""

    name: str  # fl, fr, rl, rr
    side: str
    front: bool
    wheel: BodyInfo
    carrier: BodyInfo  # upright (front) or chassis (rear)
    A0: np.ndarray  # design wheel centre (chassis frame)
    axis0: np.ndarray  # design spin axis, unit, pointing left (+y): forward rolling = + rotation
    hp: dict = field(default_factory=dict)
    loads: dict = field(default_factory=dict)
    #: the strut's force-element ends ((body, design point), (body, design point)): length and
    #: velocity of the spring/damper, as the kinematics package's damper_length |R2 - R1|
    damper: tuple = ()
    #: steering (kingpin) axis ((body, design point) lower, (body, design point) upper)
    kingpin: tuple = ()
