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

from .._numba import njit
from ..kinematics.interp import poly_block
from ..suspension.end_stops import end_stop_force
from ..suspension.hydropneumatic import N_OUT as N_STRUT_OUT, strut_eval
from ..wheel.loads import airborne, load_transfer_ratio
from ..wheel.torques import hold_torque, spin_torque
from ..wheel.tire_on_road import tire_on_grid
from .layout import (P_BRAKE_EPS, P_BRAKE_HOLD, P_BRAKE_SHARE, P_COMBINED, P_D0, P_DMP_N, P_DMP_OFF, P_DRIVE_SHARE, P_G,
                     P_IC, P_IW, P_KC_DR, P_KC_DT, P_KC_NR, P_KC_NT, P_KC_OFF, P_KC_R0, P_KC_T0, P_MC, P_M_US,
                     P_LOAD_PT, P_M_US_CPL, P_M_US_DYN, P_Q_LEVEL, P_REF, P_ROAD_NX, P_ROAD_NY, P_ROAD_OFF, P_SEAT,
                     P_SPR_N, P_SPR_OFF, P_STOP_OFF, P_STRUT_L0, P_STRUT_N, P_STRUT_OFF, P_STRUT_ON, P_TX, P_TY_N,
                     P_TY_OFF, P_U_BRAKE, P_U_DRIVE, P_U_LOAD, P_U_POST, P_U_POSTV, P_U_RACK, P_U_RACK_RATE, P_US_H,
                     P_US_P, P_VT_OFF, N_KC_Q,
                     Q_CAMBER, Q_CASTER, Q_DLEN, Q_DRATE, Q_TOE, Q_WCDX, Q_WCDY, X_ALP, X_ANG, X_KAP, X_OMG, X_POS,
                     X_S, X_SD, X_STRUT, X_VEL, X_W, n_states)
from .outputs import O_DRIVER, O_LIMITS, O_LOADS, O_STRUTS, O_SUSPENSIONS, O_TYRES, O_WHEELS



@njit(cache=True)
def rotation(roll, pitch, yaw):
    """Chassis-to-inertial rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll)."""
    R = np.empty((3, 3))
    rotation_into(R, math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                  math.sin(yaw))
    return R


@njit(cache=True)
def rotation_into(R, cr, sr, cp, sp, cy, sy):
    """:func:`rotation` into ``R`` (3 x 3) from the cosines and sines of roll, pitch and yaw."""
    R[0, 0] = cy * cp
    R[0, 1] = cy * sp * sr - sy * cr
    R[0, 2] = cy * sp * cr + sy * sr
    R[1, 0] = sy * cp
    R[1, 1] = sy * sp * sr + cy * cr
    R[1, 2] = sy * sp * cr - cy * sr
    R[2, 0] = -sp
    R[2, 1] = cp * sr
    R[2, 2] = cp * cr


@njit(cache=True)
def _mv(A, v):
    """A @ v for a 3x3 matrix (no BLAS call: this is the hot loop)."""
    return np.array([A[0, 0] * v[0] + A[0, 1] * v[1] + A[0, 2] * v[2],
                     A[1, 0] * v[0] + A[1, 1] * v[1] + A[1, 2] * v[2],
                     A[2, 0] * v[0] + A[2, 1] * v[1] + A[2, 2] * v[2]])


@njit(cache=True)
def _interp_extrap(p, off, n, x):
    """Piecewise-linear table at p[off:off+n] (x) and p[off+n:off+2n] (y), continued linearly."""
    xs = p[off:off + n]
    ys = p[off + n:off + 2 * n]
    if x <= xs[0]:
        return ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x - xs[0])
    if x >= xs[n - 1]:
        return ys[n - 1] + (ys[n - 1] - ys[n - 2]) / (xs[n - 1] - xs[n - 2]) * (x - xs[n - 1])
    lo = np.searchsorted(xs, x, side="right") - 1          # xs[lo] <= x < xs[lo + 1]
    hi = lo + 1
    f = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + f * (ys[hi] - ys[lo])


@njit(cache=True)
def _solve(A, b):
    """Solve A y = b for a symmetric positive definite A by an in-place LDL^T factorisation (no
    square roots; A's lower triangle and b are overwritten, b holds the solution).  The model's
    mass matrix is SPD."""
    n = b.shape[0]
    for j in range(n):
        d = A[j, j]
        for k in range(j):
            d -= A[j, k] * A[j, k] * A[k, k]
        A[j, j] = d
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k] * A[k, k]
            A[i, j] = s / d
    for i in range(n):                      # L z = b
        s = b[i]
        for k in range(i):
            s -= A[i, k] * b[k]
        b[i] = s
    for i in range(n):                      # D w = z
        b[i] /= A[i, i]
    for i in range(n - 1, -1, -1):          # L^T y = w
        s = b[i]
        for k in range(i + 1, n):
            s -= A[k, i] * b[k]
        b[i] = s
    return b


#: floats of :func:`evaluate_into`'s workspace ``ws``: per wheel d(3), e(3), es(3), F(3), M(3); per
#: front side L, rate, steer, damper velocity, upright rotation per travel (3), wheel-centre velocity
#: from the rack (2); tyre outputs; wheel centres; spin torques; K&C values; the 8x8 system; gyroscopic
#: moments; the front spin axes' rates; the carriers' spin rates; per front side the strut force,
#: the end stops' force and the strut element's outputs; the rotation matrix
N_STRUT_WS = 2 + N_STRUT_OUT
N_WS = 60 + 18 + 36 + 12 + 4 + 3 * N_KC_Q + 64 + 8 + 12 + 6 + 4 + 2 * N_STRUT_WS + 9


@njit(cache=True)
def evaluate(t, x, p, out, want_out, aux):
    """Right-hand side dx/dt of the model; fills ``out`` with the output channels when ``want_out``.
    Returns ``(dxdt, status)`` (see :func:`evaluate_into`, which this allocates for)."""
    dxdt = np.zeros(x.shape[0])
    ws = np.empty(N_WS)
    status = evaluate_into(t, x, p, out, want_out, aux, dxdt, ws)
    return dxdt, status


@njit(cache=True)
def evaluate_into(t, x, p, out, want_out, aux, dxdt, ws):
    """Right-hand side dx/dt of the model into ``dxdt`` (the length of ``x``); ``ws`` is scratch (N_WS floats,
    overwritten); fills ``out`` with the output channels when ``want_out``.

    Sections, in order: the front corners from the K&C tables (wheel-centre paths, spin axes,
    damper, the upright's rotation per unit travel); the four tyres on the road grid and the
    spin equations; Lagrange's equations of the chassis and the two unsprung particles (mass
    matrix, right-hand side, LDL^T solve); the kinematic equations; the outputs.  They stay in
    one compiled function: split into three (even inlined by numba) the step cost ~7 % more.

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
    for k in range(dxdt.shape[0]):
        dxdt[k] = 0.0
    for k in range(N_WS):                    # the layout below relies on zeros where it writes nothing
        ws[k] = 0.0
    cr, sr = math.cos(x[X_ANG]), math.sin(x[X_ANG])
    cp, sp = math.cos(x[X_ANG + 1]), math.sin(x[X_ANG + 1])
    R = ws[N_WS - 9:N_WS].reshape((3, 3))
    rotation_into(R, cr, sr, cp, sp, math.cos(x[X_ANG + 2]), math.sin(x[X_ANG + 2]))
    u, v, w = x[X_VEL], x[X_VEL + 1], x[X_VEL + 2]
    wx, wy, wz = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    rack = p[P_U_RACK]
    rack_rate = p[P_U_RACK_RATE]
    gbx, gby, gbz = -g * R[2, 0], -g * R[2, 1], -g * R[2, 2]     # R^T (0, 0, -g)
    road_off = int(p[P_ROAD_OFF])
    nxr = int(p[P_ROAD_NX])
    nyr = int(p[P_ROAD_NY])
    rhead = p[road_off:road_off + 7]
    rz_axles = p[road_off + 7:road_off + 7 + 2 * nxr * nyr].reshape((2, nxr, nyr))   # front, rear layers
    road_mu = rhead[6]
    status = 0
    ty_n = int(p[P_TY_N])
    ty_off = int(p[P_TY_OFF])
    vt_len = int(p[P_VT_OFF + 1] - p[P_VT_OFF])
    tq_drive = p[P_U_DRIVE]
    tq_brake = p[P_U_BRAKE]

    wk = ws[0:60].reshape((4, 15))
    fr = ws[60:78].reshape((2, 9))
    tyo = ws[78:114].reshape((4, 9))
    wcp = ws[114:126].reshape((4, 3))
    tnet = ws[126:130]
    o = 130 + 3 * N_KC_Q
    kcv = ws[130:o].reshape((N_KC_Q, 3))
    M = ws[o:o + 64].reshape((8, 8))
    b = ws[o + 64:o + 72]
    gyro = ws[o + 72:o + 84].reshape((4, 3))
    edot = ws[o + 84:o + 90].reshape((2, 3))          # front spin axes' rate relative to the chassis
    carrier_rate = ws[o + 90:o + 94]                  # the carriers' rotation rate about the spin axes
    sws = ws[o + 94:o + 94 + 2 * N_STRUT_WS].reshape((2, N_STRUT_WS))   # strut, stop force, element outputs
    strut_on = p[P_STRUT_ON] != 0.0
    for i in range(4):
        wk[i, 0] = p[P_D0 + 3 * i]
        wk[i, 1] = p[P_D0 + 3 * i + 1]
        wk[i, 2] = p[P_D0 + 3 * i + 2]
        wk[i, 7] = 1.0                       # spin axis (0, 1, 0) for the rear wheels
    # ---- front corners from the K&C tables
    nt = int(p[P_KC_NT])
    nr = int(p[P_KC_NR])
    for side in range(2):
        s = x[X_S + side]
        size = (nt - 1) * (nr - 1) * 16 * N_KC_Q
        off = int(p[P_KC_OFF]) + side * size
        poly_block(p[off:off + size], N_KC_Q, nt, nr, p[P_KC_T0], p[P_KC_DT], p[P_KC_R0], p[P_KC_DR], s, rack, kcv)
        toe = kcv[Q_TOE, 0]
        cam = kcv[Q_CAMBER, 0]
        ddx, dxs = kcv[Q_WCDX, 0], kcv[Q_WCDX, 1]
        ddy, dys = kcv[Q_WCDY, 0], kcv[Q_WCDY, 1]
        L = kcv[Q_DLEN, 0]
        rate = kcv[Q_DRATE, 0]
        wk[side, 0] += ddx
        wk[side, 1] += ddy
        wk[side, 2] += s
        wk[side, 3] = dxs
        wk[side, 4] = dys
        wk[side, 5] = 1.0
        # wheel yaw (steer, left +) and tilt about x from toe-in / camber-out (chassis axes)
        if side == 0:
            delta, tilt, sgn = -toe, -cam, -1.0
        else:
            delta, tilt, sgn = toe, cam, 1.0
        ct, st_ = math.cos(tilt), math.sin(tilt)
        cd, sd = math.cos(delta), math.sin(delta)
        wk[side, 6] = -sd * ct
        wk[side, 7] = cd * ct
        wk[side, 8] = st_
        # d/dt of the spin axis through steer and tilt rates (travel and rack) [1/s]
        sdot_ = x[X_SD + side]
        ddelta = sgn * (kcv[Q_TOE, 1] * sdot_ + kcv[Q_TOE, 2] * rack_rate)
        dtilt = sgn * (kcv[Q_CAMBER, 1] * sdot_ + kcv[Q_CAMBER, 2] * rack_rate)
        edot[side, 0] = -cd * ct * ddelta + sd * st_ * dtilt
        edot[side, 1] = -sd * ct * ddelta - cd * st_ * dtilt
        edot[side, 2] = ct * dtilt
        fr[side, 0] = L
        fr[side, 1] = rate
        fr[side, 2] = delta
        fr[side, 3] = rate * x[X_SD + side] + kcv[Q_DLEN, 2] * rack_rate     # damper velocity [m/s]
        # the upright's rotation per unit travel (chassis axes): the spin axis e = Rz(delta) Rx(tilt) y
        # turns with d delta/ds about z and d tilt/ds about the horizontal wheel heading
        # h = (cos delta, sin delta, 0) -- not about the chassis x axis once the wheel is steered --
        # plus a rotation lam about e itself, fixed by the caster rate (caster, top-rearward
        # positive, is the kingpin's side-view angle: d caster/ds ~ -omega_y)
        dtilt_s = sgn * kcv[Q_CAMBER, 1]
        lam = (-kcv[Q_CASTER, 1] - dtilt_s * sd) / (cd * ct)
        fr[side, 4] = dtilt_s * cd + lam * wk[side, 6]
        fr[side, 5] = dtilt_s * sd + lam * wk[side, 7]
        fr[side, 6] = sgn * kcv[Q_TOE, 1] + lam * wk[side, 8]
        # the wheel centre's velocity from the rack's motion (chassis x, y) [m/s]
        fr[side, 7] = kcv[Q_WCDX, 2] * rack_rate
        fr[side, 8] = kcv[Q_WCDY, 2] * rack_rate

    # ---- tyres on the road grid, spin equations
    for i in range(4):
        dx_, dy_, dz_ = wk[i, 0], wk[i, 1], wk[i, 2]
        sdot = x[X_SD + i] if i < 2 else 0.0
        # wheel-centre velocity, body axes: V + W x d + e s' (+ d path/d rack * rack' in front)
        vbx = u + wy * dz_ - wz * dy_ + wk[i, 3] * sdot
        vby = v + wz * dx_ - wx * dz_ + wk[i, 4] * sdot
        vbz = w + wx * dy_ - wy * dx_ + wk[i, 5] * sdot
        if i < 2:
            vbx += fr[i, 7]
            vby += fr[i, 8]
        cx = x[X_POS] + R[0, 0] * dx_ + R[0, 1] * dy_ + R[0, 2] * dz_
        cy = x[X_POS + 1] + R[1, 0] * dx_ + R[1, 1] * dy_ + R[1, 2] * dz_
        cz = x[X_POS + 2] + R[2, 0] * dx_ + R[2, 1] * dy_ + R[2, 2] * dz_
        vx = R[0, 0] * vbx + R[0, 1] * vby + R[0, 2] * vbz
        vy = R[1, 0] * vbx + R[1, 1] * vby + R[1, 2] * vbz
        vz = R[2, 0] * vbx + R[2, 1] * vby + R[2, 2] * vbz
        e0, e1, e2 = wk[i, 6], wk[i, 7], wk[i, 8]
        sx = R[0, 0] * e0 + R[0, 1] * e1 + R[0, 2] * e2
        sy = R[1, 0] * e0 + R[1, 1] * e1 + R[1, 2] * e2
        sz = R[2, 0] * e0 + R[2, 1] * e1 + R[2, 2] * e2
        omega = x[X_W + i]
        tp = p[ty_off + i * ty_n:ty_off + (i + 1) * ty_n]
        vo = int(p[P_VT_OFF + i])
        vt = p[vo:vo + vt_len]
        extra = p[P_TX + 8 * i:P_TX + 8 * i + 8]
        (fwx, fwy, fwz, mwx, mwy, mwz, dk, da, lk, la, fx, fy, fz, mx, my, mz, gamma, re,
         ok, kap_t, alp_t, limited) = tire_on_grid(tp, vt, extra, rhead, rz_axles[i // 2], p[P_U_POST + i], cx, cy, cz, vx, vy,
                            vz - p[P_U_POSTV + i], sx, sy, sz, omega, x[X_KAP + i], x[X_ALP + i], road_mu,
                            p[P_COMBINED])
        if ok == 0.0:
            status = 1
        dxdt[X_KAP + i] = dk
        dxdt[X_ALP + i] = da
        aux[i] = lk
        aux[4 + i] = la
        # to body axes
        wk[i, 9] = R[0, 0] * fwx + R[1, 0] * fwy + R[2, 0] * fwz
        wk[i, 10] = R[0, 1] * fwx + R[1, 1] * fwy + R[2, 1] * fwz
        wk[i, 11] = R[0, 2] * fwx + R[1, 2] * fwy + R[2, 2] * fwz
        wk[i, 12] = R[0, 0] * mwx + R[1, 0] * mwy + R[2, 0] * mwz
        wk[i, 13] = R[0, 1] * mwx + R[1, 1] * mwy + R[2, 1] * mwz
        wk[i, 14] = R[0, 2] * mwx + R[1, 2] * mwy + R[2, 2] * mwz
        # spin: tyre moment about the spin axis + drive - brake (brake: smooth sign, holds at rest).
        # omega is the wheel's absolute spin (the slip and I_w omega' = tau use it); the brake acts
        # between wheel and carrier, on the spin relative to the carrier: less the chassis'
        # rotation about the spin axis and, in front, the upright's rotation with travel
        carrier = wx * wk[i, 6] + wy * wk[i, 7] + wz * wk[i, 8]
        if i < 2:
            carrier += sdot * (fr[i, 4] * wk[i, 6] + fr[i, 5] * wk[i, 7] + fr[i, 6] * wk[i, 8])
        carrier_rate[i] = carrier
        t_tyre = mwx * sx + mwy * sy + mwz * sz
        if p[P_BRAKE_HOLD] > 0.0:        # the static hold law (a stick brake up to its capacity)
            t_n = hold_torque(tq_drive, tq_brake, p[P_DRIVE_SHARE + i], p[P_BRAKE_SHARE + i], omega - carrier,
                              t_tyre, p[P_BRAKE_HOLD] * p[P_IW + i])
        else:
            t_n = spin_torque(tq_drive, tq_brake, p[P_DRIVE_SHARE + i], p[P_BRAKE_SHARE + i], omega - carrier,
                              p[P_BRAKE_EPS])
        tau = t_tyre + t_n
        tnet[i] = tau                        # accelerates the spin: I_w omega' = tau
        dxdt[X_W + i] = tau / p[P_IW + i]
        if want_out:
            tyo[i, 0] = fx
            tyo[i, 1] = fy
            tyo[i, 2] = fz
            tyo[i, 3] = mx
            tyo[i, 4] = my
            tyo[i, 5] = mz
            tyo[i, 6] = kap_t                # the transient slips, from the carcass deflections
            tyo[i, 7] = alp_t
            tyo[i, 8] = gamma
            wcp[i, 0] = cx
            wcp[i, 1] = cy
            wcp[i, 2] = cz
            out[O_LIMITS + i] = limited      # the inputs the tyre's MF evaluation found out of range

    # ---- Lagrange's equations: M acc = b, acc = (du, dv, dw, dp, dq, dr, s1'', s2'')
    mtot = mc + 2.0 * m_us
    M[0, 0] = mtot
    M[1, 1] = mtot
    M[2, 2] = mtot
    for i in range(3):
        for j in range(3):
            M[3 + i, 3 + j] = p[P_IC + 3 * i + j]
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
        lx, ly, lz = f_load * R[2, 0], f_load * R[2, 1], f_load * R[2, 2]
        r0, r1, r2 = p[P_LOAD_PT], p[P_LOAD_PT + 1], p[P_LOAD_PT + 2]
        F0 += lx
        F1 += ly
        F2 += lz
        M0 += r1 * lz - r2 * ly
        M1 += r2 * lx - r0 * lz
        M2 += r0 * ly - r1 * lx
    for i in range(4):
        dx_, dy_, dz_ = wk[i, 0], wk[i, 1], wk[i, 2]
        f0, f1, f2 = wk[i, 9], wk[i, 10], wk[i, 11]
        F0 += f0
        F1 += f1
        F2 += f2
        # gyroscopic moment of the spinning wheel: its spin momentum H = I_w omega e turns with the
        # chassis (W x H) and, in front, with the steer and camber rates (I_w omega de/dt); the
        # carrier supplies it and so receives its opposite
        hs = p[P_IW + i] * x[X_W + i]
        h0, h1, h2 = hs * wk[i, 6], hs * wk[i, 7], hs * wk[i, 8]
        gyro[i, 0] = wy * h2 - wz * h1
        gyro[i, 1] = wz * h0 - wx * h2
        gyro[i, 2] = wx * h1 - wy * h0
        if i < 2:
            gyro[i, 0] += hs * edot[i, 0]
            gyro[i, 1] += hs * edot[i, 1]
            gyro[i, 2] += hs * edot[i, 2]
        # d x F + tyre moment about the centre, less the part that spins the wheel up
        # (I_w omega' about the spin axis; the driveline torque itself is internal)
        M0 += dy_ * f2 - dz_ * f1 + wk[i, 12] - tnet[i] * wk[i, 6] - gyro[i, 0]
        M1 += dz_ * f0 - dx_ * f2 + wk[i, 13] - tnet[i] * wk[i, 7] - gyro[i, 1]
        M2 += dx_ * f1 - dy_ * f0 + wk[i, 14] - tnet[i] * wk[i, 8] - gyro[i, 2]
    for i in range(2):
        d0, d1, d2 = wk[i, 0], wk[i, 1], wk[i, 2]
        e0, e1, e2 = wk[i, 3], wk[i, 4], wk[i, 5]
        # [d]x
        D = ((0.0, -d2, d1), (d2, 0.0, -d0), (-d1, d0, 0.0))
        for r in range(3):
            for c in range(3):
                M[r, 3 + c] -= m_us * D[r][c]
                M[3 + r, c] += m_us * D[r][c]
                M[3 + r, 3 + c] -= m_us * (D[r][0] * D[0][c] + D[r][1] * D[1][c] + D[r][2] * D[2][c])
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
        M[0, 6 + i] = M[6 + i, 0] = m_cpl * e0
        M[1, 6 + i] = M[6 + i, 1] = m_cpl * e1
        M[2, 6 + i] = M[6 + i, 2] = m_cpl * e2
        M[3, 6 + i] = M[6 + i, 3] = m_cpl * dxe0 + lh0
        M[4, 6 + i] = M[6 + i, 4] = m_cpl * dxe1 + lh1
        M[5, 6 + i] = M[6 + i, 5] = m_cpl * dxe2 + lh2
        M[6 + i, 6 + i] = m_dyn * (e0 * e0 + e1 * e1 + e2 * e2)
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
        b[0] -= bc0
        b[1] -= bc1
        b[2] -= bc2
        # ... and the angular momentum h s' turning with the chassis (h fixed in it: W x h s')
        b[3] -= d1 * bc2 - d2 * bc1 + (wy * lh2 - wz * lh1) * sdot
        b[4] -= d2 * bc0 - d0 * bc2 + (wz * lh0 - wx * lh2) * sdot
        b[5] -= d0 * bc1 - d1 * bc0 + (wx * lh1 - wy * lh0) * sdot
        # strut: push-apart force (spring - damper, or the hydro-pneumatic element at its compression
        # from the design length and the compression rate) times d length / d travel
        if strut_on:
            so = int(p[P_STRUT_OFF])
            j0 = X_STRUT + 3 * i
            fs = strut_eval(p[so:so + int(p[P_STRUT_N])], p[P_STRUT_L0 + i] - fr[i, 0], -fr[i, 3], x[j0:j0 + 3],
                            p[P_Q_LEVEL + i], dxdt[j0:j0 + 3], sws[i, 2:])
        else:
            fs = (_interp_extrap(p, int(p[P_SPR_OFF]), int(p[P_SPR_N]), fr[i, 0])
                  - _interp_extrap(p, int(p[P_DMP_OFF]), int(p[P_DMP_N]), fr[i, 3]))
        sws[i, 0] = fs
        # the bump / rebound stop, between the wheel and the chassis along the travel
        stop = end_stop_force(p[int(p[P_STOP_OFF]):int(p[P_STOP_OFF]) + 5], x[X_S + i], x[X_SD + i])
        sws[i, 1] = stop
        # the moment the wheel bearing passes to the upright -- the tyre moment less the part that
        # spins the wheel up, i.e. with the drive/brake torque's reaction (both act between wheel
        # and upright, as in the multibody model), and the gyroscopic reaction -- works through the
        # upright's rotation with travel
        mu0 = wk[i, 12] - tnet[i] * wk[i, 6] - gyro[i, 0]
        mu1 = wk[i, 13] - tnet[i] * wk[i, 7] - gyro[i, 1]
        mu2 = wk[i, 14] - tnet[i] * wk[i, 8] - gyro[i, 2]
        # gravity's work per unit travel is g . sum(m_b dP_b/ds), the linkage's momentum per unit
        # travel rate: each link carries its own weight on the travel (not the static lumping's)
        pu = P_US_P + 3 * i
        b[6 + i] = (wk[i, 9] * e0 + wk[i, 10] * e1 + wk[i, 11] * e2 + gbx * p[pu] + gby * p[pu + 1] + gbz * p[pu + 2]
                    + fs * fr[i, 1] + stop - m_cpl * (bi0 * e0 + bi1 * e1 + bi2 * e2)
                    + mu0 * fr[i, 4] + mu1 * fr[i, 5] + mu2 * fr[i, 6])
    Icw0 = p[P_IC] * wx + p[P_IC + 1] * wy + p[P_IC + 2] * wz
    Icw1 = p[P_IC + 3] * wx + p[P_IC + 4] * wy + p[P_IC + 5] * wz
    Icw2 = p[P_IC + 6] * wx + p[P_IC + 7] * wy + p[P_IC + 8] * wz
    b[0] += F0 - mc * wxv0
    b[1] += F1 - mc * wxv1
    b[2] += F2 - mc * wxv2
    b[3] += M0 - (wy * Icw2 - wz * Icw1)
    b[4] += M1 - (wz * Icw0 - wx * Icw2)
    b[5] += M2 - (wx * Icw1 - wy * Icw0)
    acc = _solve(M, b)

    # ---- kinematic equations
    dxdt[X_POS] = R[0, 0] * u + R[0, 1] * v + R[0, 2] * w
    dxdt[X_POS + 1] = R[1, 0] * u + R[1, 1] * v + R[1, 2] * w
    dxdt[X_POS + 2] = R[2, 0] * u + R[2, 1] * v + R[2, 2] * w
    dxdt[X_ANG] = wx + (wy * sr + wz * cr) * (sp / cp)
    dxdt[X_ANG + 1] = wy * cr - wz * sr
    dxdt[X_ANG + 2] = (wy * sr + wz * cr) / cp
    for k in range(3):
        dxdt[X_VEL + k] = acc[k]
        dxdt[X_OMG + k] = acc[3 + k]
    dxdt[X_S] = x[X_SD]
    dxdt[X_S + 1] = x[X_SD + 1]
    dxdt[X_SD] = acc[6]
    dxdt[X_SD + 1] = acc[7]

    if want_out:
        _fill_outputs(x, p, acc, (wxv0, wxv1, wxv2), R, wcp, fr, tyo, carrier_rate, sws, out)
    return status


@njit(cache=True)
def _point_kinematics(R, x, acc, wxv, r):
    """Position (inertial), velocity and acceleration (body axes) of the chassis point ``r`` (body
    axes, from the CoG): ``X + R r``, ``V + W x r``, ``a_cog + W' x r + W x (W x r)`` -- scalars, no
    allocation (this runs at every output step)."""
    wx, wy, wz = x[X_OMG], x[X_OMG + 1], x[X_OMG + 2]
    dwx, dwy, dwz = acc[3], acc[4], acc[5]
    r0, r1, r2 = r[0], r[1], r[2]
    px = x[X_POS] + R[0, 0] * r0 + R[0, 1] * r1 + R[0, 2] * r2
    py = x[X_POS + 1] + R[1, 0] * r0 + R[1, 1] * r1 + R[1, 2] * r2
    pz = x[X_POS + 2] + R[2, 0] * r0 + R[2, 1] * r1 + R[2, 2] * r2
    c0, c1, c2 = wy * r2 - wz * r1, wz * r0 - wx * r2, wx * r1 - wy * r0          # W x r
    vx = x[X_VEL] + c0
    vy = x[X_VEL + 1] + c1
    vz = x[X_VEL + 2] + c2
    ox = acc[0] + wxv[0] + (dwy * r2 - dwz * r1) + (wy * c2 - wz * c1)
    oy = acc[1] + wxv[1] + (dwz * r0 - dwx * r2) + (wz * c0 - wx * c2)
    oz = acc[2] + wxv[2] + (dwx * r1 - dwy * r0) + (wx * c1 - wy * c0)
    return px, py, pz, vx, vy, vz, ox, oy, oz


@njit(cache=True)
def _fill_outputs(x, p, acc, wxv, R, wcp, fr, tyo, carrier_rate, sws, out):
    """The standard channels (order of :data:`.outputs.COLUMNS`); ``wheel_XX.omega`` is the spin
    relative to the carrier (the state is the absolute spin); without struts their columns hold
    the spring-damper force and zeros."""
    px, py, pz, vx, vy, vz, ax_, ay_, az_ = _point_kinematics(R, x, acc, wxv, p[P_REF:P_REF + 3])
    _sx, _sy, _sz, _svx, _svy, _svz, sax, say, saz = _point_kinematics(R, x, acc, wxv, p[P_SEAT:P_SEAT + 3])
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
            out[k] = wcp[i, c]
            k += 1
        out[k] = x[X_W + i] - carrier_rate[i]
        k += 1
    k = O_SUSPENSIONS
    for side in range(2):
        out[k] = x[X_S + side]
        out[k + 1] = fr[side, 0]
        out[k + 2] = fr[side, 3]
        out[k + 3] = fr[side, 2]
        out[k + 4] = sws[side, 1]
        k += 5
    k = O_TYRES
    for i in range(4):
        for c in range(9):
            out[k] = tyo[i, c]
            k += 1
    for i in range(4):
        out[O_LOADS + i] = airborne(tyo[i, 2])
    out[O_LOADS + 4] = load_transfer_ratio(tyo[0, 2], tyo[1, 2])
    out[O_LOADS + 5] = load_transfer_ratio(tyo[2, 2], tyo[3, 2])
    k = O_STRUTS
    for side in range(2):
        out[k] = sws[side, 0]
        if p[P_STRUT_ON] != 0.0:
            out[k + 1] = sws[side, 2]                    # cylinder pressure, piston side
            out[k + 2] = x[X_STRUT + 3 * side]           # gas temperature, piston side
            out[k + 3] = x[X_STRUT + 3 * side + 2]       # oil added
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


@njit(cache=True)
def strut_compressions(x, p, out):
    """The front struts' compressions [m] from their design length (bump +) at the state ``x``
    (rack from ``p``) into ``out[0:2]``: what the levelling's height sensor measures."""
    nt = int(p[P_KC_NT])
    nr = int(p[P_KC_NR])
    size = (nt - 1) * (nr - 1) * 16 * N_KC_Q
    kcv = np.empty((N_KC_Q, 3))
    for side in range(2):
        off = int(p[P_KC_OFF]) + side * size
        poly_block(p[off:off + size], N_KC_Q, nt, nr, p[P_KC_T0], p[P_KC_DT], p[P_KC_R0], p[P_KC_DR], x[X_S + side],
                   p[P_U_RACK], kcv)
        out[side] = p[P_STRUT_L0 + side] - kcv[Q_DLEN, 0]


def state_names(p) -> tuple[str, ...]:
    """The names of the states of the model packed in ``p`` (:data:`.layout.STATE_NAMES`)."""
    from .layout import STATE_NAMES
    return tuple(STATE_NAMES[:n_states(p)])


@njit(cache=True)
def position_rates(x):
    """d/dt of the position-like states (X, Y, Z, roll, pitch, yaw, s_fl, s_fr) from the velocities in ``x``."""
    R = rotation(x[X_ANG], x[X_ANG + 1], x[X_ANG + 2])
    V = x[X_VEL:X_VEL + 3]
    W = x[X_OMG:X_OMG + 3]
    roll, pitch = x[X_ANG], x[X_ANG + 1]
    cr, sr = math.cos(roll), math.sin(roll)
    out = np.empty(8)
    vin = _mv(R, V)
    out[0], out[1], out[2] = vin[0], vin[1], vin[2]
    out[3] = W[0] + (W[1] * sr + W[2] * cr) * math.tan(pitch)
    out[4] = W[1] * cr - W[2] * sr
    out[5] = (W[1] * sr + W[2] * cr) / math.cos(pitch)
    out[6] = x[X_SD]
    out[7] = x[X_SD + 1]
    return out
