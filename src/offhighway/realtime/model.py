"""The real-time functional model's equations (VDCAR15DOF class), compiled with numba.

Bodies (masses lumped by the study's relations, :func:`offhighway.equilibrium`):

* the **chassis**: the refined sprung mass ``m_s`` (sprung mass + axle housing +
  steering rod + the sprung particles of the links) rigidly joined with the rear
  hubs and rear wheels (the rear axle is unsuspended), 6 DOF;
* two **front unsprung masses** ``m_us_f`` (wheel + upright + the unsprung
  particles of the links), point masses at the wheel centres, each with one
  DOF: the wheel travel ``s`` along chassis z; its path (wheel-centre x/y
  displacement), the wheel's toe and camber, the damper length and the motion
  ratio come from the K&C tables as functions of ``(s, rack)``;
* four **wheel spins** with the wheels' spin inertias; drive torque split by
  ``vehicle.drive.front_torque_share``, brake torque by ``brake_front_share``;
* the **front struts**: the vehicle file's spring and damper laws along R1-R2 (from the K&C
  damper length and its rate) or, with ``[front_suspension.strut]``, the shared compiled
  hydro-pneumatic element (:func:`offhighway.suspension.hydropneumatic.strut_eval`) whose three
  states per side join the state vector (``layout.X_STRUT``) and whose levelling flow the
  stepper samples with the driver;
* an optional external vertical load on the chassis (a ballast set on and taken off);
* four tyres: MF 5.2 with first-order relaxation (the tyre package's compiled
  kernel), radial deflection from the shared wheel-on-road geometry
  (:mod:`offhighway.wheel.geometry`), the tyre package's load-deflection curve.

Equations: Lagrange's equations for the chassis pose and the two travels with
the unsprung masses as particles moving on their kinematic paths -- a
symmetric 8x8 mass matrix in ``(du/dt, dv/dt, dw/dt, dp/dt, dq/dt, dr/dt,
s1'', s2'')`` solved at every evaluation.  Neglected, and documented in
``docs/realtime.md``: the curvature of the wheel path (d^2 path/ds^2 s'^2), the
inertial terms of the rack's motion (the wheel centres' velocity and the damper's
velocity from it are kept), and the unsprung masses' own rotational inertia other than the spin.
Included: the gyroscopic moment -(W x H + I_w omega de/dt) of each spinning
wheel (H = I_w omega e; de/dt the front spin axes' turning with steer and
camber rates) on its carrier (427 N m of roll moment from W x H alone in a
0.84 m/s^2 steady turn at 15 km/h), and the work, through the upright's rotation with
travel (from the K&C tables: d toe/ds about z, d camber/ds about the wheel's
horizontal heading, and a rotation about the spin axis fixed by d caster/ds), of the
moment the wheel bearing passes to each front upright -- the tyre moment less the
spin-up part, i.e. with the reaction of the drive and brake torques, which act
between wheel and upright as in the multibody model: the side-view
anti-dive/anti-lift of a torque reaction, the front-view jacking of the lateral
force's moment.
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import NO_REFCOUNT, REFCOUNT, njit
from ..kinematics.interp import poly_block_at
from ..suspension.end_stops import end_stop_force_at
from ..suspension.hydropneumatic import N_OUT as N_STRUT_OUT, strut_eval
from ..wheel.loads import airborne, load_transfer_ratio
from ..wheel.torques import hold_torque, spin_torque
from ..wheel.tire_on_road import tire_on_grid_at
from .layout import (
    P_BRAKE_EPS,
    P_BRAKE_HOLD,
    P_BRAKE_SHARE,
    P_COMBINED,
    P_D0,
    P_DMP_N,
    P_DMP_OFF,
    P_DRIVE_SHARE,
    P_G,
    P_IC,
    P_IW,
    P_KC_DR,
    P_KC_DT,
    P_KC_NR,
    P_KC_NT,
    P_KC_OFF,
    P_KC_R0,
    P_KC_T0,
    P_MC,
    P_M_US,
    P_LOAD_PT,
    P_M_US_CPL,
    P_M_US_DYN,
    P_Q_LEVEL,
    P_REF,
    P_ROAD_NX,
    P_ROAD_LEVEL,
    P_ROAD_NY,
    P_ROAD_OFF,
    P_SEAT,
    P_SPR_N,
    P_SPR_OFF,
    P_STOP_OFF,
    P_STRUT_L0,
    P_STRUT_N,
    P_STRUT_OFF,
    P_STRUT_ON,
    P_TX,
    P_TY_N,
    P_TY_OFF,
    P_U_BRAKE,
    P_U_DRIVE,
    P_U_LOAD,
    P_U_POST,
    P_U_POSTV,
    P_U_RACK,
    P_U_RACK_RATE,
    P_US_H,
    P_US_P,
    P_VT_OFF,
    N_KC_Q,
    Q_CAMBER,
    Q_CASTER,
    Q_DLEN,
    Q_DRATE,
    Q_TOE,
    Q_WCDX,
    Q_WCDY,
    X_ALP,
    X_ANG,
    X_KAP,
    X_OMG,
    X_POS,
    X_S,
    X_SD,
    X_STRUT,
    X_VEL,
    X_W,
    n_states,
)
from .outputs import O_DRIVER, O_LIMITS, O_LOADS, O_STRUTS, O_SUSPENSIONS, O_TYRES, O_WHEELS


@njit(cache=True)
def rotation(roll, pitch, yaw):
    """Chassis-to-inertial rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll)."""
    R = np.empty((3, 3))
    rotation_into(R, math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return R


@njit(cache=True, inline="always")
def rotation_entries(cr, sr, cp, sp, cy, sy):
    """The entries ``R00, R01, R02, R10, ..., R22`` (row by row) of R = Rz(yaw) Ry(pitch)
    Rx(roll), chassis to inertial, from the cosines and sines of roll, pitch and yaw: scalars, the
    one definition the compiled model's rotations share."""
    return (
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )


@njit(cache=True)
def rotation_into(R, cr, sr, cp, sp, cy, sy):
    """:func:`rotation` into ``R`` (3 x 3) from the cosines and sines of roll, pitch and yaw."""
    R[0, 0], R[0, 1], R[0, 2], R[1, 0], R[1, 1], R[1, 2], R[2, 0], R[2, 1], R[2, 2] = rotation_entries(
        cr, sr, cp, sp, cy, sy
    )


@njit(cache=True, inline="always")
def _interp_extrap(p, off, n, x):
    """Piecewise-linear table at p[off:off+n] (x, increasing) and p[off+n:off+2n] (y), continued
    linearly; read in place (no array views)."""
    xo = off
    yo = off + n
    if x <= p[xo]:
        return p[yo] + (p[yo + 1] - p[yo]) / (p[xo + 1] - p[xo]) * (x - p[xo])
    if x >= p[xo + n - 1]:
        return p[yo + n - 1] + (p[yo + n - 1] - p[yo + n - 2]) / (p[xo + n - 1] - p[xo + n - 2]) * (x - p[xo + n - 1])
    # the cell xs[lo] <= x < xs[lo + 1]: the first node above x, less one (searchsorted "right")
    a = 0
    b = n
    while a < b:
        m = (a + b) // 2
        if p[xo + m] <= x:
            a = m + 1
        else:
            b = m
    lo = a - 1
    hi = lo + 1
    f = (x - p[xo + lo]) / (p[xo + hi] - p[xo + lo])
    return p[yo + lo] + f * (p[yo + hi] - p[yo + lo])


@njit(cache=True, inline="always")
def _solve8_mass(ws, o, b):
    """Solve A y = b for the model's symmetric positive definite 8 x 8 mass matrix A, stored row
    major at ``ws[o:o + 64]``, its right-hand side at ``ws[b:b + 8]``, by an in-place LDL^T
    factorisation (no square roots; only A's lower triangle is read, and overwritten; the solution
    replaces b).  Allocates nothing.

    A's leading 3 x 3 block (the translations, ``m I``) is diagonal: the factor's entries L[i, k]
    with i, k < 3, i != k, are zero (neither read nor written here) and every product with one of
    them is left out.  The operations that remain are the dense LDL^T's, in its order: called on
    its own it gives the same bits as the dense factorisation (``tests/realtime/dense_solve.py``,
    checked in ``tests/realtime/test_rhs_solve.py``); inlined in :func:`evaluate_into` the compiler
    may fuse them into FMAs differently, a last-bit difference."""
    n = 8
    for j in range(3):  # the diagonal block: D = A's diagonal there
        d = ws[o + 8 * j + j]
        for i in range(3, n):
            ws[o + 8 * i + j] = ws[o + 8 * i + j] / d
    for j in range(3, n):
        d = ws[o + 8 * j + j]
        for k in range(j):
            d -= ws[o + 8 * j + k] * ws[o + 8 * j + k] * ws[o + 8 * k + k]
        ws[o + 8 * j + j] = d
        for i in range(j + 1, n):
            s = ws[o + 8 * i + j]
            for k in range(j):
                s -= ws[o + 8 * i + k] * ws[o + 8 * j + k] * ws[o + 8 * k + k]
            ws[o + 8 * i + j] = s / d
    for i in range(3, n):  # L z = b (z = b in the diagonal block)
        s = ws[b + i]
        for k in range(i):
            s -= ws[o + 8 * i + k] * ws[b + k]
        ws[b + i] = s
    for i in range(n):  # D w = z
        ws[b + i] /= ws[o + 8 * i + i]
    for i in range(n - 1, -1, -1):  # L^T y = w
        s = ws[b + i]
        for k in range(i + 1 if i >= 3 else 3, n):
            s -= ws[o + 8 * k + i] * ws[b + k]
        ws[b + i] = s


#: :func:`evaluate_into`'s workspace ``ws``, flat (read and written in place, no views): per wheel
#: (WS_WK, 15 each) the centre d (3), the travel direction (3), the spin axis (3), the force F (3)
#: and moment M (3) in body axes; per front side (WS_FR, 9 each) the damper length, its rate per
#: travel, the steer angle, the damper velocity, the upright's rotation per travel (3), the
#: wheel-centre velocity from the rack (2); the tyre outputs (WS_TYO, 9 per wheel); the wheel
#: centres (WS_WCP, 3 each); the spin torques (WS_TNET); the K&C values (WS_KCV, 3 per quantity);
#: the 8x8 system (WS_M) and its right-hand side (WS_B, the accelerations after the solve); the
#: gyroscopic moments (WS_GYRO, 3 per wheel); the front spin axes' rates (WS_EDOT, 3 per side); the
#: carriers' spin rates (WS_CARRIER); per front side (WS_SWS) the strut force, the end stops' force
#: and the strut element's outputs; the rotation matrix (WS_R, row major)
N_STRUT_WS = 2 + N_STRUT_OUT
WS_WK, WS_FR, WS_TYO, WS_WCP, WS_TNET, WS_KCV = 0, 60, 78, 114, 126, 130
WS_M = WS_KCV + 3 * N_KC_Q
WS_B = WS_M + 64
WS_GYRO = WS_B + 8
WS_EDOT = WS_GYRO + 12
WS_CARRIER = WS_EDOT + 6
WS_SWS = WS_CARRIER + 4
WS_R = WS_SWS + 2 * N_STRUT_WS
N_WS = WS_R + 9


@njit(cache=True)
def evaluate(t, x, p, out, want_out, aux):
    """Right-hand side dx/dt of the model; fills ``out`` with the output channels when ``want_out``.
    Returns ``(dxdt, status)`` (see :func:`evaluate_into`, which this allocates for)."""
    dxdt = np.zeros(x.shape[0])
    ws = np.empty(N_WS)
    status = evaluate_into(t, x, p, out, want_out, aux, dxdt, ws)
    return dxdt, status


@njit(cache=True, **NO_REFCOUNT)
def evaluate_into(t, x, p, out, want_out, aux, dxdt, ws):
    """Right-hand side dx/dt of the model into ``dxdt`` (the length of ``x``, every entry written);
    ``ws`` is scratch (N_WS floats, layout ``WS_*``; whatever it holds on entry is overwritten before
    it is read); fills ``out`` with the output channels when ``want_out``.

    Sections, in order: the front corners from the K&C tables (wheel-centre paths, spin axes,
    damper, the upright's rotation per unit travel); the four tyres on the road grid
    (:func:`~offhighway.wheel.tire_on_road.tire_on_grid_at`, inlined, reading the tyre tables and
    the road in place) and the spin equations; Lagrange's equations of the chassis and the two
    unsprung particles (mass matrix, right-hand side, LDL^T solve); the kinematic equations; the
    outputs.  They stay in one compiled function, and the hot path reads ``p`` and ``ws`` by
    offset rather than through array views: each view costs a reference-count increment and
    decrement.

    ``aux[0:4]``, ``aux[4:8]`` receive the relaxation rates |Vx|/sigma of the
    longitudinal and lateral slip states (minus the diagonal of their Jacobian),
    used by the semi-implicit integrator.  The comfort-bench posts move
    the road under the wheels by ``P_U_POST`` at ``P_U_POSTV``: the tyre sees the
    wheel-centre velocity relative to the post.  Returns the status: 0 ok, 1 a wheel left the
    road grid.  Allocates nothing (the stepper passes the same buffers to every stage).
    """
    g = p[P_G]
    mc = p[P_MC]
    m_us = p[P_M_US]
    cr, sr = math.cos(x[X_ANG]), math.sin(x[X_ANG])
    cp, sp = math.cos(x[X_ANG + 1]), math.sin(x[X_ANG + 1])
    cy_, sy_ = math.cos(x[X_ANG + 2]), math.sin(x[X_ANG + 2])
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = rotation_entries(cr, sr, cp, sp, cy_, sy_)
    u, v, w = x[X_VEL], x[X_VEL + 1], x[X_VEL + 2]
    wx, wy, wz = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    rack = p[P_U_RACK]
    rack_rate = p[P_U_RACK_RATE]
    gbx, gby, gbz = -g * R20, -g * R21, -g * R22  # R^T (0, 0, -g)
    road_off = int(p[P_ROAD_OFF])
    nxr = int(p[P_ROAD_NX])
    nyr = int(p[P_ROAD_NY])
    road_mu = p[road_off + 6]
    layer_size = nxr * nyr  # the front layer, then the rear, each x-fastest
    status = 0
    ty_n = int(p[P_TY_N])
    ty_off = int(p[P_TY_OFF])
    vt_n = int(p[P_VT_OFF + 1] - p[P_VT_OFF]) // 2
    tq_drive = p[P_U_DRIVE]
    tq_brake = p[P_U_BRAKE]
    strut_on = p[P_STRUT_ON] != 0.0
    for i in range(4):
        k = WS_WK + 15 * i
        ws[k] = p[P_D0 + 3 * i]
        ws[k + 1] = p[P_D0 + 3 * i + 1]
        ws[k + 2] = p[P_D0 + 3 * i + 2]
        if i >= 2:  # rear: no travel; spin axis (0, 1, 0)
            ws[k + 3] = 0.0
            ws[k + 4] = 0.0
            ws[k + 5] = 0.0
            ws[k + 6] = 0.0
            ws[k + 7] = 1.0
            ws[k + 8] = 0.0
    # ---- front corners from the K&C tables
    nt = int(p[P_KC_NT])
    nr = int(p[P_KC_NR])
    for side in range(2):
        s = x[X_S + side]
        size = (nt - 1) * (nr - 1) * 16 * N_KC_Q
        off = int(p[P_KC_OFF]) + side * size
        poly_block_at(p, off, N_KC_Q, nt, nr, p[P_KC_T0], p[P_KC_DT], p[P_KC_R0], p[P_KC_DR], s, rack, ws, WS_KCV)
        toe = ws[WS_KCV + 3 * Q_TOE]
        cam = ws[WS_KCV + 3 * Q_CAMBER]
        ddx, dxs = ws[WS_KCV + 3 * Q_WCDX], ws[WS_KCV + 3 * Q_WCDX + 1]
        ddy, dys = ws[WS_KCV + 3 * Q_WCDY], ws[WS_KCV + 3 * Q_WCDY + 1]
        L = ws[WS_KCV + 3 * Q_DLEN]
        rate = ws[WS_KCV + 3 * Q_DRATE]
        k = WS_WK + 15 * side
        ws[k] += ddx
        ws[k + 1] += ddy
        ws[k + 2] += s
        ws[k + 3] = dxs
        ws[k + 4] = dys
        ws[k + 5] = 1.0
        # wheel yaw (steer, left +) and tilt about x from toe-in / camber-out (chassis axes)
        if side == 0:
            delta, tilt, sgn = -toe, -cam, -1.0
        else:
            delta, tilt, sgn = toe, cam, 1.0
        ct, st_ = math.cos(tilt), math.sin(tilt)
        cd, sd = math.cos(delta), math.sin(delta)
        e6 = -sd * ct
        e7 = cd * ct
        e8 = st_
        ws[k + 6] = e6
        ws[k + 7] = e7
        ws[k + 8] = e8
        # d/dt of the spin axis through steer and tilt rates (travel and rack) [1/s]
        sdot_ = x[X_SD + side]
        ddelta = sgn * (ws[WS_KCV + 3 * Q_TOE + 1] * sdot_ + ws[WS_KCV + 3 * Q_TOE + 2] * rack_rate)
        dtilt = sgn * (ws[WS_KCV + 3 * Q_CAMBER + 1] * sdot_ + ws[WS_KCV + 3 * Q_CAMBER + 2] * rack_rate)
        ke = WS_EDOT + 3 * side
        ws[ke] = -cd * ct * ddelta + sd * st_ * dtilt
        ws[ke + 1] = -sd * ct * ddelta - cd * st_ * dtilt
        ws[ke + 2] = ct * dtilt
        f = WS_FR + 9 * side
        ws[f] = L
        ws[f + 1] = rate
        ws[f + 2] = delta
        ws[f + 3] = rate * x[X_SD + side] + ws[WS_KCV + 3 * Q_DLEN + 2] * rack_rate  # damper velocity [m/s]
        # the upright's rotation per unit travel (chassis axes): the spin axis e = Rz(delta) Rx(tilt) y
        # turns with d delta/ds about z and d tilt/ds about the horizontal wheel heading
        # h = (cos delta, sin delta, 0) -- not about the chassis x axis once the wheel is steered --
        # plus a rotation lam about e itself, fixed by the caster rate (caster, top-rearward
        # positive, is the kingpin's side-view angle: d caster/ds ~ -omega_y)
        dtilt_s = sgn * ws[WS_KCV + 3 * Q_CAMBER + 1]
        lam = (-ws[WS_KCV + 3 * Q_CASTER + 1] - dtilt_s * sd) / (cd * ct)
        ws[f + 4] = dtilt_s * cd + lam * e6
        ws[f + 5] = dtilt_s * sd + lam * e7
        ws[f + 6] = sgn * ws[WS_KCV + 3 * Q_TOE + 1] + lam * e8
        # the wheel centre's velocity from the rack's motion (chassis x, y) [m/s]
        ws[f + 7] = ws[WS_KCV + 3 * Q_WCDX + 2] * rack_rate
        ws[f + 8] = ws[WS_KCV + 3 * Q_WCDY + 2] * rack_rate

    # ---- tyres on the road grid, spin equations
    for i in range(4):
        k = WS_WK + 15 * i
        dx_, dy_, dz_ = ws[k], ws[k + 1], ws[k + 2]
        sdot = x[X_SD + i] if i < 2 else 0.0
        # wheel-centre velocity, body axes: V + W x d + e s' (+ d path/d rack * rack' in front)
        vbx = u + wy * dz_ - wz * dy_ + ws[k + 3] * sdot
        vby = v + wz * dx_ - wx * dz_ + ws[k + 4] * sdot
        vbz = w + wx * dy_ - wy * dx_ + ws[k + 5] * sdot
        if i < 2:
            vbx += ws[WS_FR + 9 * i + 7]
            vby += ws[WS_FR + 9 * i + 8]
        cx = x[X_POS] + R00 * dx_ + R01 * dy_ + R02 * dz_
        cy = x[X_POS + 1] + R10 * dx_ + R11 * dy_ + R12 * dz_
        cz = x[X_POS + 2] + R20 * dx_ + R21 * dy_ + R22 * dz_
        vx = R00 * vbx + R01 * vby + R02 * vbz
        vy = R10 * vbx + R11 * vby + R12 * vbz
        vz = R20 * vbx + R21 * vby + R22 * vbz
        e0, e1, e2 = ws[k + 6], ws[k + 7], ws[k + 8]
        sx = R00 * e0 + R01 * e1 + R02 * e2
        sy = R10 * e0 + R11 * e1 + R12 * e2
        sz = R20 * e0 + R21 * e1 + R22 * e2
        omega = x[X_W + i]
        tp = p[ty_off + i * ty_n : ty_off + (i + 1) * ty_n]
        (fwx, fwy, fwz, mwx, mwy, mwz, dk, da, lk, la, fx, fy, fz, mx, my, mz, gamma, re, ok, kap_t, alp_t, limited) = (
            tire_on_grid_at(
                tp,
                p,
                int(p[P_VT_OFF + i]),
                vt_n,
                p,
                P_TX + 8 * i,
                p,
                road_off,
                p,
                road_off + 7 + (i // 2) * layer_size,
                1,
                nxr,
                p[P_ROAD_LEVEL + i // 2] != 0.0,
                p[P_U_POST + i],
                cx,
                cy,
                cz,
                vx,
                vy,
                vz - p[P_U_POSTV + i],
                sx,
                sy,
                sz,
                omega,
                x[X_KAP + i],
                x[X_ALP + i],
                road_mu,
                p[P_COMBINED],
            )
        )
        if ok == 0.0:
            status = 1
        dxdt[X_KAP + i] = dk
        dxdt[X_ALP + i] = da
        aux[i] = lk
        aux[4 + i] = la
        # to body axes
        ws[k + 9] = R00 * fwx + R10 * fwy + R20 * fwz
        ws[k + 10] = R01 * fwx + R11 * fwy + R21 * fwz
        ws[k + 11] = R02 * fwx + R12 * fwy + R22 * fwz
        ws[k + 12] = R00 * mwx + R10 * mwy + R20 * mwz
        ws[k + 13] = R01 * mwx + R11 * mwy + R21 * mwz
        ws[k + 14] = R02 * mwx + R12 * mwy + R22 * mwz
        # spin: tyre moment about the spin axis + drive - brake (brake: smooth sign, holds at rest).
        # omega is the wheel's absolute spin (the slip and I_w omega' = tau use it); the brake acts
        # between wheel and carrier, on the spin relative to the carrier: less the chassis'
        # rotation about the spin axis and, in front, the upright's rotation with travel
        carrier = wx * e0 + wy * e1 + wz * e2
        if i < 2:
            f = WS_FR + 9 * i
            carrier += sdot * (ws[f + 4] * e0 + ws[f + 5] * e1 + ws[f + 6] * e2)
        ws[WS_CARRIER + i] = carrier
        t_tyre = mwx * sx + mwy * sy + mwz * sz
        if p[P_BRAKE_HOLD] > 0.0:  # the static hold law (a stick brake up to its capacity)
            t_n = hold_torque(
                tq_drive,
                tq_brake,
                p[P_DRIVE_SHARE + i],
                p[P_BRAKE_SHARE + i],
                omega - carrier,
                t_tyre,
                p[P_BRAKE_HOLD] * p[P_IW + i],
            )
        else:
            t_n = spin_torque(
                tq_drive, tq_brake, p[P_DRIVE_SHARE + i], p[P_BRAKE_SHARE + i], omega - carrier, p[P_BRAKE_EPS]
            )
        tau = t_tyre + t_n
        ws[WS_TNET + i] = tau  # accelerates the spin: I_w omega' = tau
        dxdt[X_W + i] = tau / p[P_IW + i]
        if want_out:
            ko = WS_TYO + 9 * i
            ws[ko] = fx
            ws[ko + 1] = fy
            ws[ko + 2] = fz
            ws[ko + 3] = mx
            ws[ko + 4] = my
            ws[ko + 5] = mz
            ws[ko + 6] = kap_t  # the transient slips, from the carcass deflections
            ws[ko + 7] = alp_t
            ws[ko + 8] = gamma
            kw = WS_WCP + 3 * i
            ws[kw] = cx
            ws[kw + 1] = cy
            ws[kw + 2] = cz
            out[O_LIMITS + i] = limited  # the inputs the tyre's MF evaluation found out of range

    # ---- Lagrange's equations: M acc = b, acc = (du, dv, dw, dp, dq, dr, s1'', s2'');
    # M row major at WS_M, only its lower triangle is read by the solve
    mtot = mc + 2.0 * m_us
    for r in range(8):
        for c in range(r + 1):
            ws[WS_M + 8 * r + c] = 0.0
        ws[WS_B + r] = 0.0
    ws[WS_M] = mtot
    ws[WS_M + 9] = mtot
    ws[WS_M + 18] = mtot
    for i in range(3):
        for j in range(3):
            ws[WS_M + 8 * (3 + i) + 3 + j] = p[P_IC + 3 * i + j]
    wxv0 = wy * w - wz * v
    wxv1 = wz * u - wx * w
    wxv2 = wx * v - wy * u
    F0 = mtot * gbx
    F1 = mtot * gby
    F2 = mtot * gbz
    M0 = 0.0
    M1 = 0.0
    M2 = 0.0
    f_load = p[P_U_LOAD]
    if f_load != 0.0:
        # the external load: vertical (inertial z) at a chassis point, into body axes
        lx, ly, lz = f_load * R20, f_load * R21, f_load * R22
        r0, r1, r2 = p[P_LOAD_PT], p[P_LOAD_PT + 1], p[P_LOAD_PT + 2]
        F0 += lx
        F1 += ly
        F2 += lz
        M0 += r1 * lz - r2 * ly
        M1 += r2 * lx - r0 * lz
        M2 += r0 * ly - r1 * lx
    for i in range(4):
        k = WS_WK + 15 * i
        dx_, dy_, dz_ = ws[k], ws[k + 1], ws[k + 2]
        f0, f1, f2 = ws[k + 9], ws[k + 10], ws[k + 11]
        e0, e1, e2 = ws[k + 6], ws[k + 7], ws[k + 8]
        F0 += f0
        F1 += f1
        F2 += f2
        # gyroscopic moment of the spinning wheel: its spin momentum H = I_w omega e turns with the
        # chassis (W x H) and, in front, with the steer and camber rates (I_w omega de/dt); the
        # carrier supplies it and so receives its opposite
        hs = p[P_IW + i] * x[X_W + i]
        h0, h1, h2 = hs * e0, hs * e1, hs * e2
        g0 = wy * h2 - wz * h1
        g1 = wz * h0 - wx * h2
        g2 = wx * h1 - wy * h0
        if i < 2:
            ke = WS_EDOT + 3 * i
            g0 += hs * ws[ke]
            g1 += hs * ws[ke + 1]
            g2 += hs * ws[ke + 2]
        kg = WS_GYRO + 3 * i
        ws[kg] = g0
        ws[kg + 1] = g1
        ws[kg + 2] = g2
        # d x F + tyre moment about the centre, less the part that spins the wheel up
        # (I_w omega' about the spin axis; the driveline torque itself is internal)
        tn = ws[WS_TNET + i]
        M0 += dy_ * f2 - dz_ * f1 + ws[k + 12] - tn * e0 - g0
        M1 += dz_ * f0 - dx_ * f2 + ws[k + 13] - tn * e1 - g1
        M2 += dx_ * f1 - dy_ * f0 + ws[k + 14] - tn * e2 - g2
    for i in range(2):
        k = WS_WK + 15 * i
        d0, d1, d2 = ws[k], ws[k + 1], ws[k + 2]
        e0, e1, e2 = ws[k + 3], ws[k + 4], ws[k + 5]
        # [d]x
        D = ((0.0, -d2, d1), (d2, 0.0, -d0), (-d1, d0, 0.0))
        for r in range(3):
            for c in range(3):
                ws[WS_M + 8 * (3 + r) + c] += m_us * D[r][c]
                if c <= r:
                    ws[WS_M + 8 * (3 + r) + 3 + c] -= m_us * (D[r][0] * D[0][c] + D[r][1] * D[1][c] + D[r][2] * D[2][c])
        dxe0 = d1 * e2 - d2 * e1
        dxe1 = d2 * e0 - d0 * e2
        dxe2 = d0 * e1 - d1 * e0
        # the linkage's kinetic energy per corner: all of the static unsprung mass m_us at the wheel
        # centre moving with the chassis, the travel's own inertia m_dyn e.e s'^2 / 2 and the
        # coupling with the chassis, (V + W x d) . (m_cpl e) s' + W . h s' -- the linkage's
        # momentum and its angular momentum about the wheel centre per unit travel rate (a link
        # turning about its chassis pivot couples with m r, not m r^2): a particle of m_cpl on the
        # path, the rest (m_us - m_cpl) rigid with the chassis, and (m_dyn - m_cpl) e.e s'^2 / 2
        m_dyn = p[P_M_US_DYN + i]
        m_cpl = p[P_M_US_CPL + i]
        lh0, lh1, lh2 = p[P_US_H + 3 * i], p[P_US_H + 3 * i + 1], p[P_US_H + 3 * i + 2]
        row = WS_M + 8 * (6 + i)
        ws[row] = m_cpl * e0
        ws[row + 1] = m_cpl * e1
        ws[row + 2] = m_cpl * e2
        ws[row + 3] = m_cpl * dxe0 + lh0
        ws[row + 4] = m_cpl * dxe1 + lh1
        ws[row + 5] = m_cpl * dxe2 + lh2
        ws[row + 6 + i] = m_dyn * (e0 * e0 + e1 * e1 + e2 * e2)
        # gravity moment of the particle
        M0 += m_us * (d1 * gbz - d2 * gby)
        M1 += m_us * (d2 * gbx - d0 * gbz)
        M2 += m_us * (d0 * gby - d1 * gbx)
        # velocity terms of its acceleration: W x (W x d) + W x V for all of m_us, and the
        # Coriolis term 2 W x (e s') for the moving particle m_cpl only
        sdot = x[X_SD + i]
        a0 = wy * d2 - wz * d1
        a1 = wz * d0 - wx * d2
        a2 = wx * d1 - wy * d0
        cor0 = 2.0 * (wy * e2 - wz * e1) * sdot
        cor1 = 2.0 * (wz * e0 - wx * e2) * sdot
        cor2 = 2.0 * (wx * e1 - wy * e0) * sdot
        bi0 = wy * a2 - wz * a1 + cor0 + wxv0
        bi1 = wz * a0 - wx * a2 + cor1 + wxv1
        bi2 = wx * a1 - wy * a0 + cor2 + wxv2
        bc0 = m_us * bi0 - (m_us - m_cpl) * cor0
        bc1 = m_us * bi1 - (m_us - m_cpl) * cor1
        bc2 = m_us * bi2 - (m_us - m_cpl) * cor2
        ws[WS_B] -= bc0
        ws[WS_B + 1] -= bc1
        ws[WS_B + 2] -= bc2
        # ... and the angular momentum h s' turning with the chassis (h fixed in it: W x h s')
        ws[WS_B + 3] -= d1 * bc2 - d2 * bc1 + (wy * lh2 - wz * lh1) * sdot
        ws[WS_B + 4] -= d2 * bc0 - d0 * bc2 + (wz * lh0 - wx * lh2) * sdot
        ws[WS_B + 5] -= d0 * bc1 - d1 * bc0 + (wx * lh1 - wy * lh0) * sdot
        # strut: push-apart force (spring - damper, or the hydro-pneumatic element at its compression
        # from the design length and the compression rate) times d length / d travel
        f = WS_FR + 9 * i
        sw = WS_SWS + N_STRUT_WS * i
        if strut_on:
            so = int(p[P_STRUT_OFF])
            j0 = X_STRUT + 3 * i
            for j in range(3):  # the element writes the derivatives its kind has
                dxdt[j0 + j] = 0.0
            for j in range(2, N_STRUT_WS):
                ws[sw + j] = 0.0
            fs = strut_eval(
                p[so : so + int(p[P_STRUT_N])],
                p[P_STRUT_L0 + i] - ws[f],
                -ws[f + 3],
                x[j0 : j0 + 3],
                p[P_Q_LEVEL + i],
                dxdt[j0 : j0 + 3],
                ws[sw + 2 : sw + N_STRUT_WS],
            )
        else:
            fs = _interp_extrap(p, int(p[P_SPR_OFF]), int(p[P_SPR_N]), ws[f]) - _interp_extrap(
                p, int(p[P_DMP_OFF]), int(p[P_DMP_N]), ws[f + 3]
            )
        ws[sw] = fs
        # the bump / rebound stop, between the wheel and the chassis along the travel
        stop = end_stop_force_at(p, int(p[P_STOP_OFF]), x[X_S + i], x[X_SD + i])
        ws[sw + 1] = stop
        # the moment the wheel bearing passes to the upright -- the tyre moment less the part that
        # spins the wheel up, i.e. with the drive/brake torque's reaction (both act between wheel
        # and upright, as in the multibody model), and the gyroscopic reaction -- works through the
        # upright's rotation with travel
        tn = ws[WS_TNET + i]
        kg = WS_GYRO + 3 * i
        mu0 = ws[k + 12] - tn * ws[k + 6] - ws[kg]
        mu1 = ws[k + 13] - tn * ws[k + 7] - ws[kg + 1]
        mu2 = ws[k + 14] - tn * ws[k + 8] - ws[kg + 2]
        # gravity's work per unit travel is g . sum(m_b dP_b/ds), the linkage's momentum per unit
        # travel rate: each link carries its own weight on the travel (not the static lumping's)
        pu = P_US_P + 3 * i
        ws[WS_B + 6 + i] = (
            ws[k + 9] * e0
            + ws[k + 10] * e1
            + ws[k + 11] * e2
            + gbx * p[pu]
            + gby * p[pu + 1]
            + gbz * p[pu + 2]
            + fs * ws[f + 1]
            + stop
            - m_cpl * (bi0 * e0 + bi1 * e1 + bi2 * e2)
            + mu0 * ws[f + 4]
            + mu1 * ws[f + 5]
            + mu2 * ws[f + 6]
        )
    Icw0 = p[P_IC] * wx + p[P_IC + 1] * wy + p[P_IC + 2] * wz
    Icw1 = p[P_IC + 3] * wx + p[P_IC + 4] * wy + p[P_IC + 5] * wz
    Icw2 = p[P_IC + 6] * wx + p[P_IC + 7] * wy + p[P_IC + 8] * wz
    ws[WS_B] += F0 - mc * wxv0
    ws[WS_B + 1] += F1 - mc * wxv1
    ws[WS_B + 2] += F2 - mc * wxv2
    ws[WS_B + 3] += M0 - (wy * Icw2 - wz * Icw1)
    ws[WS_B + 4] += M1 - (wz * Icw0 - wx * Icw2)
    ws[WS_B + 5] += M2 - (wx * Icw1 - wy * Icw0)
    _solve8_mass(ws, WS_M, WS_B)  # the accelerations now at WS_B

    # ---- kinematic equations
    dxdt[X_POS] = R00 * u + R01 * v + R02 * w
    dxdt[X_POS + 1] = R10 * u + R11 * v + R12 * w
    dxdt[X_POS + 2] = R20 * u + R21 * v + R22 * w
    dxdt[X_ANG] = wx + (wy * sr + wz * cr) * (sp / cp)
    dxdt[X_ANG + 1] = wy * cr - wz * sr
    dxdt[X_ANG + 2] = (wy * sr + wz * cr) / cp
    for k in range(3):
        dxdt[X_VEL + k] = ws[WS_B + k]
        dxdt[X_OMG + k] = ws[WS_B + 3 + k]
    dxdt[X_S] = x[X_SD]
    dxdt[X_S + 1] = x[X_SD + 1]
    dxdt[X_SD] = ws[WS_B + 6]
    dxdt[X_SD + 1] = ws[WS_B + 7]

    if want_out:
        ws[WS_R] = R00
        ws[WS_R + 1] = R01
        ws[WS_R + 2] = R02
        ws[WS_R + 3] = R10
        ws[WS_R + 4] = R11
        ws[WS_R + 5] = R12
        ws[WS_R + 6] = R20
        ws[WS_R + 7] = R21
        ws[WS_R + 8] = R22
        _fill_outputs(x, p, ws, wxv0, wxv1, wxv2, out)
    return status


@njit(cache=True, **NO_REFCOUNT)
def _point_kinematics(ws, x, wxv0, wxv1, wxv2, r0, r1, r2):
    """Position (inertial), velocity and acceleration (body axes) of the chassis point ``r`` (body
    axes, from the CoG): ``X + R r``, ``V + W x r``, ``a_cog + W' x r + W x (W x r)`` -- scalars, no
    allocation (this runs at every output step); R and the accelerations from the workspace."""
    wx, wy, wz = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    dwx, dwy, dwz = ws[WS_B + 3], ws[WS_B + 4], ws[WS_B + 5]
    q = WS_R
    px = x[X_POS] + ws[q] * r0 + ws[q + 1] * r1 + ws[q + 2] * r2
    py = x[X_POS + 1] + ws[q + 3] * r0 + ws[q + 4] * r1 + ws[q + 5] * r2
    pz = x[X_POS + 2] + ws[q + 6] * r0 + ws[q + 7] * r1 + ws[q + 8] * r2
    c0, c1, c2 = wy * r2 - wz * r1, wz * r0 - wx * r2, wx * r1 - wy * r0  # W x r
    vx = x[X_VEL] + c0
    vy = x[X_VEL + 1] + c1
    vz = x[X_VEL + 2] + c2
    ox = ws[WS_B] + wxv0 + (dwy * r2 - dwz * r1) + (wy * c2 - wz * c1)
    oy = ws[WS_B + 1] + wxv1 + (dwz * r0 - dwx * r2) + (wz * c0 - wx * c2)
    oz = ws[WS_B + 2] + wxv2 + (dwx * r1 - dwy * r0) + (wx * c1 - wy * c0)
    return px, py, pz, vx, vy, vz, ox, oy, oz


@njit(cache=True, **NO_REFCOUNT)
def _fill_outputs(x, p, ws, wxv0, wxv1, wxv2, out):
    """The standard channels (order of :data:`.outputs.COLUMNS`) from the workspace of the
    evaluation that just ran; ``wheel_XX.omega`` is the spin relative to the carrier (the state is
    the absolute spin); without struts their columns hold the spring-damper force and zeros."""
    px, py, pz, vx, vy, vz, ax_, ay_, az_ = _point_kinematics(
        ws, x, wxv0, wxv1, wxv2, p[P_REF], p[P_REF + 1], p[P_REF + 2]
    )
    _sx, _sy, _sz, _svx, _svy, _svz, sax, say, saz = _point_kinematics(
        ws, x, wxv0, wxv1, wxv2, p[P_SEAT], p[P_SEAT + 1], p[P_SEAT + 2]
    )
    out[0], out[1], out[2] = px, py, pz
    out[3], out[4], out[5] = x[X_ANG], x[X_ANG + 1], x[X_ANG + 2]
    out[6], out[7], out[8] = vx, vy, vz
    out[9], out[10], out[11] = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    out[12], out[13], out[14] = ax_, ay_, az_
    out[15] = math.sqrt(vx * vx + vy * vy)
    out[16], out[17], out[18] = sax, say, saz
    k = O_WHEELS
    for i in range(4):
        for c in range(3):
            out[k] = ws[WS_WCP + 3 * i + c]
            k += 1
        out[k] = x[X_W + i] - ws[WS_CARRIER + i]
        k += 1
    k = O_SUSPENSIONS
    for side in range(2):
        f = WS_FR + 9 * side
        out[k] = x[X_S + side]
        out[k + 1] = ws[f]
        out[k + 2] = ws[f + 3]
        out[k + 3] = ws[f + 2]
        out[k + 4] = ws[WS_SWS + N_STRUT_WS * side + 1]
        k += 5
    k = O_TYRES
    for i in range(4):
        for c in range(9):
            out[k] = ws[WS_TYO + 9 * i + c]
            k += 1
    for i in range(4):
        out[O_LOADS + i] = airborne(ws[WS_TYO + 9 * i + 2])
    out[O_LOADS + 4] = load_transfer_ratio(ws[WS_TYO + 2], ws[WS_TYO + 9 + 2])
    out[O_LOADS + 5] = load_transfer_ratio(ws[WS_TYO + 18 + 2], ws[WS_TYO + 27 + 2])
    k = O_STRUTS
    for side in range(2):
        sw = WS_SWS + N_STRUT_WS * side
        out[k] = ws[sw]
        if p[P_STRUT_ON] != 0.0:
            out[k + 1] = ws[sw + 2]  # cylinder pressure, piston side
            out[k + 2] = x[X_STRUT + 3 * side]  # gas temperature, piston side
            out[k + 3] = x[X_STRUT + 3 * side + 2]  # oil added
        else:
            out[k + 1] = 0.0
            out[k + 2] = 0.0
            out[k + 3] = 0.0
        k += 4
    out[O_DRIVER] = p[P_U_RACK]
    out[O_DRIVER + 1] = p[P_U_DRIVE]
    out[O_DRIVER + 2] = p[P_U_BRAKE]


@njit(cache=True)
def rhs(t, x, p):
    """dx/dt (the integrators' interface)."""
    out = np.zeros(1)
    aux = np.zeros(8)
    dxdt, status = evaluate(t, x, p, out, False, aux)
    return dxdt


@njit(cache=True, **REFCOUNT)
def strut_compressions(x, p, out):
    """The front struts' compressions [m] from their design length (bump +) at the state ``x``
    (rack from ``p``) into ``out[0:2]``: what the levelling's height sensor measures."""
    nt = int(p[P_KC_NT])
    nr = int(p[P_KC_NR])
    size = (nt - 1) * (nr - 1) * 16 * N_KC_Q
    kcv = np.empty(3 * N_KC_Q)
    for side in range(2):
        poly_block_at(
            p,
            int(p[P_KC_OFF]) + side * size,
            N_KC_Q,
            nt,
            nr,
            p[P_KC_T0],
            p[P_KC_DT],
            p[P_KC_R0],
            p[P_KC_DR],
            x[X_S + side],
            p[P_U_RACK],
            kcv,
            0,
        )
        out[side] = p[P_STRUT_L0 + side] - kcv[3 * Q_DLEN]


def state_names(p) -> tuple[str, ...]:
    """The names of the states of the model packed in ``p`` (:data:`.layout.STATE_NAMES`)."""
    from .layout import STATE_NAMES

    return tuple(STATE_NAMES[: n_states(p)])


@njit(cache=True)
def position_rates(x):
    """d/dt of the position-like states (X, Y, Z, roll, pitch, yaw, s_fl, s_fr) from the velocities in ``x``."""
    out = np.empty(8)
    out[0], out[1], out[2], out[3], out[4], out[5], out[6], out[7] = position_rates_s(x)
    return out


@njit(cache=True, inline="always")
def position_rates_s(x):
    """:func:`position_rates` as 8 floats (no allocation: the semi-implicit step's form)."""
    roll, pitch = x[X_ANG], x[X_ANG + 1]
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(x[X_ANG + 2]), math.sin(x[X_ANG + 2])
    u, v, w = x[X_VEL], x[X_VEL + 1], x[X_VEL + 2]
    W0, W1, W2 = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = rotation_entries(cr, sr, cp, sp, cy, sy)  # R V:
    vin0 = R00 * u + R01 * v + R02 * w
    vin1 = R10 * u + R11 * v + R12 * w
    vin2 = R20 * u + R21 * v + R22 * w
    return (
        vin0,
        vin1,
        vin2,
        W0 + (W1 * sr + W2 * cr) * math.tan(pitch),
        W1 * cr - W2 * sr,
        (W1 * sr + W2 * cr) / cp,
        x[X_SD],
        x[X_SD + 1],
    )
