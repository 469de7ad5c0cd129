"""Wheel-on-road geometry and slips shared by every vehicle model (one implementation).

Given a wheel's state and an *effective road plane* under it (a point on the
plane and its unit normal, as the tyre package's contact models return them:
single-point or enveloping), these functions give the TYDEX/ISO **W-axis**
frame, the tyre's radial deflection, the contact point, the slip quantities,
and turn the tyre's W-axis forces and moments into a force and a moment on the
wheel centre in the inertial frame.

W-axis system (ISO 8855 / TYDEX): origin at the contact point; ``x_w`` along
the intersection of the wheel plane and the road plane (forward); ``z_w`` the
road normal (up); ``y_w = z_w x x_w`` (left).  Inclination ``gamma`` is the
rotation of the wheel plane about ``x_w`` (positive: wheel top tilts towards
``-y_w``, i.e. to the right).  Slips::

    kappa = (omega R_e - V_cx) / |V_cx|            longitudinal slip [-], driving +
    alpha = atan(V_cy / |V_cx|)                     slip angle [rad]

with ``V_cx, V_cy`` the wheel-centre velocity components along ``x_w, y_w``,
``omega`` the spin rate about the spin axis ``e_s`` (forward rolling +) and
``R_e`` the effective rolling radius.  Near standstill ``|V_cx|`` is bounded
below by ``v_low`` [m/s] (the tyre file's VXLOW), which keeps the slips finite.

All functions are numba-compiled when numba is available and are plain Python
otherwise (set ``NUMBA_DISABLE_JIT=1`` to run them uncompiled); they take and
return float64 numpy arrays of shape (3,) and floats.
"""

from __future__ import annotations

import math

import numpy as np

from .._numba import njit

from .._typing import FloatArray


@njit(cache=True)
def w_axis_frame_s(
    sx: float, sy: float, sz: float, nx: float, ny: float, nz: float
) -> tuple[float, float, float, float, float, float, float]:
    """Scalar core of :func:`w_axis_frame`: (x_w, y_w as 6 floats, gamma)."""
    xwx = sy * nz - sz * ny
    xwy = sz * nx - sx * nz
    xwz = sx * ny - sy * nx
    xn = math.sqrt(xwx * xwx + xwy * xwy + xwz * xwz)
    xwx /= xn
    xwy /= xn
    xwz /= xn
    ywx = ny * xwz - nz * xwy
    ywy = nz * xwx - nx * xwz
    ywz = nx * xwy - ny * xwx
    sn = sx * nx + sy * ny + sz * nz
    gamma = math.asin(min(1.0, max(-1.0, sn)))
    return xwx, xwy, xwz, ywx, ywy, ywz, gamma


@njit(cache=True)
def radial_contact_s(
    cx: float,
    cy: float,
    cz: float,
    sx: float,
    sy: float,
    sz: float,
    px: float,
    py: float,
    pz: float,
    nx: float,
    ny: float,
    nz: float,
) -> tuple[float, float, float, float]:
    """Scalar core of :func:`radial_contact`: (rho, down as 3 floats)."""
    sn = sx * nx + sy * ny + sz * nz
    dx = -(nx - sn * sx)
    dy = -(ny - sn * sy)
    dz = -(nz - sn * sz)
    dn = math.sqrt(dx * dx + dy * dy + dz * dz)
    dx /= dn
    dy /= dn
    dz /= dn
    d_n = dx * nx + dy * ny + dz * nz  # < 0
    gap = (px - cx) * nx + (py - cy) * ny + (pz - cz) * nz  # < 0: plane below the centre
    return gap / d_n, dx, dy, dz


@njit(cache=True)
def slips_s(
    vx: float,
    vy: float,
    vz: float,
    omega: float,
    xwx: float,
    xwy: float,
    xwz: float,
    ywx: float,
    ywy: float,
    ywz: float,
    r_eff: float,
    v_low: float,
) -> tuple[float, float, float, float]:
    """Scalar core of :func:`slips`: (kappa, alpha, V_cx, V_cy)."""
    vcx = vx * xwx + vy * xwy + vz * xwz
    vcy = vx * ywx + vy * ywy + vz * ywz
    den = max(abs(vcx), v_low)
    return (omega * r_eff - vcx) / den, math.atan(vcy / den), vcx, vcy


@njit(cache=True)
def wrench_on_center_s(
    fx: float,
    fy: float,
    fz: float,
    mx: float,
    my: float,
    mz: float,
    xwx: float,
    xwy: float,
    xwz: float,
    ywx: float,
    ywy: float,
    ywz: float,
    nx: float,
    ny: float,
    nz: float,
    rx: float,
    ry: float,
    rz: float,
) -> tuple[float, float, float, float, float, float]:
    """Scalar core of :func:`wrench_on_center`; (rx, ry, rz) = contact point - centre.  Returns 6 floats."""
    f0 = fx * xwx + fy * ywx + fz * nx
    f1 = fx * xwy + fy * ywy + fz * ny
    f2 = fx * xwz + fy * ywz + fz * nz
    m0 = mx * xwx + my * ywx + mz * nx + ry * f2 - rz * f1
    m1 = mx * xwy + my * ywy + mz * ny + rz * f0 - rx * f2
    m2 = mx * xwz + my * ywz + mz * nz + rx * f1 - ry * f0
    return f0, f1, f2, m0, m1, m2


@njit(cache=True)
def w_axis_frame(spin_axis: FloatArray, normal: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float]:
    """W-axis unit vectors ``(x_w, y_w, z_w)`` and inclination ``gamma`` [rad].

    ``spin_axis``: unit vector along the wheel's spin axis, pointing to the
    vehicle's left (+y of the chassis) for every wheel; ``normal``: unit road
    normal (up).  A positive inclination is a rotation of the wheel about
    ``x_w``: the top leans to the right and the left-pointing spin axis tilts
    up, so ``sin(gamma) = spin_axis . normal``.  (DESIGN.md camber, top
    outward +, is ``-gamma`` on a left wheel and ``+gamma`` on a right wheel.)
    """
    a, b, c, d, e, f, gamma = w_axis_frame_s(spin_axis[0], spin_axis[1], spin_axis[2], normal[0], normal[1], normal[2])
    return np.array([a, b, c]), np.array([d, e, f]), normal.copy(), gamma


@njit(cache=True)
def radial_contact(
    center: FloatArray, spin_axis: FloatArray, plane_point: FloatArray, normal: FloatArray
) -> tuple[float, FloatArray, FloatArray]:
    """Contact of a rigid disc with the plane through ``plane_point`` with unit ``normal``.

    Returns ``(rho, down, contact_point)``: ``rho`` [m] the distance from the
    wheel centre to the plane along ``down``, the unit vector in the wheel plane
    pointing towards the road (``-normal`` projected on the wheel plane).  The
    tyre's radial deflection is ``R0 - rho`` (contact when positive).
    """
    rho, dx, dy, dz = radial_contact_s(
        center[0],
        center[1],
        center[2],
        spin_axis[0],
        spin_axis[1],
        spin_axis[2],
        plane_point[0],
        plane_point[1],
        plane_point[2],
        normal[0],
        normal[1],
        normal[2],
    )
    d = np.array([dx, dy, dz])
    return rho, d, center + rho * d


@njit(cache=True)
def slips(
    center_velocity: FloatArray, omega: float, x_w: FloatArray, y_w: FloatArray, r_eff: float, v_low: float
) -> tuple[float, float, float, float]:
    """``(kappa, alpha, V_cx, V_cy)`` from the wheel-centre velocity [m/s] and spin rate [rad/s]."""
    return slips_s(
        center_velocity[0],
        center_velocity[1],
        center_velocity[2],
        omega,
        x_w[0],
        x_w[1],
        x_w[2],
        y_w[0],
        y_w[1],
        y_w[2],
        r_eff,
        v_low,
    )


@njit(cache=True)
def wrench_on_center(
    fx: float,
    fy: float,
    fz: float,
    mx: float,
    my: float,
    mz: float,
    x_w: FloatArray,
    y_w: FloatArray,
    z_w: FloatArray,
    contact_point: FloatArray,
    center: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Force [N] and moment [N m] about the wheel centre, inertial frame, of a tyre wrench
    given in the W-axis system at the contact point."""
    r = contact_point - center
    f0, f1, f2, m0, m1, m2 = wrench_on_center_s(
        fx, fy, fz, mx, my, mz, x_w[0], x_w[1], x_w[2], y_w[0], y_w[1], y_w[2], z_w[0], z_w[1], z_w[2], r[0], r[1], r[2]
    )
    return np.array([f0, f1, f2]), np.array([m0, m1, m2])
