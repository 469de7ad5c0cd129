"""The real-time model's two front corners each on their own: the linkage's coupling with the
chassis (m r, not the m r^2 of the travel's inertia) by the momentum balance of a free-floating
tractor, against the parallelogram linkage's hand value; the levelling of an off-centre ballast,
each strut's oil following its own corner's load (the isothermal gas law at rest); the right
side's channels on a right-side bump as the mirror image of the left side's on a left-side one."""

import dataclasses

import numpy as np
import pytest

import offhighway as oh
from offhighway.kinematics.inertia import inertial_unsprung_mass
from offhighway.maneuvers.loads import LoadStep
from offhighway.maneuvers.standard import standard
from offhighway.realtime.layout import (
    P_BRAKE_HOLD,
    P_G,
    P_M_US,
    P_U_BRAKE,
    P_U_DRIVE,
    X_ANG,
    X_OMG,
    X_POS,
    X_S,
    X_SD,
    X_VEL,
    X_W,
)
from offhighway.realtime.model import evaluate
from offhighway.realtime.outputs import COLUMNS, N_OUT
from offhighway.realtime.run import RealtimeRun, level_pose, prepare

from ..kinematics.conftest import L_ARM, PARALLEL, make_vehicle


# ------------------------------------------------------------------ the linkage's coupling
def _free_floating(p, x):
    """``p`` without gravity and driveline torques, ``x`` lifted 1 m (every tyre off the road) and
    at rest: only the struts (internal forces) act, so the whole vehicle's momentum stays zero."""
    p = p.copy()
    p[P_G] = 0.0
    p[P_U_DRIVE] = p[P_U_BRAKE] = p[P_BRAKE_HOLD] = 0.0
    x = x.copy()
    for sl in (
        slice(X_ANG, X_ANG + 3),
        slice(X_VEL, X_VEL + 3),
        slice(X_OMG, X_OMG + 3),
        slice(X_SD, X_SD + 2),
        slice(X_W, X_W + 4),
    ):
        x[sl] = 0.0
    x[X_POS + 2] += 1.0
    return p, x


def _eval(p, x):
    out = np.zeros(N_OUT)
    dxdt, status = evaluate(0.0, x, p, out, True, np.zeros(8))
    assert status == 0
    return dxdt, dict(zip(COLUMNS, out))


def _centre(o, tag):
    return np.array([o[f"wheel_{tag}.center.{c}"] for c in "xyz"])


def _momentum_rates(p, x, mtot, coupling, moment=None, chassis_inertia=None, h=1e-6):
    """At rest, the rates of the model's linear momentum and of its angular momentum about the
    chassis CoG (chassis axes = inertial: level, at rest): mtot a + W' x S + sum m_cpl e s'' and
    I_c W' + sum m_us d x (a + W' x d) + (m_cpl d x e + h) s'', with d each wheel centre from the
    CoG, S = m_us sum d, e = d(wheel centre)/ds by central differences of the model's own K&C path."""
    dxdt, o = _eval(p, x)
    assert all(o[f"tire_{w}.fz"] == 0.0 for w in ("fl", "fr", "rl", "rr"))
    a, dW, sdd = dxdt[X_VEL : X_VEL + 3], dxdt[X_OMG : X_OMG + 3], dxdt[X_SD : X_SD + 2]
    m_us = p[P_M_US]
    P = mtot * a
    H = None if chassis_inertia is None else chassis_inertia @ dW
    for i, tag in enumerate(("fl", "fr")):
        d = _centre(o, tag) - x[X_POS : X_POS + 3]
        xp, xm = x.copy(), x.copy()
        xp[X_S + i] += h
        xm[X_S + i] -= h
        e = (_centre(_eval(p, xp)[1], tag) - _centre(_eval(p, xm)[1], tag)) / (2 * h)
        P = P + m_us * np.cross(dW, d) + coupling[i] * e * sdd[i]
        if moment is not None:
            H = H + m_us * np.cross(d, a + np.cross(dW, d)) + (coupling[i] * np.cross(d, e) + moment[i]) * sdd[i]
    return P, H, a, sdd


def test_linkage_coupling_conserves_the_free_tractors_momentum():
    """The tractor free-floating with its front corners deflected unequally (the springs push the
    wheels off the chassis): linear and angular momentum stay zero, with the coupling (the linkage's
    momentum m_cpl e s' and angular momentum h s' per unit travel rate) of
    :func:`~offhighway.kinematics.inertia.inertial_unsprung_mass` -- whose terms the parallelogram
    test checks by hand -- not the travel's own inertia."""
    veh = oh.load_vehicle()
    run = RealtimeRun(veh, standard("bump", veh, duration=0.2))
    p, x = _free_floating(run.p, run.x0)
    x[X_S], x[X_S + 1] = 0.02, -0.01
    us = [inertial_unsprung_mass(veh, side) for side in ("left", "right")]
    assert abs(us[0]["coupling"] - us[0]["mass"]) > 0.03 * us[0]["mass"]  # the two differ here
    P, H, a, sdd = _momentum_rates(
        p, x, veh.total_mass, [u["coupling"] for u in us], [u["moment"] for u in us], run.setup.chassis_inertia
    )
    scale = veh.total_mass * np.abs(a).max()  # N: the struts' push, seen by the chassis
    assert scale > 1e4 and np.all(np.abs(sdd) > 10.0)
    np.testing.assert_allclose(P, 0.0, atol=1e-9 * scale)
    # the angular momentum about the chassis CoG (its inertia from the lumping), N m
    np.testing.assert_allclose(H, 0.0, atol=1e-9 * scale)


def test_linkage_coupling_by_hand_on_the_parallelogram():
    """The parallelogram linkage (arms of L = 0.4 m turning about x; the wheel path e = (0, 0, 1)
    at design): the linkage's momentum per unit travel rate is m (y_cog - y_pivot) / L per arm --
    m r, where its travel inertia is m r^2 -- the strut and the wheel's full mass and half the tie
    rod's.  Free-floating, the model's linear momentum with that hand value stays zero."""
    veh = make_vehicle(PARALLEL, damper_mount="lower_wishbone")
    b = veh.bodies
    hand = sum(
        b[n].mass * (b[n].cog[1] - PARALLEL[pivot][1]) / L_ARM
        for n, pivot in (("wishbone_low", "E1"), ("wishbone_up", "C1"))
    )
    hand += b["strut_f"].mass + b["wheel_f"].mass + 0.5 * b["steer_link"].mass
    m_r2 = sum(
        b[n].mass * ((b[n].cog[1] - PARALLEL[pivot][1]) ** 2 + (b[n].cog[2] - PARALLEL[pivot][2]) ** 2) / L_ARM**2
        + b[n].inertia[0, 0] / L_ARM**2
        for n, pivot in (("wishbone_low", "E1"), ("wishbone_up", "C1"))
    )
    m_r2 += b["strut_f"].mass + b["wheel_f"].mass + 0.25 * b["steer_link"].mass
    assert hand - m_r2 > 5.0  # kg: what the coupling law tells apart
    setup = prepare(veh, standard("bump", veh, duration=0.2))
    p, x = _free_floating(setup.p, level_pose(setup, 0.0, 0.0, 0.0))
    P, _H, a, sdd = _momentum_rates(p, x, veh.total_mass, [hand, hand])
    scale = veh.total_mass * np.abs(a).max()
    assert scale > 1e3 and np.all(np.abs(sdd) > 1.0)
    np.testing.assert_allclose(P, 0.0, atol=1e-9 * scale)


# ------------------------------------------------------------------ per-side levelling
@pytest.fixture(scope="module")
def hydro():
    return oh.load_vehicle("hydro")


def _gas_law_oil(strut, x, force):
    """Hand value: the oil [m^3] a strut at rest at compression ``x`` [m] holds while pushing
    ``force`` [N], gases at the wall temperature: p_a = m_a R T_w / (V_a0 + A_a x), the piston side
    at p_p = (F + p_a A_a) / A_p, so its gas volume m_p R T_w / p_p = V_p0 - A_p x - oil."""
    A_p, A_a, Tw = strut.piston_area, strut.annulus_area, strut.wall_temperature
    mr_p = strut.precharge_pressure * strut.accumulator_volume / strut.precharge_temperature
    mr_a = strut.annulus_precharge_pressure * strut.annulus_accumulator_volume / strut.precharge_temperature
    p_p0 = (strut.static_force + strut.annulus_design_pressure * A_a) / A_p
    V_p0 = mr_p * Tw / p_p0
    V_a0 = mr_a * Tw / strut.annulus_design_pressure
    p_a = mr_a * Tw / (V_a0 + A_a * x)
    return V_p0 - A_p * x - mr_p * Tw / ((force + p_a * A_a) / A_p)


@pytest.mark.parametrize("y", [-0.9, 0.9], ids=["right", "left"])
def test_off_centre_ballast_each_strut_levels_its_own_corner(hydro, y):
    """800 kg set on 1.2 m ahead of the front axle and 0.9 m to one side: the near strut takes
    more of it and needs more oil.  Each side's controller fills its own strut, so both come back
    inside the dead band, each holding the oil that the isothermal gas law gives for its own
    force and compression -- the two oils differ by more than the dead band's volume, so one
    side's flow in both struts would leave the other outside the band."""
    strut = hydro.front_suspension.strut
    man = standard("load-step", hydro, duration=30.0, t_off=60.0)
    man = dataclasses.replace(man, load=LoadStep(800.0, (1.2, y, 0.7), 2.0, 60.0, 1.0, hydro.geometry["g"]))
    res = RealtimeRun(hydro, man).run()
    near, far = ("fr", "fl") if y < 0 else ("fl", "fr")
    band = strut.levelling_dead_band
    end = {}
    for tag in ("fl", "fr"):
        L = res.channels[f"susp_{tag}.damper_length"]
        x = L[0] - L
        oil = res.channels[f"strut_{tag}.oil_volume"]
        F = res.channels[f"strut_{tag}.force"]
        assert x.max() > 2 * band  # the ballast pushed it out of the band ...
        assert abs(x[-1]) < band  # ... and its own levelling brought it back
        assert oil[0] == pytest.approx(_gas_law_oil(strut, x[0], F[0]), abs=1e-9)
        # settled (the valve shut for ten thermal time constants): the gas law at the wall temperature
        assert oil[-1] == pytest.approx(_gas_law_oil(strut, x[-1], F[-1]), rel=2e-3)
        end[tag] = (oil[-1], F[-1])
    assert end[near][1] > end[far][1] + 2000.0  # N: the near corner carries more
    need = strut.levelled_oil(end[near][1]) - strut.levelled_oil(end[far][1])
    assert need > 1.2 * strut.piston_area * band  # more than the dead band's worth
    assert end[near][0] - end[far][0] == pytest.approx(need, abs=strut.piston_area * 2 * band)
    assert end[near][0] - end[far][0] > 0.2 * need


# ------------------------------------------------------------------ mirrored events
def test_right_side_channels_mirror_the_left_sides_on_the_mirrored_bump(hydro):
    """The hydro tractor is mirror-symmetric (its right hardpoints are the left's with y -> -y):
    over a bump under the right wheels, every right-side channel is the left-side channel of the
    bump under the left wheels, the lateral ones negated -- to rounding (1e-7 of each channel's
    range), so a right side reading the left's state, flow or kinematics shows."""
    runs = {
        side: RealtimeRun(hydro, standard("bump", hydro, side=side, duration=2.5, x_bump=2.0)).run()
        for side in ("left", "right")
    }
    L, R = runs["left"], runs["right"]
    assert np.ptp(L.channels["strut_fl.force"]) > 1.2 * np.ptp(L.channels["strut_fr.force"]) > 0  # one-sided
    pairs = [(a, b) for a, b in (("fl", "fr"), ("fr", "fl"), ("rl", "rr"), ("rr", "rl"))]
    checked = 0
    for a, b in pairs:
        for name in L.channels:
            if not name.split(".")[0].endswith("_" + a):
                continue
            other = name.replace("_" + a + ".", "_" + b + ".", 1)
            lateral = name.endswith((".fy", ".mx", ".mz", ".alpha", ".gamma", ".center.y", ".angle"))
            left, right = L.channels[name], (-1.0 if lateral else 1.0) * R.channels[other]
            # 1e-7 of the channel's range, and for a channel that stays put (an oil volume) 1e-8
            # of its value: the static solve's own tolerance
            tol = max(1e-7 * np.ptp(left), 1e-8 * np.abs(left).max(), 1e-19)
            np.testing.assert_allclose(right, left, rtol=0, atol=tol, err_msg=f"{other} vs {name}")
            checked += 1
    assert checked >= 4 * 10
    for name, sign in (("chassis.roll", -1.0), ("chassis.y", -1.0), ("chassis.z", 1.0), ("chassis.pitch", 1.0)):
        np.testing.assert_allclose(
            sign * R.channels[name], L.channels[name], rtol=0, atol=1e-7 * np.ptp(L.channels[name])
        )
