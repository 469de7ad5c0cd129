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
"""
from __future__ import annotations

import math

import numpy as np

from .limits import LIM_ALPHA, LIM_FZ_MAX, LIM_FZ_MIN, LIM_GAMMA, LIM_KAPPA

EPS = 1e-9
#: largest |C * atan(.)| argument of a combined-slip weighting cosine
G_ARG_MAX = 0.5 * math.pi * (1.0 - 1e-6)


def low_speed_factors(vx, vxlow):
    """(fade, sign) for speed ``vx`` [m/s]: ``fade`` rises 0 -> 1 as a half cosine over |vx| in
    [0, VXLOW]; ``sign`` is a smooth sign(vx), ``sin(pi/2 * clip(vx/VXLOW, -1, 1))``."""
    r = np.clip(np.asarray(vx, dtype=float) / max(vxlow, EPS), -1.0, 1.0)
    fade = 0.5 * (1.0 - np.cos(np.pi * np.abs(r)))
    return fade, np.sin(0.5 * np.pi * r)


def _mf(B, C, D, E, x):
    Bx = B * x
    return D * np.sin(C * np.arctan(Bx - E * (Bx - np.arctan(Bx))))


def _weight(B, C, E, x):
    Bx = B * x
    arg = C * np.arctan(Bx - E * (Bx - np.arctan(Bx)))
    return np.cos(np.clip(arg, -G_ARG_MAX, G_ARG_MAX))


def _combined_fxy(c, Fz, dfz, kappa, alpha, Fx0, Fy0, muy, fade, rbx1, rby1, gvy):
    """Combined-slip forces from the pure-slip ones: ``(Fx, Fy, Gyk, SVyk)`` [N, N, -, N].

    ``c`` the coefficient mapping, ``Fx0``, ``Fy0`` [N] the pure-slip forces at load ``Fz`` [N]
    (``dfz`` its increment), ``muy`` the lateral friction [-], ``fade`` the low-speed factor of
    SVyk.  MF 5.2 and 6.x differ only in the camber terms, which come in as arguments: ``rbx1``,
    ``rby1`` the stiffness factors of the weights Gxa, Gyk (MF 5.2: RBX1, RBY1; MF 6.x: RBX1 + RBX3
    gamma^2, RBY1 + RBY4 gamma^2) and ``gvy`` [rad] the camber of DVyk's RVY3 term (MF 5.2: gamma
    LGAY; MF 6.x: gamma)."""
    Bxa = rbx1 * np.cos(np.arctan(c["RBX2"] * kappa)) * c["LXAL"]
    Cxa = c["RCX1"]
    Exa = np.minimum(c["REX1"] + c["REX2"] * dfz, 1.0)
    SHxa = c["RHX1"]
    Gxa = _weight(Bxa, Cxa, Exa, alpha + SHxa) / _weight(Bxa, Cxa, Exa, SHxa)
    Fx = Gxa * Fx0
    DVyk = muy * Fz * (c["RVY1"] + c["RVY2"] * dfz + c["RVY3"] * gvy) * np.cos(np.arctan(c["RVY4"] * alpha))
    SVyk = DVyk * np.sin(c["RVY5"] * np.arctan(c["RVY6"] * kappa)) * c["LVYKA"] * fade
    SHyk = c["RHY1"] + c["RHY2"] * dfz
    Eyk = np.minimum(c["REY1"] + c["REY2"] * dfz, 1.0)
    Cyk = c["RCY1"]
    Byk = rby1 * np.cos(np.arctan(c["RBY2"] * (alpha - c["RBY3"]))) * c["LYKA"]
    Gyk = _weight(Byk, Cyk, Eyk, kappa + SHyk) / _weight(Byk, Cyk, Eyk, SHyk)
    return Fx, Gyk * Fy0 + SVyk, Gyk, SVyk


def _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a):
    """``(t, Mzr)``: the pneumatic trail [m] at slip angle ``at`` and the residual torque [N m] at
    ``ar`` [rad], each with one factor ``cos_a = cos(alpha)``."""
    t = Dt * np.cos(Ct * np.arctan(Bt * at - Et * (Bt * at - np.arctan(Bt * at)))) * cos_a
    return t, Dr * np.cos(np.arctan(Br * ar)) * cos_a


def ranges(c):
    """The validity ranges of coefficient mapping ``c`` as floats, -inf/+inf where not given:
    ``(FZMIN, FZMAX, KPUMIN, KPUMAX, ALPMIN, ALPMAX, CAMMIN, CAMMAX)`` (SI)."""
    lo, hi = -math.inf, math.inf
    return (c.get("FZMIN", lo), c.get("FZMAX", hi), c.get("KPUMIN", lo), c.get("KPUMAX", hi),
            c.get("ALPMIN", lo), c.get("ALPMAX", hi), c.get("CAMMIN", lo), c.get("CAMMAX", hi))


def limit_flags(c, fz, kappa, alpha, gamma, mirror=False):
    """Bitmask (int array of the broadcast shape) of the inputs outside the validity ranges of
    ``c``: the :mod:`offhighway.tire.limits` bits; 0 where ``fz <= 0``.  ``alpha``, ``gamma`` are
    those of the mounted tyre (``mirror``: compared with the fitted side's ranges negated)."""
    fz, kappa, alpha, gamma = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (fz, kappa, alpha, gamma)))
    if mirror:
        alpha, gamma = -alpha, -gamma
    fzmin, fzmax, kmin, kmax, amin, amax, gmin, gmax = ranges(c)
    loaded = fz > 0.0
    m = np.zeros(fz.shape, dtype=np.int64)
    m |= np.where(fz > fzmax, LIM_FZ_MAX, 0)
    m |= np.where(fz < fzmin, LIM_FZ_MIN, 0)
    m |= np.where((kappa < kmin) | (kappa > kmax), LIM_KAPPA, 0)
    m |= np.where((alpha < amin) | (alpha > amax), LIM_ALPHA, 0)
    m |= np.where((gamma < gmin) | (gamma > gmax), LIM_GAMMA, 0)
    return np.where(loaded, m, 0)


def _limited_inputs(c, fz, kappa, alpha, gamma, mirror, limit):
    """The broadcast inputs as the equations see them: ``(loaded, Fz, Fz_mz, kappa, alpha, gamma)``.

    ``loaded`` where ``fz > 0``; ``Fz`` [N] the load (0 when lifted); ``Fz_mz`` [N] the load of the
    trail and the residual torque; ``alpha``, ``gamma`` [rad] negated for the ``mirror`` tyre; with
    ``limit`` the inputs limited to the validity ranges of ``c`` (:mod:`offhighway.tire.limits`: FZMAX
    caps Fz, FZMIN floors only Fz_mz)."""
    if mirror:
        alpha, gamma = -alpha, -gamma
    loaded = fz > 0.0
    Fz = np.where(loaded, fz, 0.0)
    Fz_mz = Fz
    if limit:
        fzmin, fzmax, kmin, kmax, amin, amax, gmin, gmax = ranges(c)
        Fz = np.minimum(Fz, fzmax)
        Fz_mz = np.where(loaded & (Fz < fzmin), fzmin, Fz)
        kappa = np.clip(kappa, kmin, kmax)
        alpha = np.clip(alpha, amin, amax)
        gamma = np.clip(gamma, gmin, gmax)
    return loaded, Fz, Fz_mz, kappa, alpha, gamma


def _finish(Fx, Fy, Mx, My, Mz, loaded, use_fx, use_fy, mirror):
    """The raw outputs zeroed where not ``loaded`` and for the groups switched off (``use_fx``: Fx,
    My; ``use_fy``: Fy, Mx, Mz), then Fy, Mx, Mz negated for the ``mirror`` tyre."""
    zx = loaded & bool(use_fx)
    zy = loaded & bool(use_fy)
    Fx = np.where(zx, Fx, 0.0)
    My = np.where(zx, My, 0.0)
    Fy = np.where(zy, Fy, 0.0)
    Mx = np.where(zy, Mx, 0.0)
    Mz = np.where(zy, Mz, 0.0)
    if mirror:
        Fy, Mx, Mz = -Fy, -Mx, -Mz
    return Fx, Fy, Mx, My, Mz


def forces(c, fz, kappa, alpha, gamma, vx=None, mu=1.0, combined=True, mirror=False,
           use_fx=True, use_fy=True, limit=True, pressure=None):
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
        from . import mf6
        return mf6.forces(c, fz, kappa, alpha, gamma, vx=vx, mu=mu, combined=combined, mirror=mirror,
                          use_fx=use_fx, use_fy=use_fy, limit=limit, pressure=pressure)
    g = lambda n: c[n]  # noqa: E731  (short accessor)
    V0 = g("LONGVL")
    fz_in, kappa, alpha, gamma, mu, vx_arr = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (fz, kappa, alpha, gamma, mu, V0 if vx is None else vx)))
    loaded, Fz, Fz_mz, kappa, alpha, gamma = _limited_inputs(c, fz_in, kappa, alpha, gamma, mirror, limit)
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
    mux = (g("PDX1") + g("PDX2") * dfz) * (1.0 - g("PDX3") * gx ** 2) * LMUX
    Dx = mux * Fz
    Ex = np.minimum((g("PEX1") + g("PEX2") * dfz + g("PEX3") * dfz ** 2) * (1.0 - g("PEX4") * np.sign(kx)) * g("LEX"),
                    1.0)
    Kx = Fz * (g("PKX1") + g("PKX2") * dfz) * np.exp(g("PKX3") * dfz) * g("LKX")
    Bx = Kx / (Cx * Dx + np.where(Cx * Dx >= 0, EPS, -EPS))
    SVx = Fz * (g("PVX1") + g("PVX2") * dfz) * g("LVX") * LMUX * fade
    Fx0 = _mf(Bx, Cx, Dx, Ex, kx) + SVx

    # ---------------------------------------------------------- pure lateral
    gy = gamma * g("LGAY")
    SHy = ((g("PHY1") + g("PHY2") * dfz) * g("LHY") + g("PHY3") * gy) * fade
    ay = alpha + SHy
    Cy = g("PCY1") * g("LCY")
    muy = (g("PDY1") + g("PDY2") * dfz) * (1.0 - g("PDY3") * gy ** 2) * LMUY
    Dy = muy * Fz
    Ey = np.minimum((g("PEY1") + g("PEY2") * dfz) * (1.0 - (g("PEY3") + g("PEY4") * gy) * np.sign(ay)) * g("LEY"), 1.0)
    Kya = (g("PKY1") * Fz0 * np.sin(2.0 * np.arctan(Fz / (g("PKY2") * Fz0 + EPS)))
           * (1.0 - g("PKY3") * np.abs(gy)) * g("LKY"))
    By = Kya / (Cy * Dy + np.where(Cy * Dy >= 0, EPS, -EPS))
    SVy = Fz * ((g("PVY1") + g("PVY2") * dfz) * g("LVY") + (g("PVY3") + g("PVY4") * dfz) * gy) * LMUY * fade
    Fy0 = _mf(By, Cy, Dy, Ey, ay) + SVy

    # ---------------------------------------------------------- aligning (pure parts)
    gz = gamma * g("LGAZ")
    SHt = g("QHZ1") + g("QHZ2") * dfz + (g("QHZ3") + g("QHZ4") * dfz) * gz
    Kya_s = Kya + np.where(Kya >= 0, EPS, -EPS)
    SHf = SHy + SVy / Kya_s
    at = alpha + SHt
    ar = alpha + SHf
    Bt = (g("QBZ1") + g("QBZ2") * dfz + g("QBZ3") * dfz ** 2) * (1.0 + g("QBZ4") * gz + g("QBZ5") * np.abs(gz)) \
        * g("LKY") / LMUYs
    Ct = g("QCZ1")
    Dt = Fz_mz * (g("QDZ1") + g("QDZ2") * dfz) * (1.0 + g("QDZ3") * gz + g("QDZ4") * gz ** 2) * (R0 / Fz0) * g("LTR")
    Et = np.minimum((g("QEZ1") + g("QEZ2") * dfz + g("QEZ3") * dfz ** 2)
                    * (1.0 + (g("QEZ4") + g("QEZ5") * gz) * (2.0 / np.pi) * np.arctan(Bt * Ct * at)), 1.0)
    Br = g("QBZ9") * g("LKY") / LMUYs + g("QBZ10") * By * Cy
    Dr = Fz_mz * ((g("QDZ6") + g("QDZ7") * dfz) * g("LRES") + (g("QDZ8") + g("QDZ9") * dfz) * gz) * R0 * LMUY * fade
    cos_a = np.cos(alpha)

    if combined:
        Fx, Fy, _Gyk, SVyk = _combined_fxy(c, Fz, dfz, kappa, alpha, Fx0, Fy0, muy, fade, g("RBX1"), g("RBY1"), gy)
        r2 = (Kx / Kya_s) ** 2 * kappa ** 2
        at_eq = np.sqrt(at ** 2 + r2) * np.sign(at)
        ar_eq = np.sqrt(ar ** 2 + r2) * np.sign(ar)
        s = (g("SSZ1") + g("SSZ2") * (Fy / Fz0) + (g("SSZ3") + g("SSZ4") * dfz) * gz) * R0 * g("LS")
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at_eq, ar_eq, cos_a)
        Mz = -t * (Fy - SVyk) + Mzr + s * Fx
    else:
        Fx, Fy = Fx0, Fy0
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a)
        Mz = -t * Fy0 + Mzr

    Mx = R0 * Fz * (g("QSX1") * g("LVMX") - g("QSX2") * gamma + g("QSX3") * Fy / Fz0) * g("LMX")
    vr = vx_arr / V0
    My = -vsign * R0 * Fz * (g("QSY1") + g("QSY2") * Fx / Fz0 + g("QSY3") * np.abs(vr) + g("QSY4") * vr ** 4) * g("LMY")

    return _finish(Fx, Fy, Mx, My, Mz, loaded, use_fx, use_fy, mirror)


def slip_stiffnesses(c, fz, gamma=0.0):
    """(Kx [N/-], Kya [N/rad]) of the pure-slip curves at load ``fz`` [N], camber ``gamma`` [rad]."""
    Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    Fz0 = c["FNOMIN"] * c["LFZO"]
    dfz = (Fz - Fz0) / Fz0
    Kx = Fz * (c["PKX1"] + c["PKX2"] * dfz) * np.exp(c["PKX3"] * dfz) * c["LKX"]
    gy = np.asarray(gamma, dtype=float) * c["LGAY"]
    Kya = (c["PKY1"] * Fz0 * np.sin(2.0 * np.arctan(Fz / (c["PKY2"] * Fz0 + EPS)))
           * (1.0 - c["PKY3"] * np.abs(gy)) * c["LKY"])
    return Kx, Kya


def peak_factors(c, fz, gamma=0.0, mu=1.0):
    """(Dx, Dy) [N]: the peak factors of the pure-slip curves (without vertical shifts)."""
    Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    Fz0 = c["FNOMIN"] * c["LFZO"]
    dfz = (Fz - Fz0) / Fz0
    gx = np.asarray(gamma, dtype=float) * c["LGAX"]
    gy = np.asarray(gamma, dtype=float) * c["LGAY"]
    Dx = (c["PDX1"] + c["PDX2"] * dfz) * (1.0 - c["PDX3"] * gx ** 2) * c["LMUX"] * mu * Fz
    Dy = (c["PDY1"] + c["PDY2"] * dfz) * (1.0 - c["PDY3"] * gy ** 2) * c["LMUY"] * mu * Fz
    return Dx, Dy
