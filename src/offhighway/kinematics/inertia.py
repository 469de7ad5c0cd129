"""The front corner's unsprung inertia seen by the wheel travel: the links' kinetic energy mapped
onto the travel.

The real-time model carries each front corner as one particle at the wheel centre moving on the
K&C path ``e = d(wheel centre)/ds`` (kinetic energy ``m_us e.e s'^2 / 2``).  The static lumping
(the study's eqs 3.7-3.9) splits each link's mass with ``perc_sprung``, which places the static
loads right but is not the links' inertia: a wishbone turning about its chassis pivots moves its
own CoG by only a fraction of the travel.  Here every moving body of the corner (the template's
:meth:`~offhighway.suspension.templates.SuspensionTemplate.body_frames`) contributes

    m_b |dP_cg/ds|^2 + w_b . I_b w_b,      w_b = the body's rotation per unit travel

at the design position (the wheel without its spin inertia: the spin is its own state), and the
inertial unsprung mass is the sum divided by ``e.e``: the particle with it has the linkage's
kinetic energy at every travel rate.

The kinetic energy also couples the travel rate with the chassis' motion.  A link pivoting on
the chassis with its CoG a fraction r of the way to the wheel has
``T = m/2 (v_c + r v_rel)^2 = m v_c^2/2 + m r v_c v_rel + m r^2 v_rel^2/2``: its inertia seen by
the travel is ``m r^2`` but its coupling with the chassis is ``m r``.  Per unit travel rate the
linkage's momentum is ``sum m_b dP_b/ds`` (``"coupling"``: its component along ``e`` over
``e.e``, in kg of the wheel-centre particle, the rest is a fraction of a kg) and its angular
momentum about the wheel centre is ``sum m_b (P_b - A) x dP_b/ds + I_b w_b`` (``"moment"``
[kg m], chassis axes): the links' CoGs inboard of the wheel centre and their rotation.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..suspension.templates import template_for
from ..suspension.loop_compiled import solve

#: finite-difference step in travel [m]
H = 1e-5


def _rotation_rate(Rp: np.ndarray, Rm: np.ndarray, R: np.ndarray, h: float) -> np.ndarray:
    """The angular velocity vector per unit travel from R(s +- h)."""
    W = (Rp - Rm) / (2.0 * h) @ R.T
    omega: np.ndarray = 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])
    return omega


def inertial_unsprung_mass(vehicle: Any, side: str = "left", travel: float = 0.0) -> dict[str, Any]:
    """``{"mass": m_us_dyn [kg], "bodies": {name: kg}, "path": e.e, "coupling": kg,
    "coupling_bodies": {name: kg}, "momentum": (3,) kg, "moment": (3,) kg m}`` of ``vehicle``'s
    front corner on ``side`` at ``travel`` [m] (rack centred): each body's share of the kinetic
    energy per unit travel rate, in kg of the wheel-centre particle; the linkage's momentum per unit
    travel rate (its component along the path, and the vector in chassis axes) and its angular
    momentum about the wheel centre per unit travel rate (see the module docstring)."""
    tpl = template_for(vehicle, side)
    s = np.array([travel - H, travel, travel + H])
    rack = np.zeros(3)
    sol = solve(tpl, s, rack, source=vehicle.source, field="front_suspension.hardpoints")
    frames = tpl.body_frames(sol.q, rack)
    mirror = np.diag([1.0, -1.0, 1.0]) if side == "right" else np.eye(3)
    R_up, xD = tpl.upright(sol.q)
    A = tpl.point(R_up, xD, "A")
    e = (A[2] - A[0]) / (2.0 * H)
    ee = float(e @ e)
    shares, coupling = {}, {}
    moment = np.zeros(3)
    momentum = np.zeros(3)
    for name, (R, origin, ref0) in frames.items():
        body = vehicle.bodies[name]
        cog = mirror @ np.asarray(body.cog, dtype=float)
        inertia = mirror @ np.asarray(body.inertia, dtype=float) @ mirror
        P = origin + np.einsum("nij,j->ni", R, cog - ref0)
        v = (P[2] - P[0]) / (2.0 * H)
        w = _rotation_rate(R[2], R[0], R[1], H)
        I = R[1] @ inertia @ R[1].T
        if name == "wheel_f":
            # the spin is the wheel's own state: its rotation about the spin axis is not the upright's
            a = tpl.point(R_up, xD, "A")[1] - tpl.point(R_up, xD, "W")[1]
            a = a / np.linalg.norm(a)
            w = w - (w @ a) * a
        shares[name] = float(body.mass * (v @ v) + w @ I @ w) / ee
        coupling[name] = float(body.mass * (v @ e)) / ee
        momentum += body.mass * v
        moment += body.mass * np.cross(P[1] - A[1], v) + I @ w
    return {
        "mass": float(sum(shares.values())),
        "bodies": shares,
        "path": ee,
        "coupling": float(sum(coupling.values())),
        "coupling_bodies": coupling,
        "momentum": momentum,
        "moment": moment,
    }
