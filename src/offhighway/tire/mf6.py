"""Magic Formula 6.1 / 6.2 steady-state forces, vectorised with numpy.

Axes, signs, inputs and outputs as in :mod:`offhighway.tire.mf52` (TYDEX/ISO W-axis; ``kappa``
[-] driving +, ``alpha``/``gamma`` [rad]; Fx, Fy [N], Mx, My, Mz [N m]); one more input, the
inflation pressure ``pressure`` [Pa], enters through ``dpi = (p - NOMPRES)/NOMPRES`` (0 when the
file gives no NOMPRES).

The equations are those of Pacejka, *Tire and Vehicle Dynamics* (3rd ed., 2012), section 4.3.2
(eqs 4.E1-4.E78) in the form of Besselink, Schmeitz and Pacejka (2010), "An improved Magic
Formula/Swift tyre model that can handle inflation pressure changes", Vehicle System Dynamics 48
suppl. 1 (its appendix, eqs A1-A60); where the two differ the paper's form is used, as TNO's MF-Tyre
does (Dt with ``QDZ3 gamma`` not ``|gamma|``, Bt with QBZ4/QBZ5, Mx with QSX1-QSX14, My eq. A48).
Compared with MF 5.2 (:mod:`offhighway.tire.mf52`):

* pressure: PPX1/PPX2 (Kxk), PPX3/PPX4 (mux), PPY1/PPY2 (Kya), PPY3/PPY4 (muy), PPY5 (camber
  stiffness), PPZ1 (trail), PPZ2 (residual torque), PPMX1 (Mx), QSY8 (My);
* camber: the cornering stiffness ``Kya = PKY1 Fz0' (1 + PPY1 dpi) (1 - PKY3 |g|) sin(PKY4
  atan(Fz/Fz0' / ((PKY2 + PKY5 g^2)(1 + PPY2 dpi)))) LKY``; the camber stiffness ``Kyg0 = Fz (PKY6
  + PKY7 dfz)(1 + PPY5 dpi) LKYC`` sets the horizontal shift ``SHy = (PHY1 + PHY2 dfz) LHY + (Kyg0 g
  - SVyg)/Kya`` (PHY3 is not used); ``SVyg = Fz (PVY3 + PVY4 dfz) g LKYC LMUY``; PEY5 in Ey; RBX3,
  RBY4 in the combined-slip weights; QDZ10/QDZ11 and LKZC in the residual torque;
* the aligning torque's trail part acts on the side force without camber:
  ``Mz = -t Fy'(gamma = 0) + Mzr + s Fx`` with ``Fy' = Gyk Fy0(gamma = 0)`` (MF 5.2: ``-t (Fy -
  SVyk)``); the camber moment is in Mzr;
* Mx and My use FNOMIN (not FNOMIN LFZO) as the paper does; My scales with
  ``(Fz/FNOMIN)^QSY7 (p/NOMPRES)^QSY8`` and has the camber terms QSY5/QSY6;
* the MF 5.2 camber scaling factors LGAX, LGAY, LGAZ are not part of MF 6.x and are not used.

The implementation choices of the 5.2 model hold here too (``docs/tire.md``): alpha enters
directly, ``mu`` multiplies LMUX and LMUY (no LMUV slip-speed decay: MF-Tyre's degressive friction
factor ``Amu`` is 1), the combined-slip weights never reverse a force, the low-speed fade of the
shifts, the residual torque and My, the validity-range limiting (with ``limit`` the pressure is also
clipped to [PRESMIN, PRESMAX], as MF-Tyre does) and Mzr with one ``cos(alpha)``.  Turn slip
(PDXP*, PKYP*, ..., the zeta factors) is not modelled: every zeta is 1.  MF 6.2 evaluates the same
steady-state equations (its differences from 6.1 lie in the vertical and loaded-radius model and
in turn slip, neither modelled here).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ._types import Coefficients, FloatArray
from .mf_common import EPS, combined_fxy, finish, limited_inputs, low_speed_factors, magic_formula, trail_residual


def pressure_range(c: Coefficients) -> tuple[float, float]:
    """(PRESMIN, PRESMAX) [Pa] of coefficient mapping ``c``, -inf/+inf where not given."""
    return c.get("PRESMIN", -np.inf), c.get("PRESMAX", np.inf)


def dpi_of(c: Coefficients, pressure: ArrayLike, limit: bool = True) -> tuple[FloatArray, FloatArray]:
    """Normalised pressure increment ``(p - NOMPRES)/NOMPRES`` [-] (0 without NOMPRES); ``limit``
    clips ``pressure`` [Pa] to [PRESMIN, PRESMAX] first."""
    p = np.asarray(pressure, dtype=float)
    if limit:
        lo, hi = pressure_range(c)
        p = np.clip(p, lo, hi)
    pi0 = c.get("NOMPRES", 0.0)
    return (p - pi0) / pi0 if pi0 > 0.0 else np.zeros_like(p), p


def _signed_eps(x: FloatArray) -> FloatArray:
    return np.where(x >= 0, EPS, -EPS)


def _pressure_or_inflation(c: Coefficients, pressure: ArrayLike | None) -> ArrayLike:
    """``pressure`` [Pa]; where None the file's INFLPRES (else NOMPRES, else 0)."""
    return c.get("INFLPRES", c.get("NOMPRES", 0.0)) if pressure is None else pressure


def _load_terms(
    c: Coefficients, fz: ArrayLike, pressure: ArrayLike | None, limit: bool
) -> tuple[FloatArray, FloatArray, float, FloatArray]:
    """``(dpi, Fz, Fz0, dfz)`` of the coefficient functions below: the pressure increment [-] at
    ``pressure`` [Pa] (None: INFLPRES; clipped with ``limit``), the load ``fz`` floored at 0 [N],
    the nominal load FNOMIN LFZO [N] and the load increment (Fz - Fz0)/Fz0 [-]."""
    dpi, _p = dpi_of(c, _pressure_or_inflation(c, pressure), limit)
    Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    Fz0 = c["FNOMIN"] * c["LFZO"]
    return dpi, Fz, Fz0, (Fz - Fz0) / Fz0


def _kxk(c: Coefficients, Fz: FloatArray, dfz: FloatArray, dpi: FloatArray) -> FloatArray:
    """Longitudinal slip stiffness Kxk [N/-] at load ``Fz`` [N] (4.E15, pressure terms PPX1, PPX2)."""
    return (
        Fz
        * (c["PKX1"] + c["PKX2"] * dfz)
        * np.exp(c["PKX3"] * dfz)
        * (1.0 + c["PPX1"] * dpi + c["PPX2"] * dpi**2)
        * c["LKX"]
    )


def _fy0(
    c: Coefficients,
    Fz: FloatArray,
    dfz: FloatArray,
    dpi: FloatArray,
    alpha: FloatArray | float,
    g: FloatArray,
    LMUY: FloatArray | float,
    fade: FloatArray | float,
) -> tuple[FloatArray, FloatArray, FloatArray, float, FloatArray, FloatArray, FloatArray]:
    """Pure lateral force at camber ``g``: (Fy0, Kya, By, Cy, muy, SHy, SVy)."""
    Fz0 = c["FNOMIN"] * c["LFZO"]
    Kya = (
        c["PKY1"]
        * Fz0
        * (1.0 + c["PPY1"] * dpi)
        * (1.0 - c["PKY3"] * np.abs(g))
        * np.sin(c["PKY4"] * np.arctan(Fz / ((c["PKY2"] + c["PKY5"] * g**2) * (1.0 + c["PPY2"] * dpi) * Fz0 + EPS)))
        * c["LKY"]
    )
    Kyg0 = Fz * (c["PKY6"] + c["PKY7"] * dfz) * (1.0 + c["PPY5"] * dpi) * c["LKYC"]
    SVyg = Fz * (c["PVY3"] + c["PVY4"] * dfz) * g * c["LKYC"] * LMUY
    SHy = ((c["PHY1"] + c["PHY2"] * dfz) * c["LHY"] + (Kyg0 * g - SVyg) / (Kya + _signed_eps(Kya))) * fade
    SVy = (Fz * (c["PVY1"] + c["PVY2"] * dfz) * c["LVY"] * LMUY + SVyg) * fade
    ay = alpha + SHy
    Cy = c["PCY1"] * c["LCY"]
    muy = (c["PDY1"] + c["PDY2"] * dfz) * (1.0 + c["PPY3"] * dpi + c["PPY4"] * dpi**2) * (1.0 - c["PDY3"] * g**2) * LMUY
    Dy = muy * Fz
    Ey = np.minimum(
        (c["PEY1"] + c["PEY2"] * dfz) * (1.0 + c["PEY5"] * g**2 - (c["PEY3"] + c["PEY4"] * g) * np.sign(ay)) * c["LEY"],
        1.0,
    )
    By = Kya / (Cy * Dy + _signed_eps(Cy * Dy))
    return magic_formula(By, Cy, Dy, Ey, ay) + SVy, Kya, By, Cy, muy, SHy, SVy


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
    """Steady-state (Fx, Fy, Mx, My, Mz) of an MF 6.1/6.2 coefficient mapping ``c`` (SI); the
    arguments as :func:`offhighway.tire.mf52.forces`, plus ``pressure`` [Pa] (None: INFLPRES,
    else NOMPRES).  All inputs broadcast; ``fz <= 0`` gives zeros."""
    g_: Callable[[str], float] = lambda n: c[n]  # noqa: E731  (short accessor)
    V0 = g_("LONGVL")
    pressure = _pressure_or_inflation(c, pressure)
    fz_in, kappa, alpha, gamma, mu, vx_arr, pres = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (fz, kappa, alpha, gamma, mu, V0 if vx is None else vx, pressure))
    )
    loaded, Fz, Fz_mz, kappa, alpha, gamma = limited_inputs(c, fz_in, kappa, alpha, gamma, mirror, limit)
    R0 = g_("UNLOADED_RADIUS")
    fade, vsign = low_speed_factors(vx_arr, g_("VXLOW"))
    dpi, pres = dpi_of(c, pres, limit)
    Fz0 = g_("FNOMIN") * g_("LFZO")
    Fz0n = g_("FNOMIN")
    dfz = (Fz - Fz0) / Fz0
    LMUX = g_("LMUX") * mu
    LMUY = g_("LMUY") * mu
    LMUYs = np.maximum(LMUY, EPS)
    g = gamma

    # ---------------------------------------------------------- pure longitudinal (4.E9-4.E18)
    SHx = (g_("PHX1") + g_("PHX2") * dfz) * g_("LHX") * fade
    kx = kappa + SHx
    Cx = g_("PCX1") * g_("LCX")
    mux = (
        (g_("PDX1") + g_("PDX2") * dfz)
        * (1.0 + g_("PPX3") * dpi + g_("PPX4") * dpi**2)
        * (1.0 - g_("PDX3") * g**2)
        * LMUX
    )
    Dx = mux * Fz
    Ex = np.minimum(
        (g_("PEX1") + g_("PEX2") * dfz + g_("PEX3") * dfz**2) * (1.0 - g_("PEX4") * np.sign(kx)) * g_("LEX"), 1.0
    )
    Kx = _kxk(c, Fz, dfz, dpi)
    Bx = Kx / (Cx * Dx + _signed_eps(Cx * Dx))
    SVx = Fz * (g_("PVX1") + g_("PVX2") * dfz) * g_("LVX") * LMUX * fade
    Fx0 = magic_formula(Bx, Cx, Dx, Ex, kx) + SVx

    # ---------------------------------------------------------- pure lateral (4.E19-4.E30)
    Fy0, Kya, By, Cy, muy, SHy, SVy = _fy0(c, Fz, dfz, dpi, alpha, g, LMUY, fade)
    Fy0_g0 = _fy0(c, Fz, dfz, dpi, alpha, 0.0 * g, LMUY, fade)[0]

    # ---------------------------------------------------------- aligning, pure parts (4.E31-4.E47, A58, A60)
    SHt = g_("QHZ1") + g_("QHZ2") * dfz + (g_("QHZ3") + g_("QHZ4") * dfz) * g
    Kya_s = Kya + _signed_eps(Kya)
    SHf = SHy + SVy / Kya_s
    at = alpha + SHt
    ar = alpha + SHf
    Bt = (
        (g_("QBZ1") + g_("QBZ2") * dfz + g_("QBZ3") * dfz**2)
        * (1.0 + g_("QBZ4") * g + g_("QBZ5") * np.abs(g))
        * g_("LKY")
        / LMUYs
    )
    Ct = g_("QCZ1")
    Dt = (
        Fz_mz
        * (g_("QDZ1") + g_("QDZ2") * dfz)
        * (1.0 - g_("PPZ1") * dpi)
        * (1.0 + g_("QDZ3") * g + g_("QDZ4") * g**2)
        * (R0 / Fz0)
        * g_("LTR")
    )
    Et = np.minimum(
        (g_("QEZ1") + g_("QEZ2") * dfz + g_("QEZ3") * dfz**2)
        * (1.0 + (g_("QEZ4") + g_("QEZ5") * g) * (2.0 / np.pi) * np.arctan(Bt * Ct * at)),
        1.0,
    )
    Br = g_("QBZ9") * g_("LKY") / LMUYs + g_("QBZ10") * By * Cy
    Dr = (
        Fz_mz
        * R0
        * (
            (g_("QDZ6") + g_("QDZ7") * dfz) * g_("LRES")
            + (
                (g_("QDZ8") + g_("QDZ9") * dfz) * (1.0 + g_("PPZ2") * dpi)
                + (g_("QDZ10") + g_("QDZ11") * dfz) * np.abs(g)
            )
            * g
            * g_("LKZC")
        )
        * LMUY
        * fade
    )
    cos_a = np.cos(alpha)

    if combined:
        # -------------------------------------------------- combined Fx, Fy (4.E50-4.E67), Mz (4.E71-4.E78)
        Fx, Fy, Gyk, _SVyk = combined_fxy(
            c,
            Fz,
            dfz,
            kappa,
            alpha,
            Fx0,
            Fy0,
            muy,
            fade,
            g_("RBX1") + g_("RBX3") * g**2,
            g_("RBY1") + g_("RBY4") * g**2,
            g,
        )
        r2 = (Kx / Kya_s) ** 2 * kappa**2
        at_eq = np.sqrt(at**2 + r2) * np.sign(at)
        ar_eq = np.sqrt(ar**2 + r2) * np.sign(ar)
        s = (g_("SSZ1") + g_("SSZ2") * (Fy / Fz0) + (g_("SSZ3") + g_("SSZ4") * dfz) * g) * R0 * g_("LS")
        t, Mzr = trail_residual(Bt, Ct, Dt, Et, Br, Dr, at_eq, ar_eq, cos_a)
        Mz = -t * (Gyk * Fy0_g0) + Mzr + s * Fx
    else:
        Fx, Fy = Fx0, Fy0
        t, Mzr = trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a)
        Mz = -t * Fy0_g0 + Mzr

    # ---------------------------------------------------------- overturning (A47 / MF-Tyre manual)
    fzr = Fz / Fz0n
    Mx = R0 * Fz * g_("LMX") * (
        g_("QSX1") * g_("LVMX")
        - g_("QSX2") * g * (1.0 + g_("PPMX1") * dpi)
        + g_("QSX3") * Fy / Fz0n
        + g_("QSX4")
        * np.cos(g_("QSX5") * np.arctan((g_("QSX6") * fzr) ** 2))
        * np.sin(g_("QSX7") * g + g_("QSX8") * np.arctan(g_("QSX9") * Fy / Fz0n))
        + g_("QSX10") * np.arctan(g_("QSX11") * fzr) * g
    ) + R0 * g_("LMX") * (Fy * (g_("QSX13") + g_("QSX14") * np.abs(g)) - Fz * g_("QSX12") * g * np.abs(g))
    # ---------------------------------------------------------- rolling resistance (A48)
    vr = vx_arr / V0
    pi0 = c.get("NOMPRES", 0.0)
    pr = pres / pi0 if pi0 > 0.0 else np.ones_like(pres)
    with np.errstate(divide="ignore", invalid="ignore"):
        load_p = np.where(loaded, np.power(np.where(loaded, fzr, 1.0), g_("QSY7")) * np.power(pr, g_("QSY8")), 0.0)
    My = (
        -vsign
        * R0
        * Fz0n
        * g_("LMY")
        * (
            g_("QSY1")
            + g_("QSY2") * Fx / Fz0n
            + g_("QSY3") * np.abs(vr)
            + g_("QSY4") * vr**4
            + (g_("QSY5") + g_("QSY6") * fzr) * g**2
        )
        * load_p
    )

    return finish(Fx, Fy, Mx, My, Mz, loaded, use_fx, use_fy, mirror)


def slip_stiffnesses(
    c: Coefficients, fz: ArrayLike, gamma: ArrayLike = 0.0, pressure: ArrayLike | None = None, limit: bool = True
) -> tuple[FloatArray, FloatArray]:
    """(Kxk [N/-], Kya [N/rad]) of the MF 6.x pure-slip curves at load ``fz`` [N], camber ``gamma``
    [rad] and ``pressure`` [Pa] (None: INFLPRES)."""
    dpi, Fz, _Fz0, dfz = _load_terms(c, fz, pressure, limit)
    Kx = _kxk(c, Fz, dfz, dpi)
    g = np.asarray(gamma, dtype=float)
    Kya = _fy0(c, Fz, dfz, dpi, 0.0, g, c["LMUY"], 1.0)[1]
    return Kx, Kya


def peak_factors(
    c: Coefficients,
    fz: ArrayLike,
    gamma: ArrayLike = 0.0,
    mu: ArrayLike = 1.0,
    pressure: ArrayLike | None = None,
    limit: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """(Dx, Dy) [N]: the MF 6.x peak factors (without vertical shifts) at ``pressure`` [Pa]."""
    dpi, Fz, _Fz0, dfz = _load_terms(c, fz, pressure, limit)
    g = np.asarray(gamma, dtype=float)
    Dx = (
        (c["PDX1"] + c["PDX2"] * dfz)
        * (1.0 + c["PPX3"] * dpi + c["PPX4"] * dpi**2)
        * (1.0 - c["PDX3"] * g**2)
        * c["LMUX"]
        * mu
        * Fz
    )
    Dy = (
        (c["PDY1"] + c["PDY2"] * dfz)
        * (1.0 + c["PPY3"] * dpi + c["PPY4"] * dpi**2)
        * (1.0 - c["PDY3"] * g**2)
        * c["LMUY"]
        * mu
        * Fz
    )
    return Dx, Dy


def relaxation_lengths(
    c: Coefficients, fz: ArrayLike, gamma: ArrayLike = 0.0, pressure: ArrayLike | None = None, limit: bool = True
) -> tuple[FloatArray, FloatArray]:
    """(sigma_kappa, sigma_alpha) [m] of MF 6.x (paper eq. 19): ``|Kxk / Cx| LSGKP``, ``|Kya / Cy| LSGAL``
    with the carcass stiffnesses ``Cx = LONGITUDINAL_STIFFNESS (1 + PCFX1 dfz + PCFX2 dfz^2)(1 +
    PCFX3 dpi)``, ``Cy = LATERAL_STIFFNESS (1 + PCFY1 dfz + PCFY2 dfz^2)(1 + PCFY3 dpi)``; where the
    file gives no such stiffness, the MF 5.2 length of that direction (PTX*, PTY*).  Not floored
    (the caller floors them)."""
    dpi, Fz, Fz0, dfz = _load_terms(c, fz, pressure, limit)
    R0 = c["UNLOADED_RADIUS"]
    g = np.asarray(gamma, dtype=float)
    Kx, Kya = slip_stiffnesses(c, fz, gamma, pressure, limit)
    cx0, cy0 = c.get("LONGITUDINAL_STIFFNESS", 0.0), c.get("LATERAL_STIFFNESS", 0.0)
    if cx0 > 0.0:
        Cx = cx0 * (1.0 + c["PCFX1"] * dfz + c["PCFX2"] * dfz**2) * (1.0 + c["PCFX3"] * dpi)
        sk = np.abs(Kx / np.where(Cx == 0.0, EPS, Cx)) * c["LSGKP"]
    else:
        sk = Fz * (c["PTX1"] + c["PTX2"] * dfz) * np.exp(-c["PTX3"] * dfz) * (R0 / Fz0) * c["LSGKP"]
    if cy0 > 0.0:
        Cy = cy0 * (1.0 + c["PCFY1"] * dfz + c["PCFY2"] * dfz**2) * (1.0 + c["PCFY3"] * dpi)
        sa = np.abs(Kya / np.where(Cy == 0.0, EPS, Cy)) * c["LSGAL"]
    else:
        sa = (
            c["PTY1"]
            * np.sin(2.0 * np.arctan(Fz / (c["PTY2"] * Fz0 + EPS)))
            * (1.0 - c["PKY3"] * np.abs(g))
            * R0
            * c["LFZO"]
            * c["LSGAL"]
        )
    return sk, sa
