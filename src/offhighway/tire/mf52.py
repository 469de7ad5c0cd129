"""Magic Formula 5.2 (PAC2002) steady-state forces, vectorised with numpy.

Axes and signs: TYDEX/ISO W-axis system of MF-Tyre.  Origin in the contact
point, x_W along the wheel heading projected on the road plane, z_W along the
road normal (up), y_W = z_W x x_W (to the left).

* ``kappa`` [-]: longitudinal slip, ``-Vsx/|Vx|`` (``Vsx = Vx - Omega*Re``),
  positive when driving;
* ``alpha`` [rad]: slip angle, ``atan(Vcy/|Vcx|)`` of the contact-point
  velocity; with the usual fitted files (``PKY1 < 0``) a positive slip angle
  gives a negative Fy;
* ``gamma`` [rad]: inclination angle, a rotation about x_W (wheel top towards
  -y_W is positive);
* outputs Fx, Fy [N] on the tyre from the road, Mx, My, Mz [N m] about the
  W axes; My < 0 is the rolling resistance moment when rolling forwards.

The equations are those of Pacejka, *Tire and Vehicle Dynamics* (2nd ed.,
2006), section 4.3.2 as used for MF-Tyre 5.2 / PAC2002, written from the
published formulas.  Implementation choices (see ``docs/tire.md``): the slip
angle enters as ``alpha`` (not ``tan(alpha)``); the road friction ``mu``
multiplies ``LMUX`` and ``LMUY`` wherever they appear; the combined-slip
weighting functions' cosine argument is limited to just below pi/2, so they
never reverse the force (they stay in (0, 1] when their shifts are zero); below
``VXLOW`` the shifts (SHx, SVx, SHy, SVy, SVyk), the residual torque and My fade
out with a smooth factor so that zero slip gives zero force at standstill.  With ``limit`` the
inputs are first limited to the file's validity ranges (:mod:`offhighway.tire.limits`).

:func:`forces` is the numpy entry point of both versions: it hands an MF 6.x mapping (``MFVER``
61 or 62) to :func:`offhighway.tire.mf6.forces`.  The parts both versions share live in
:mod:`offhighway.tire.mf_common`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from . import mf6
from ._types import Coefficients, FloatArray
from .mf_common import EPS, combined_fxy, finish, limited_inputs, low_speed_factors, magic_formula, trail_residual


def forces(
    c: Coefficients,
    fz: ArrayLike,
    kappa: ArrayLike,
    alpha: ArrayLike,
    gamma: ArrayLike,
    vx: ArrayLike | None = None,
    mu: ArrayLike = 1.0,
    combined: bool = True,
    mirror: bool = False,
    use_fx: bool = True,
    use_fy: bool = True,
    limit: bool = True,
    pressure: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Steady-state (Fx, Fy, Mx, My, Mz) of coefficient mapping ``c`` (name -> SI float).

    An MF 6.x mapping (``c["MFVER"]`` 61 or 62) is evaluated by :func:`offhighway.tire.mf6.forces`
    at inflation ``pressure`` [Pa] (None: the file's INFLPRES); MF 5.2 has no pressure.

    All inputs broadcast.  ``fz`` <= 0 (lift-off) gives zeros.  ``mirror`` evaluates
    the mirror-image tyre (alpha, gamma -> -alpha, -gamma; Fy, Mx, Mz negated).
    ``use_fx``/``use_fy`` zero the Fx/My and Fy/Mx/Mz groups (USE_MODE 2/1).  ``limit``
    limits the inputs to the validity ranges in ``c`` (FZMIN ... CAMMAX, where given; the rules:
    :mod:`offhighway.tire.limits`).
    """
    if c.get("MFVER", 0.0):
        return mf6.forces(
            c,
            fz,
            kappa,
            alpha,
            gamma,
            vx=vx,
            mu=mu,
            combined=combined,
            mirror=mirror,
            use_fx=use_fx,
            use_fy=use_fy,
            limit=limit,
            pressure=pressure,
        )
    g: Callable[[str], float] = lambda n: c[n]  # noqa: E731  (short accessor)
    V0 = g("LONGVL")
    fz_in, kappa, alpha, gamma, mu, vx_arr = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (fz, kappa, alpha, gamma, mu, V0 if vx is None else vx))
    )
    loaded, Fz, Fz_mz, kappa, alpha, gamma = limited_inputs(c, fz_in, kappa, alpha, gamma, mirror, limit)
    R0 = g("UNLOADED_RADIUS")
    fade, vsign = low_speed_factors(vx_arr, g("VXLOW"))
    Fz0 = g("FNOMIN") * g("LFZO")
    dfz = (Fz - Fz0) / Fz0
    LMUX = g("LMUX") * mu
    LMUY = g("LMUY") * mu
    LMUYs = np.maximum(LMUY, EPS)

    # ---------------------------------------------------------- pure longitudinal
    gx = gamma * g("LGAX")
    SHx = (g("PHX1") + g("PHX2") * dfz) * g("LHX") * fade
    kx = kappa + SHx
    Cx = g("PCX1") * g("LCX")
    mux = (g("PDX1") + g("PDX2") * dfz) * (1.0 - g("PDX3") * gx**2) * LMUX
    Dx = mux * Fz
    Ex = np.minimum(
        (g("PEX1") + g("PEX2") * dfz + g("PEX3") * dfz**2) * (1.0 - g("PEX4") * np.sign(kx)) * g("LEX"), 1.0
    )
    Kx = Fz * (g("PKX1") + g("PKX2") * dfz) * np.exp(g("PKX3") * dfz) * g("LKX")
    Bx = Kx / (Cx * Dx + np.where(Cx * Dx >= 0, EPS, -EPS))
    SVx = Fz * (g("PVX1") + g("PVX2") * dfz) * g("LVX") * LMUX * fade
    Fx0 = magic_formula(Bx, Cx, Dx, Ex, kx) + SVx

    # ---------------------------------------------------------- pure lateral
    gy = gamma * g("LGAY")
    SHy = ((g("PHY1") + g("PHY2") * dfz) * g("LHY") + g("PHY3") * gy) * fade
    ay = alpha + SHy
    Cy = g("PCY1") * g("LCY")
    muy = (g("PDY1") + g("PDY2") * dfz) * (1.0 - g("PDY3") * gy**2) * LMUY
    Dy = muy * Fz
    Ey = np.minimum((g("PEY1") + g("PEY2") * dfz) * (1.0 - (g("PEY3") + g("PEY4") * gy) * np.sign(ay)) * g("LEY"), 1.0)
    Kya = (
        g("PKY1")
        * Fz0
        * np.sin(2.0 * np.arctan(Fz / (g("PKY2") * Fz0 + EPS)))
        * (1.0 - g("PKY3") * np.abs(gy))
        * g("LKY")
    )
    By = Kya / (Cy * Dy + np.where(Cy * Dy >= 0, EPS, -EPS))
    SVy = Fz * ((g("PVY1") + g("PVY2") * dfz) * g("LVY") + (g("PVY3") + g("PVY4") * dfz) * gy) * LMUY * fade
    Fy0 = magic_formula(By, Cy, Dy, Ey, ay) + SVy

    # ---------------------------------------------------------- aligning (pure parts)
    gz = gamma * g("LGAZ")
    SHt = g("QHZ1") + g("QHZ2") * dfz + (g("QHZ3") + g("QHZ4") * dfz) * gz
    Kya_s = Kya + np.where(Kya >= 0, EPS, -EPS)
    SHf = SHy + SVy / Kya_s
    at = alpha + SHt
    ar = alpha + SHf
    Bt = (
        (g("QBZ1") + g("QBZ2") * dfz + g("QBZ3") * dfz**2)
        * (1.0 + g("QBZ4") * gz + g("QBZ5") * np.abs(gz))
        * g("LKY")
        / LMUYs
    )
    Ct = g("QCZ1")
    Dt = Fz_mz * (g("QDZ1") + g("QDZ2") * dfz) * (1.0 + g("QDZ3") * gz + g("QDZ4") * gz**2) * (R0 / Fz0) * g("LTR")
    Et = np.minimum(
        (g("QEZ1") + g("QEZ2") * dfz + g("QEZ3") * dfz**2)
        * (1.0 + (g("QEZ4") + g("QEZ5") * gz) * (2.0 / np.pi) * np.arctan(Bt * Ct * at)),
        1.0,
    )
    Br = g("QBZ9") * g("LKY") / LMUYs + g("QBZ10") * By * Cy
    Dr = Fz_mz * ((g("QDZ6") + g("QDZ7") * dfz) * g("LRES") + (g("QDZ8") + g("QDZ9") * dfz) * gz) * R0 * LMUY * fade
    cos_a = np.cos(alpha)

    if combined:
        Fx, Fy, _Gyk, SVyk = combined_fxy(c, Fz, dfz, kappa, alpha, Fx0, Fy0, muy, fade, g("RBX1"), g("RBY1"), gy)
        r2 = (Kx / Kya_s) ** 2 * kappa**2
        at_eq = np.sqrt(at**2 + r2) * np.sign(at)
        ar_eq = np.sqrt(ar**2 + r2) * np.sign(ar)
        s = (g("SSZ1") + g("SSZ2") * (Fy / Fz0) + (g("SSZ3") + g("SSZ4") * dfz) * gz) * R0 * g("LS")
        t, Mzr = trail_residual(Bt, Ct, Dt, Et, Br, Dr, at_eq, ar_eq, cos_a)
        Mz = -t * (Fy - SVyk) + Mzr + s * Fx
    else:
        Fx, Fy = Fx0, Fy0
        t, Mzr = trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a)
        Mz = -t * Fy0 + Mzr

    Mx = R0 * Fz * (g("QSX1") * g("LVMX") - g("QSX2") * gamma + g("QSX3") * Fy / Fz0) * g("LMX")
    vr = vx_arr / V0
    My = -vsign * R0 * Fz * (g("QSY1") + g("QSY2") * Fx / Fz0 + g("QSY3") * np.abs(vr) + g("QSY4") * vr**4) * g("LMY")

    return finish(Fx, Fy, Mx, My, Mz, loaded, use_fx, use_fy, mirror)


def slip_stiffnesses(c: Coefficients, fz: ArrayLike, gamma: ArrayLike = 0.0) -> tuple[FloatArray, FloatArray]:
    """(Kx [N/-], Kya [N/rad]) of the pure-slip curves at load ``fz`` [N], camber ``gamma`` [rad]."""
    Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    Fz0 = c["FNOMIN"] * c["LFZO"]
    dfz = (Fz - Fz0) / Fz0
    Kx = Fz * (c["PKX1"] + c["PKX2"] * dfz) * np.exp(c["PKX3"] * dfz) * c["LKX"]
    gy = np.asarray(gamma, dtype=float) * c["LGAY"]
    Kya = (
        c["PKY1"]
        * Fz0
        * np.sin(2.0 * np.arctan(Fz / (c["PKY2"] * Fz0 + EPS)))
        * (1.0 - c["PKY3"] * np.abs(gy))
        * c["LKY"]
    )
    return Kx, Kya


def peak_factors(
    c: Coefficients, fz: ArrayLike, gamma: ArrayLike = 0.0, mu: ArrayLike = 1.0
) -> tuple[FloatArray, FloatArray]:
    """(Dx, Dy) [N]: the peak factors of the pure-slip curves (without vertical shifts)."""
    Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    Fz0 = c["FNOMIN"] * c["LFZO"]
    dfz = (Fz - Fz0) / Fz0
    gx = np.asarray(gamma, dtype=float) * c["LGAX"]
    gy = np.asarray(gamma, dtype=float) * c["LGAY"]
    Dx = (c["PDX1"] + c["PDX2"] * dfz) * (1.0 - c["PDX3"] * gx**2) * c["LMUX"] * mu * Fz
    Dy = (c["PDY1"] + c["PDY2"] * dfz) * (1.0 - c["PDY3"] * gy**2) * c["LMUY"] * mu * Fz
    return Dx, Dy
