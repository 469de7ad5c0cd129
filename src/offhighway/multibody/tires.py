"""Tyre forces on the multibody model's wheels, through the shared compiled tyre chain.

:func:`tires_eval` is the one per-residual computation of the four tyres: from the Exudyn
ODE2 coordinates and velocities (Euler-parameter nodes at the bodies' CoGs) it forms each
wheel's centre position and velocity, spin axis and spin rate, and calls
:func:`offhighway.wheel.tire_on_road.tire_on_grid` -- the very function the real-time model calls --
on the same sampled road grid.  No tyre physics lives here.

Transient slips (MF 5.2 first-order relaxation, ``sigma dkappa'/dt + |Vx| kappa' = -Vsx``,
``sigma dalpha'/dt + |Vx| alpha' = Vcy``) are integrated **inside the implicit step**: at
every Newton residual the end-of-step slip states are the exact solution of the linear
relaxation ODE over the step for a decay rate ``lambda = |Vx|/sigma`` frozen at the mean of
its start- and end-of-step values and an input ``u = -Vsx/sigma`` (resp. ``Vcy/sigma``)
varying linearly from its start-of-step value to its value at the current Newton iterate
(the ramp-invariant exponential integrator)::

    x1 = exp(-z) x0 + w0 u0 + w1 u1,   z = lambda h,
    w0 = h (1 - (1 + z) e^-z) / z^2,   w1 = h (z - 1 + e^-z) / z^2

It is exact for constant ``lambda`` and slip velocities linear in time, second-order accurate
otherwise, L-stable (no step limit at any speed, including standstill where the states
integrate the slip velocity: the tyre is a spring), and it is implicit in the mechanics
(the MF forces use the end-of-step slips of the current iterate).  The states are committed
once per step (:meth:`VehicleSimulation.commit`) at the converged state.  A wheel without
load (airborne) has its transient slips decay to zero inside ``tire_on_grid`` (the rule the
real-time model shares): the unloaded carcass carries no deflection -- the relaxation ODE
alone, with the relaxation length at its floor, would carry the flying wheel's ``V_cy/|V_x|``
into the landing (on the rough ISO 5008 track at 5 km/h, where the unsuspended rear axle hops,
that steered the tractor off the track).

Frames and signs: inertial ISO 8855; every wheel's spin axis points to the vehicle's left;
spin rate = absolute angular velocity . spin axis (forward rolling +).  A moving post
(comfort bench) lifts the road under a wheel by ``post`` [m] at ``vpost`` [m/s]: the tyre sees
the wheel-centre velocity relative to the post surface (``vz - vpost``), so its vertical
damping acts on the deflection rate.

An independent pure-Python reference chain for the tests and ``bench/bench_multibody.py`` is in
``tests/multibody/reference_chain.py``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._numba import njit
from ..road.grid import grid_height_normal_s
from ..tire import mf_eval
from ..tire.kernel import relaxation_lengths
from ..wheel.geometry import radial_contact_s
from ..wheel.tire_on_road import (
    R_ALPHA,
    R_DALPHA,
    R_DKAPPA,
    R_F_X,
    R_GAMMA,
    R_KAPPA,
    R_LIMITED,
    R_OK,
    R_R_EFF,
    R_RATE_ALPHA,
    R_RATE_KAPPA,
    R_WFX,
    R_WFZ,
    pack_tire,
    tire_on_grid,
)
from .euler_parameters import angular_velocity, g_matrix, rotation_entries

#: per-wheel output columns of :func:`tires_eval`
OUT_NAMES = (
    "f_x",
    "f_y",
    "f_z",
    "m_x",
    "m_y",
    "m_z",  # 0-5 tyre wrench on the centre, inertial
    "s_x",
    "s_y",
    "s_z",
    "omega",
    "omega_rel",  # 6-10 spin axis, abs / relative spin rate
    "fx",
    "fy",
    "fz",
    "mx",
    "my",
    "mz",  # 11-16 W-axis forces and moments
    "kappa",
    "alpha",
    "u_kappa",
    "u_alpha",
    "rate_kappa",
    "rate_alpha",  # 17-22 slip states
    "gamma",
    "r_eff",
    "ok",
    "c_x",
    "c_y",
    "c_z",  # 23-28
    "sigma_kappa",
    "sigma_alpha",
    "w1_kappa",
    "w1_alpha",  # 29-32 Jacobian helpers
    "k_kappa",
    "k_alpha",  # 33-34 tangent slip stiffnesses
    "defl_x",
    "defl_y",  # 35-36 carcass deflections (the states) [m]
    "limited",  # 37 bitmask of the MF inputs out of range
    "n_x",
    "n_y",
    "n_z",
)  # 38-40 road normal under the centre
N_OUT = len(OUT_NAMES)
COL = {n: i for i, n in enumerate(OUT_NAMES)}

#: the columns the compiled kernels write, by name (integer constants: numba folds them)
C_ALPHA = COL["alpha"]
C_C_X = COL["c_x"]
C_DEFL_X = COL["defl_x"]
C_DEFL_Y = COL["defl_y"]
C_C_Y = COL["c_y"]
C_C_Z = COL["c_z"]
C_F_X = COL["f_x"]
C_F_Y = COL["f_y"]
C_F_Z = COL["f_z"]
C_GAMMA = COL["gamma"]
C_KAPPA = COL["kappa"]
C_K_ALPHA = COL["k_alpha"]
C_K_KAPPA = COL["k_kappa"]
C_LIMITED = COL["limited"]
C_M_X = COL["m_x"]
C_M_Y = COL["m_y"]
C_M_Z = COL["m_z"]
C_OK = COL["ok"]
C_OMEGA = COL["omega"]
C_OMEGA_REL = COL["omega_rel"]
C_RATE_ALPHA = COL["rate_alpha"]
C_RATE_KAPPA = COL["rate_kappa"]
C_R_EFF = COL["r_eff"]
C_SIGMA_ALPHA = COL["sigma_alpha"]
C_SIGMA_KAPPA = COL["sigma_kappa"]
C_S_X = COL["s_x"]
C_S_Y = COL["s_y"]
C_S_Z = COL["s_z"]
C_U_ALPHA = COL["u_alpha"]
C_U_KAPPA = COL["u_kappa"]
C_W1_ALPHA = COL["w1_alpha"]
C_W1_KAPPA = COL["w1_kappa"]
C_WFX = COL["fx"]
C_WFY = COL["fy"]
C_WFZ = COL["fz"]
C_WMX = COL["mx"]
C_WMY = COL["my"]
C_WMZ = COL["mz"]
C_N_X = COL["n_x"]

MODE_DYNAMIC, MODE_VERTICAL, MODE_HELD = 0, 1, 2


@njit(cache=True)
def ramp_weights(z, h):
    """(exp(-z), w0, w1) of the ramp-invariant exponential step, z = lambda h >= 0 (series for small z)."""
    if z < 1e-4:
        return 1.0 - z + 0.5 * z * z, h * (0.5 - z / 3.0), h * (0.5 - z / 6.0)
    ez = math.exp(-z)
    return ez, h * (1.0 - (1.0 + z) * ez) / (z * z), h * (z - 1.0 + ez) / (z * z)


@njit(cache=True)
def wheel_state(q, qt, iw, ic, loc, ax0):
    """Centre (3), centre velocity (3), spin axis (3), absolute spin rate, spin rate relative to the
    carrier, of the wheel whose node coordinates start at ``iw`` (carrier node at ``ic``);
    ``loc``: centre - CoG, ``ax0``: spin axis, both in the body's design (= reference) axes."""
    R = rotation_entries(q, iw + 3)
    rx = R[0] * loc[0] + R[1] * loc[1] + R[2] * loc[2]
    ry = R[3] * loc[0] + R[4] * loc[1] + R[5] * loc[2]
    rz = R[6] * loc[0] + R[7] * loc[1] + R[8] * loc[2]
    sx = R[0] * ax0[0] + R[1] * ax0[1] + R[2] * ax0[2]
    sy = R[3] * ax0[0] + R[4] * ax0[1] + R[5] * ax0[2]
    sz = R[6] * ax0[0] + R[7] * ax0[1] + R[8] * ax0[2]
    wx, wy, wz = angular_velocity(q, qt, iw + 3)
    cwx, cwy, cwz = angular_velocity(q, qt, ic + 3)
    cx, cy, cz = q[iw] + rx, q[iw + 1] + ry, q[iw + 2] + rz
    vx = qt[iw] + wy * rz - wz * ry
    vy = qt[iw + 1] + wz * rx - wx * rz
    vz = qt[iw + 2] + wx * ry - wy * rx
    om = wx * sx + wy * sy + wz * sz
    om_rel = (wx - cwx) * sx + (wy - cwy) * sy + (wz - cwz) * sz
    return cx, cy, cz, vx, vy, vz, sx, sy, sz, om, om_rel


@njit(cache=True)
def tires_eval(q, qt, widx, cidx, loc, ax0, tp, vt, extra, rhead, rz, post, vpost, st0, h, mode, combined, stiff, out):
    """The four tyres at the coordinates ``q`` (total, reference included) and velocities ``qt``.

    ``widx``/``cidx``: first ODE2 index of each wheel's / carrier's node; ``loc``, ``ax0`` (4, 3);
    ``tp``, ``vt``, ``extra``: packed tyres (rows, :func:`offhighway.wheel.tire_on_road.pack_tire`);
    ``rhead``, ``rz``: the road grid and its (front, rear) height layers; ``post``, ``vpost`` (4,):
    post lift [m] and its rate [m/s];
    ``st0`` (4, 6): start-of-step (carcass deflections u, v [m], their inputs -Vsx, Vcy [m/s] and
    decay rates |Vx|/sigma [1/s]);
    ``h`` step [s]; ``mode`` :data:`MODE_DYNAMIC` (relaxation over the step, MF forces),
    :data:`MODE_VERTICAL` (vertical force only: static solve, conservative tyre) or
    :data:`MODE_HELD` (the held static solve: ``qt`` is the pose change ``q - q_anchor`` from the
    touch-down pose, taken as velocities over unit time; each tyre's carcass deflections are its
    slip displacements ``u = -Vsx``, ``v = Vcy`` for that change with the wheel locked to its carrier
    (its spin replaced by the carrier's about the spin axis), and the MF forces come from them at
    zero velocity; column ``omega_rel`` is then the wheel's rotation angle relative to its carrier
    [rad], ``st0`` is not read);
    ``stiff``: also fill the tangent slip stiffnesses (columns k_kappa, k_alpha).
    Fills ``out`` (4, :data:`N_OUT`); returns the number of wheels outside the road grid.
    """
    off = 0
    mu = rhead[6]
    for i in range(4):
        cx, cy, cz, vx, vy, vz, sx, sy, sz, om, om_rel = wheel_state(q, qt, widx[i], cidx[i], loc[i], ax0[i])
        vzr = vz - vpost[i]
        o = out[i]
        o[C_S_X], o[C_S_Y], o[C_S_Z], o[C_OMEGA], o[C_OMEGA_REL] = sx, sy, sz, om, om_rel
        o[C_C_X], o[C_C_Y], o[C_C_Z] = cx, cy, cz
        hh, nx, ny, nz, ok = grid_height_normal_s(rhead, rz[i // 2], cx, cy)
        o[C_N_X], o[C_N_X + 1], o[C_N_X + 2] = nx, ny, nz
        if mode == MODE_VERTICAL:
            r = tire_on_grid(
                tp[i],
                vt[i],
                extra[i],
                rhead,
                rz[i // 2],
                post[i],
                cx,
                cy,
                cz,
                vx,
                vy,
                vzr,
                sx,
                sy,
                sz,
                om,
                0.0,
                0.0,
                mu,
                combined,
            )
            fz = r[R_WFZ]
            rho, dx_, dy_, dz_ = radial_contact_s(cx, cy, cz, sx, sy, sz, cx, cy, hh + post[i], nx, ny, nz)
            f0, f1, f2 = fz * nx, fz * ny, fz * nz
            px, py, pz = rho * dx_, rho * dy_, rho * dz_
            o[C_F_X], o[C_F_Y], o[C_F_Z] = f0, f1, f2
            o[C_M_X], o[C_M_Y], o[C_M_Z] = py * f2 - pz * f1, pz * f0 - px * f2, px * f1 - py * f0
            o[C_WFX], o[C_WFY], o[C_WFZ], o[C_WMX], o[C_WMY], o[C_WMZ] = 0.0, 0.0, fz, 0.0, 0.0, 0.0
            o[C_KAPPA], o[C_ALPHA], o[C_DEFL_X], o[C_DEFL_Y] = 0.0, 0.0, 0.0, 0.0
            o[C_LIMITED] = 0.0
            o[C_U_KAPPA], o[C_U_ALPHA] = r[R_DKAPPA], r[R_DALPHA]
            o[C_RATE_KAPPA], o[C_RATE_ALPHA] = r[R_RATE_KAPPA], r[R_RATE_ALPHA]
            o[C_GAMMA], o[C_R_EFF], o[C_OK] = r[R_GAMMA], r[R_R_EFF], r[R_OK]
            sk, sa = relaxation_lengths(tp[i], fz, r[R_GAMMA])
            o[C_SIGMA_KAPPA], o[C_SIGMA_ALPHA] = sk, sa
            o[C_W1_KAPPA], o[C_W1_ALPHA], o[C_K_KAPPA], o[C_K_ALPHA] = 0.0, 0.0, 0.0, 0.0
            if r[R_OK] == 0.0:
                off += 1
            continue
        if mode == MODE_HELD:
            # pass 1: slip displacements of the pose change, the wheel turning with its carrier
            r = tire_on_grid(
                tp[i],
                vt[i],
                extra[i],
                rhead,
                rz[i // 2],
                post[i],
                cx,
                cy,
                cz,
                vx,
                vy,
                vzr,
                sx,
                sy,
                sz,
                om - om_rel,
                0.0,
                0.0,
                mu,
                combined,
            )
            kap, alp = r[R_DKAPPA], r[R_DALPHA]
            # pass 2: the MF forces of those deflections at rest
            r = tire_on_grid(
                tp[i],
                vt[i],
                extra[i],
                rhead,
                rz[i // 2],
                post[i],
                cx,
                cy,
                cz,
                0.0,
                0.0,
                0.0,
                sx,
                sy,
                sz,
                0.0,
                kap,
                alp,
                mu,
                combined,
            )
            uk = ua = lk = la = 0.0
            w1k = w1a = 1.0  # the deflection is the displacement itself
        else:
            k0, a0 = st0[i, 0], st0[i, 1]
            # pass 1: the slip-state derivatives at the start-of-step states -> inputs and rates now
            r = tire_on_grid(
                tp[i],
                vt[i],
                extra[i],
                rhead,
                rz[i // 2],
                post[i],
                cx,
                cy,
                cz,
                vx,
                vy,
                vzr,
                sx,
                sy,
                sz,
                om,
                k0,
                a0,
                mu,
                combined,
            )
            lk, la = r[R_RATE_KAPPA], r[R_RATE_ALPHA]
            uk = r[R_DKAPPA] + lk * k0
            ua = r[R_DALPHA] + la * a0
            ek, w0k, w1k = ramp_weights(0.5 * (lk + st0[i, 4]) * h, h)
            ea, w0a, w1a = ramp_weights(0.5 * (la + st0[i, 5]) * h, h)
            kap = ek * k0 + w0k * st0[i, 2] + w1k * uk
            alp = ea * a0 + w0a * st0[i, 3] + w1a * ua
            # pass 2: the MF forces from the end-of-step transient slips
            r = tire_on_grid(
                tp[i],
                vt[i],
                extra[i],
                rhead,
                rz[i // 2],
                post[i],
                cx,
                cy,
                cz,
                vx,
                vy,
                vzr,
                sx,
                sy,
                sz,
                om,
                kap,
                alp,
                mu,
                combined,
            )
        for c in range(6):
            o[C_F_X + c] = r[R_F_X + c]
        for c in range(6):
            o[C_WFX + c] = r[R_WFX + c]
        fz = r[R_WFZ]
        o[C_DEFL_X], o[C_DEFL_Y], o[C_U_KAPPA], o[C_U_ALPHA], o[C_RATE_KAPPA], o[C_RATE_ALPHA] = (
            kap,
            alp,
            uk,
            ua,
            lk,
            la,
        )
        o[C_KAPPA], o[C_ALPHA] = r[R_KAPPA], r[R_ALPHA]  # the transient slips, from the deflections
        o[C_GAMMA], o[C_R_EFF], o[C_OK] = r[R_GAMMA], r[R_R_EFF], r[R_OK]
        o[C_LIMITED] = r[R_LIMITED]
        sk, sa = relaxation_lengths(tp[i], fz, r[R_GAMMA])
        o[C_SIGMA_KAPPA], o[C_SIGMA_ALPHA], o[C_W1_KAPPA], o[C_W1_ALPHA] = sk, sa, w1k, w1a
        if stiff:
            dk, da = 1e-4, 1e-4
            vref = max(abs(vx), 1.0)
            kt, at = r[R_KAPPA], r[R_ALPHA]
            fxp, _a, _b, _c, _d = mf_eval(tp[i], fz, kt + dk, at, r[R_GAMMA], vref, mu, combined)
            fxm, _a, _b, _c, _d = mf_eval(tp[i], fz, kt - dk, at, r[R_GAMMA], vref, mu, combined)
            _a, fyp, _b, _c, _d = mf_eval(tp[i], fz, kt, at + da, r[R_GAMMA], vref, mu, combined)
            _a, fym, _b, _c, _d = mf_eval(tp[i], fz, kt, at - da, r[R_GAMMA], vref, mu, combined)
            o[C_K_KAPPA] = (fxp - fxm) / (2 * dk)
            o[C_K_ALPHA] = (fyp - fym) / (2 * da)
        if r[R_OK] == 0.0:
            off += 1
    return off


@njit(cache=True)
def _add_ep_block(trip, n, ia, ib, qa, qb, Dab):
    """Triplets of B_a^T Dab B_b for the Euler-parameter velocities of nodes a, b (omega = 2 G e_t);
    ``Dab`` (3, 3) acts on (omega_a, omega_b).  Returns the new count."""
    Ga = g_matrix(qa, ia + 3)
    Gb = g_matrix(qb, ib + 3)
    for a in range(4):
        for b in range(4):
            s = 0.0
            for k in range(3):
                for m in range(3):
                    s += 2.0 * Ga[k, a] * Dab[k, m] * 2.0 * Gb[m, b]
            trip[n, 0] = ia + 3 + a
            trip[n, 1] = ib + 3 + b
            trip[n, 2] = s
            n += 1
    return n


@njit(cache=True)
def _add_normal_stiffness(trip, n, iw, o, c):
    """Triplets of ``c n n^T`` on the wheel centre (node at ``iw``), n the road normal under it
    (one entry on z on a level road).  Returns the new count."""
    nx, ny, nz = o[C_N_X], o[C_N_X + 1], o[C_N_X + 2]
    if nx == 0.0 and ny == 0.0:
        trip[n, 0] = iw + 2
        trip[n, 1] = iw + 2
        trip[n, 2] = c
        return n + 1
    nv = (nx, ny, nz)
    for a in range(3):
        for b in range(3):
            trip[n, 0] = iw + a
            trip[n, 1] = iw + b
            trip[n, 2] = c * nv[a] * nv[b]
            n += 1
    return n


@njit(cache=True)
def jacobian_triplets(q, widx, cidx, out, cz, brake_c, fODE2, fODE2_t, damping):
    """Tyre and brake terms of Newton's matrix as (row, col, value) triplets (RHS convention:
    derivative of the applied forces).  Per wheel: vertical stiffness ``-cz n n^T`` on the centre
    (n the road normal; ``-cz`` on z on a level road);
    with ``damping``: the slip damping of the relaxation step, ``-(K_kappa w1/sigma_kappa) w_x w_x^T
    - (|K_alpha| w1/sigma_alpha) y_w y_w^T`` on (v, omega), w_x = (x_w, -R_e s), and the brake's
    ``-c (omega_w - omega_c) s s^T`` between wheel and carrier (``brake_c`` [N m s/rad] per wheel).
    Convergence aid only: the residual is exact."""
    trip = np.zeros((4 * (9 + 7 * 7 + 4 * 16), 3))
    n = 0
    for i in range(4):
        iw = widx[i]
        o = out[i]
        n = _add_normal_stiffness(trip, n, iw, o, -cz[i] * fODE2)
        if not damping:
            continue
        sx, sy, sz = o[C_S_X], o[C_S_Y], o[C_S_Z]
        # W axes on a level road (convergence aid): x_w = s x z, y_w = z x x_w
        xwx, xwy = sy, -sx
        xn = math.sqrt(xwx * xwx + xwy * xwy)
        xwx /= xn
        xwy /= xn
        ywx, ywy = -xwy, xwx
        re = o[C_R_EFF]
        ck = max(o[C_K_KAPPA], 0.0) * o[C_W1_KAPPA] / o[C_SIGMA_KAPPA] if o[C_WFZ] > 0.0 else 0.0
        ca = abs(o[C_K_ALPHA]) * o[C_W1_ALPHA] / o[C_SIGMA_ALPHA] if o[C_WFZ] > 0.0 else 0.0
        wv = np.array([xwx, xwy, 0.0, -re * sx, -re * sy, -re * sz])
        yv = np.array([ywx, ywy, 0.0, 0.0, 0.0, 0.0])
        D = np.zeros((6, 6))
        for a in range(6):
            for b in range(6):
                D[a, b] = -(ck * wv[a] * wv[b] + ca * yv[a] * yv[b]) * fODE2_t
        # map (v, omega) -> (p_t, e_t): v direct, omega = 2 G e_t
        B = np.zeros((6, 7))
        B[0, 0] = B[1, 1] = B[2, 2] = 1.0
        G = g_matrix(q, iw + 3)
        for k in range(3):
            for m in range(4):
                B[3 + k, 3 + m] = 2.0 * G[k, m]
        for a in range(7):
            for b in range(7):
                s = 0.0
                for k in range(6):
                    if B[k, a] == 0.0:
                        continue
                    for m in range(6):
                        s += B[k, a] * D[k, m] * B[m, b]
                trip[n, 0] = iw + a
                trip[n, 1] = iw + b
                trip[n, 2] = s
                n += 1
        c = brake_c[i] * fODE2_t
        if c > 0.0:
            ic = cidx[i]
            S = np.empty((3, 3))
            for k in range(3):
                for m in range(3):
                    S[k, m] = -c * o[6 + k] * o[6 + m]
            n = _add_ep_block(trip, n, iw, iw, q, q, S)
            n = _add_ep_block(trip, n, ic, ic, q, q, S)
            n = _add_ep_block(trip, n, iw, ic, q, q, -S)
            n = _add_ep_block(trip, n, ic, iw, q, q, -S)
    return trip[:n]


@dataclass
class TireSet:
    """The four tyres of a vehicle on one road grid, packed for :func:`tires_eval`, with the
    transient-slip states of the step start (``st0``)."""

    tp: np.ndarray
    vt: np.ndarray
    extra: np.ndarray
    rhead: np.ndarray
    rz: np.ndarray  # (2, nx, ny): the heights the front and rear tyres see
    cz: np.ndarray  # vertical stiffness per wheel [N/m] (Jacobian)
    combined: float
    tires: tuple

    @classmethod
    def build(
        cls, tires_and_sides, grid, *, combined=True, x_shift=0.0, y_shift=0.0, vertical_damping=True, layers=None
    ):
        """``tires_and_sides``: four (Tire, side) pairs in the order fl, fr, rl, rr; ``grid``: a
        :class:`~offhighway.road.grid.RoadGrid` in the road's frame, seen from a model
        frame whose origin is at (``x_shift``, ``y_shift``) of it; ``layers`` (2, nx, ny): the
        heights the front and rear tyres see
        (:func:`~offhighway.road.grid.contact_layers`; default: ``grid.z`` for both)."""
        packs = [pack_tire(t, s) for t, s in tires_and_sides]
        tp = np.ascontiguousarray(np.stack([p[0] for p in packs]))
        vt = np.ascontiguousarray(np.stack([p[1] for p in packs]))
        extra = np.ascontiguousarray(np.stack([p[2] for p in packs]))
        if not vertical_damping:
            extra[:, 0] = 0.0
        rhead = np.asarray(grid.header, dtype=float).copy()
        rhead[0] -= x_shift
        rhead[3] -= y_shift
        cz = np.array([float(t.vertical_stiffness) for t, _ in tires_and_sides])
        if layers is None:
            layers = np.stack([grid.z, grid.z])
        if layers.shape != (2,) + grid.z.shape:
            raise ValueError(f"TireSet.build: layers of shape {layers.shape}, need {(2,) + grid.z.shape}")
        return cls(
            tp,
            vt,
            extra,
            rhead,
            np.ascontiguousarray(layers, dtype=float),
            cz,
            1.0 if combined else 0.0,
            tuple(t for t, _ in tires_and_sides),
        )
