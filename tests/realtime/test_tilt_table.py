"""Tilt table: the standing tractor on a laterally tilted road carries the left-right load transfer of
a hand moment balance; the multibody model, on a tilt made by wheel posts, carries the same.

Why: the gravity moment of the two front unsprung particles in the real-time model's chassis
rotational equations (``M0 += m_us * (d1 * gbz - d2 * gby)`` in ``evaluate_into``) only acts in roll
when the vehicle stands on a side slope.  Flipping the sign of that roll line (the unsprung particles,
about 0.4 m below the chassis CoG, then pull the body uphill instead of downhill) raises the transfer
by about 8 % (2537 -> 2738 N, summed over both axles at 2 deg); no other test notices it.

Setup: a plane road ``z = y tan(beta)`` (left side up), beta = 2 deg, the tractor standing with the
brakes on (target speed 0).  On a slope the RT model's static solve does not know the slope's lateral
load (it solves heave, roll, pitch and the travels only), so the tractor slides a few mm sideways until
the tyres hold it, in a lightly damped lateral-roll oscillation that has decayed to ~0.2 % by 20 s:
30 s are simulated (about 0.03 s of CPU) and the last 2 s averaged.

Hand model (independent of both models' code; only the vehicle file's numbers):

* overturning moment about the road-level longitudinal axis through the middle of the contact patches,
  in the road frame: ``M = g sin(beta) S + g cos(beta) S phi`` with ``S = sum(m_i h_i)`` over every body
  of the vehicle file at its design position (which is the loaded position at rest) -- the rigid part
  plus the lateral shift ``h_i phi`` of every mass when the body rolls by ``phi`` relative to the road;
* that moment is carried by the roll stiffness ``K = K_r + K_f``: the unsuspended rear axle rolls on its
  tyres, ``K_r = c_r t_r^2 / 2``; the front on the wheel rate ``k_s MR^2`` (strut rate times the
  motion ratio squared) in series with the tyres, each ``c t_f^2 / 2``.  So
  ``phi = g sin(beta) S / (K - g cos(beta) S)`` and the tyres carry ``K phi``;
* per axle ``dFz = K_axle phi / (t / 2)``; the test checks the sum over both axles (left minus right).

The roll axis is taken at the ground: the rear axle is rigid, and the front double wishbone's
kinematic roll centre (front-view instant centre of the wishbones, computed below from the hardpoints)
is 23 mm below the ground with a ~17 m swing arm, so the front wheels also roll with the body.  The
hand model neglects: the roll centre's 23 mm, the front unsprung masses' camber lag, the contact patch
moving with wheel travel and tyre deflection (scrub, camber), the tyres' overturning moment, the change
of the motion ratio over the +-2 mm roll travel, and how the RT model lumps the link masses (a
static-equivalent two-particle split).  Its tyre roll moment agrees with the RT model's to 0.25 %,
the summed transfer to 0.25 % and the roll angle to 0.1 %.  Tolerance 2 %: 8 times the present
disagreement, a quarter of the 8 % the sign error makes.

Cross-check: the multibody model cannot stand on the tilted road (its static solve runs the tyres in
their vertical-only mode, so nothing holds the lateral weight component and Newton slides the vehicle
off the road grid, at 1 deg already).  It can stand on a tilt table made of wheel posts (flat road,
each wheel lifted by +-t/2 tan(beta)): gravity stays vertical and no lateral force is needed.  Both
models start from the same (level-body) static state and follow the same transient; after 20 s the
RT and MB transfers agree to 0.4 % and agree with the hand balance (the posts tilt the contact points
about the world x axis, the same balance to cos(beta) = 0.9994).  Same 2 % tolerance.
"""

import math

import numpy as np
import pytest

import offhighway as oh
from offhighway.kinematics import motion_ratio
from offhighway.maneuvers.standard import Maneuver
from offhighway.road.base import FlatRoad, Road

BETA = math.radians(2.0)  # at 3 deg and more the RT static solve fails (a start-pose problem)
WHEELS = ("fl", "fr", "rl", "rr")
#: bodies of the vehicle file that exist once per side (the rest once)
PER_SIDE = ("wheel_f", "wheel_r", "strut_f", "strut_r", "wishbone_up", "wishbone_low", "steer_link")
REL_TOL = 0.02


class TiltedRoad(Road):
    """The plane z = y tan(beta): the left side (+y) up."""

    name = "tilted"

    def __init__(self, beta: float):
        super().__init__()
        self.slope = math.tan(beta)

    def _height(self, x, y):
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return y * self.slope

    def normal(self, x, y, h: float = 1e-3):
        shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
        n = np.zeros(shape + (3,))
        n[..., 1] = -self.slope
        n[..., 2] = 1.0
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


class TiltPosts:
    """Wheel posts, held still, lifting the left wheels and lowering the right by t/2 tan(beta)."""

    def __init__(self, beta: float, track_f: float, track_r: float):
        self.lift = {"f": 0.5 * track_f * math.tan(beta), "r": 0.5 * track_r * math.tan(beta)}

    def displacement(self, t, wheel):
        z = self.lift[wheel[0]] * (1.0 if wheel[1] == "l" else -1.0)
        return np.full(np.shape(np.asarray(t, dtype=float)), z)

    def describe(self):
        return {"name": "tilt posts", "lift": self.lift}


def _front_roll_centre_height(hp):
    """Front-view kinematic roll centre of the double wishbone (left hardpoints, y-z plane) [m]."""

    def line(inner1, inner2, outer):
        yi, zi = 0.5 * (hp[inner1][1] + hp[inner2][1]), 0.5 * (hp[inner1][2] + hp[inner2][2])
        return np.array([yi, zi]), np.array([hp[outer][1] - yi, hp[outer][2] - zi])

    pu, du = line("C1", "C2", "K")
    pl, dl = line("E1", "E2", "D")
    s = np.linalg.solve(np.column_stack([du, -dl]), pl - pu)
    ic = pu + s[0] * du  # instant centre
    b = np.array([hp["B"][1], hp["B"][2]])  # contact patch
    return float(b[1] + (ic[1] - b[1]) * (0.0 - b[0]) / (ic[0] - b[0]))


def hand_transfer(veh, beta):
    """(summed left-right transfer [N] per the module docstring, front, rear, phi [rad], tyre moment)."""
    g = float(veh.geometry["g"])
    S = 0.0
    m_tot = 0.0
    for name, body in veh.bodies.items():
        n = 2 if name in PER_SIDE else 1
        S += n * body.mass * float(body.cog[2])
        m_tot += n * body.mass
    assert m_tot == pytest.approx(veh.total_mass, rel=1e-9)  # every body counted once per copy
    t_f, t_r = float(veh.geometry["track_f"]), float(veh.geometry["track_r"])
    spring = veh.raw["front_suspension"]["spring"]
    assert spring["type"] == "linear"
    k_wheel = float(spring["rate"]) * motion_ratio(veh) ** 2
    c_f, c_r = veh.tire("front").vertical_stiffness, veh.tire("rear").vertical_stiffness
    K_sf, K_tf, K_r = k_wheel * t_f**2 / 2, c_f * t_f**2 / 2, c_r * t_r**2 / 2
    K_f = 1.0 / (1.0 / K_sf + 1.0 / K_tf)
    phi = g * math.sin(beta) * S / (K_f + K_r - g * math.cos(beta) * S)
    d_f, d_r = K_f * phi / (t_f / 2), K_r * phi / (t_r / 2)
    return d_f + d_r, d_f, d_r, phi, (K_f + K_r) * phi


def _transfer(res, tail):
    """Summed (right minus left: the downhill side carries more) transfer, front, rear; mean over ``tail`` samples."""
    fz = {w: np.asarray(res[f"tire_{w}.fz"])[-tail:].mean() for w in WHEELS}
    d_f, d_r = fz["fr"] - fz["fl"], fz["rr"] - fz["rl"]
    return d_f + d_r, d_f, d_r


@pytest.fixture(scope="module")
def veh():
    return oh.load_vehicle()


def test_hand_model_assumptions(veh):
    # ground-level roll axis: the rear axle is rigid and the front roll centre is within 5 cm of the ground
    assert veh.raw["rear_axle"]["type"] == "rigid"
    assert abs(_front_roll_centre_height(veh.raw["front_suspension"]["hardpoints"])) < 0.05


def test_tilted_road_load_transfer_matches_hand_balance(veh):
    man = Maneuver(
        "tilt", "standing on a 2 deg side slope", TiltedRoad(BETA), 0.0, 30.0, ("tire_fl.fz",), initial_speed=0.0
    )
    res = oh.simulate(veh, man, model="rt")
    n_tail = (len(res["tire_fl.fz"]) - 1) // 15  # the last 2 s of 30 s
    total, front, rear = _transfer(res, n_tail)
    hand_total, hand_f, hand_r, hand_phi, hand_moment = hand_transfer(veh, BETA)
    t_f, t_r = float(veh.geometry["track_f"]), float(veh.geometry["track_r"])
    # still at the end: the slope's lateral weight component is held by the tyres
    fy = sum(np.asarray(res[f"tire_{w}.fy"])[-1] for w in WHEELS)
    assert abs(fy) == pytest.approx(veh.total_mass * float(veh.geometry["g"]) * math.sin(BETA), rel=5e-3)
    assert total == pytest.approx(hand_total, rel=REL_TOL)
    assert front * t_f / 2 + rear * t_r / 2 == pytest.approx(hand_moment, rel=REL_TOL)
    phi = float(np.asarray(res["chassis.roll"])[-n_tail:].mean()) - BETA
    assert phi == pytest.approx(hand_phi, rel=REL_TOL)


def test_tilt_posts_rt_matches_multibody(veh):
    t_f, t_r = float(veh.geometry["track_f"]), float(veh.geometry["track_r"])
    man = Maneuver(
        "tilt-posts",
        "standing on posts tilting it by 2 deg",
        FlatRoad(),
        0.0,
        20.0,
        ("tire_fl.fz",),
        initial_speed=0.0,
        posts=TiltPosts(BETA, t_f, t_r),
    )
    rt = _transfer(oh.simulate(veh, man, model="rt"), 1)
    mb = _transfer(oh.simulate(veh, man, model="mb"), 1)
    hand_total = hand_transfer(veh, BETA)[0]
    assert rt[0] == pytest.approx(mb[0], rel=REL_TOL)
    assert rt[0] == pytest.approx(hand_total, rel=REL_TOL)
    assert mb[0] == pytest.approx(hand_total, rel=REL_TOL)
