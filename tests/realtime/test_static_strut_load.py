"""The levelled static state of the strut tractor (bundled ``hydro``) against hand values.

At rest on a level road the front struts are levelled to their design length, so every body sits
at its design position relative to the chassis and the whole vehicle is one rigid body pitched by
its static pitch.  Two hand values follow, independent of either vehicle model's equations:

* the **front tyre load** from the moment balance of the whole vehicle about the rear contact line,
  every body at its own CoG (not the study's lumping):
  ``2 Fz_f = M g (c_x - x_r + (c_z - z_r) theta) / (x_f - x_r + (z_f - z_r) theta)`` with ``c`` the
  vehicle's CoG, ``x, z`` of the front and rear wheel centres and ``theta`` the pitch (nose down +:
  a point at height z moves forward by ``z theta``; the contact patches stay below the centres);
* the **strut force** from the corner's virtual work along the travel (chassis held):
  ``F_s MR = Fz_f dz_B/ds - g sum_b m_b dz_b/ds`` with ``MR = -dL/ds`` the motion ratio, ``dz_B/ds = 1``
  (the contact point is below the wheel centre, the travel is the centre's chassis z) and the sum
  over the corner's moving bodies (wheel, upright, wishbones, tie rod), each CoG's rise per unit
  travel from the kinematic loop solved at +-1 mm -- a wishbone's CoG a third of the way from its
  hinge rises a third as much as its ball joint.

Before the models carried the links' own weight, the real-time model's lumped split
(``perc_sprung`` particles at the wheel centre and at the axle CoG) held the strut 20 N below
the multibody model's (16 005 against 16 025 N).
"""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.kinematics.solver import solve
from offhighway.maneuvers import standard
from offhighway.suspension.templates import template_for

H = 1e-3  # travel step of the central differences [m]
MIRROR = np.array([1.0, -1.0, 1.0])
FRONT_BODIES = ("wheel_f", "strut_f", "wishbone_up", "wishbone_low", "steer_link")


@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


def vehicle_cog(veh):
    """Mass [kg] and CoG [m] of the whole vehicle, every body at its own CoG (the side bodies are
    the left ones: mirrored for the right)."""
    m, first = 0.0, np.zeros(3)
    for name, b in veh.bodies.items():
        cogs = [b.cog] if name in ("sprung", "axle", "steer_cyl") else [b.cog, b.cog * MIRROR]
        for c in cogs:
            m += b.mass
            first += b.mass * np.asarray(c, dtype=float)
    return m, first / m


def hand_front_tyre_load(veh, pitch):
    """One front tyre's load [N] from the whole vehicle's moment balance (module docstring)."""
    m, c = vehicle_cog(veh)
    g = veh.geometry["g"]
    a = veh.hardpoints_side("left")["A"]
    x_r, z_r = -veh.geometry["w"], veh.rear_wheel_center_z
    return 0.5 * m * g * (c[0] - x_r + (c[2] - z_r) * pitch) / (a[0] - x_r + (a[2] - z_r) * pitch)


def corner_rates(veh, side="left"):
    """``(sum_b m_b dz_b/ds [kg], dL/ds)`` of the front corner at the design position: the bodies'
    CoG rise and the strut length R1-R2 per unit travel, by central differences of the loop."""
    tpl = template_for(veh, side)
    s = np.array([-H, H])
    rack = np.zeros(2)
    sol = solve(tpl, s, rack, source=veh.source, field="front_suspension.hardpoints")
    lifted = 0.0
    for name, (R, origin, ref0) in tpl.body_frames(sol.q, rack).items():
        cog = np.asarray(veh.bodies[name].cog, dtype=float) * (MIRROR if side == "right" else 1.0)
        P = origin + np.einsum("nij,j->ni", R, cog - ref0)
        lifted += veh.bodies[name].mass * (P[1, 2] - P[0, 2]) / (2 * H)
    assert set(tpl.body_frames(sol.q, rack)) == set(FRONT_BODIES)
    L = tpl.damper_length(sol.q)
    return lifted, (L[1] - L[0]) / (2 * H)


@pytest.fixture(scope="module")
def rt_rest(hydro):
    """The real-time model at rest: the first sample of the standing load step (no load yet)."""
    return oh.simulate(hydro, standard("load-step", hydro, duration=0.05), model="rt")


def hand_strut_force(veh, fz_front, side="left"):
    """The strut's push-apart force [N] at rest from the corner's virtual work (module docstring)."""
    lifted, dlen = corner_rates(veh, side)
    return (fz_front - veh.geometry["g"] * lifted) / -dlen


def test_front_tyre_load_is_the_whole_vehicles_moment_balance(hydro, rt_rest):
    pitch = float(rt_rest["chassis.pitch"][0])
    hand = hand_front_tyre_load(hydro, pitch)
    # first order in the pitch (1e-4 rad: its square is 1e-8 of the lever arms); the lumping's
    # particles at the axle CoG were 2.2 N off
    for tag in ("fl", "fr"):
        assert rt_rest[f"tire_{tag}.fz"][0] == pytest.approx(hand, abs=0.01)
    m, _c = vehicle_cog(hydro)
    total = sum(rt_rest[f"tire_{w}.fz"][0] for w in ("fl", "fr", "rl", "rr"))
    assert total == pytest.approx(m * hydro.geometry["g"], rel=1e-9)


def test_strut_force_is_the_corners_virtual_work(hydro, rt_rest):
    for tag, side in (("fl", "left"), ("fr", "right")):
        hand = hand_strut_force(hydro, hand_front_tyre_load(hydro, float(rt_rest["chassis.pitch"][0])), side)
        # the model's motion ratio is the K&C tables' bicubic patch, 1e-6 of the loop's (0.02 N);
        # the lumped split on the travel was 24 N off
        assert rt_rest[f"strut_{tag}.force"][0] == pytest.approx(hand, abs=0.1)
        # levelled: at the design length, so the force is the gas's at the design state plus the oil
        assert abs(rt_rest[f"susp_{tag}.travel"][0]) < 1e-6
