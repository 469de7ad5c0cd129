"""Compiled Magic Formula 5.2 and 6.1/6.2 kernel for the real-time model's inner loop.

The same equations as :func:`offhighway.tire.mf52.forces` and, for a pack whose ``MFVER`` slot is
61 or 62, :func:`offhighway.tire.mf6.forces` (see there for axes and signs; the 6.x part is
:func:`_mf6_core`, at the inflation pressure in the pack's ``PRES`` slot), written as scalar plain
Python with :mod:`math` and compiled with
numba (``NUMBA_DISABLE_JIT=1`` runs it uncompiled; ``mf_eval.py_func`` is the
uncompiled top level).

Interface: a flat float64 parameter array ``p`` from
:func:`offhighway.tire.pack_params` (layout :data:`offhighway.tire.coefficients.PACK_NAMES`,
per wheel: it carries the wheel's mirroring and USE_MODE flags) and scalar inputs

    mf_eval(p, fz, kappa, alpha, gamma, vx, mu, combined) -> (Fx, Fy, Mx, My, Mz)

``fz`` [N], ``kappa`` [-], ``alpha``/``gamma`` [rad], ``vx`` [m/s], ``mu`` road
friction scaling [-], ``combined`` 1 (combined slip) or 0 (pure slip).  The inputs are limited
to the file's validity ranges packed in ``p`` when its ``LIMIT`` slot is 1 (the rules:
:mod:`offhighway.tire.limits`); :func:`mf_eval_flags` also returns the bitmask of the inputs
that were outside them.  :func:`mf_eval4` evaluates four wheels into a (4, 5) array,
:func:`mf_batch` a vector of inputs, :func:`relaxation_rhs` gives the slip-state derivatives.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

from .._atan import atan_poly
from .._numba import NO_REFCOUNT, njit, njit_default
from .coefficients import INDEX
from .limits import LIM_ALPHA, LIM_FZ_MAX, LIM_FZ_MIN, LIM_GAMMA, LIM_KAPPA

if TYPE_CHECKING:
    from ._types import FloatArray

# the packed array's index of each coefficient the kernel reads, ``_NAME = INDEX["NAME"]``: module
# globals, so that numba compiles them in as constants
_FZ0 = INDEX["FZ0"]
_R0 = INDEX["R0"]
_V0 = INDEX["V0"]
_VXLOW = INDEX["VXLOW"]
_USE_FX = INDEX["USE_FX"]
_USE_FY = INDEX["USE_FY"]
_MIRROR = INDEX["MIRROR"]
_LIMIT = INDEX["LIMIT"]
_KPUMIN = INDEX["KPUMIN"]
_KPUMAX = INDEX["KPUMAX"]
_ALPMIN = INDEX["ALPMIN"]
_ALPMAX = INDEX["ALPMAX"]
_CAMMIN = INDEX["CAMMIN"]
_CAMMAX = INDEX["CAMMAX"]
_FZMIN = INDEX["FZMIN"]
_FZMAX = INDEX["FZMAX"]
_MFVER = INDEX["MFVER"]
_PRES = INDEX["PRES"]
_NOMPRES = INDEX["NOMPRES"]
_PRESMIN = INDEX["PRESMIN"]
_PRESMAX = INDEX["PRESMAX"]
_LONGITUDINAL_STIFFNESS = INDEX["LONGITUDINAL_STIFFNESS"]
_LATERAL_STIFFNESS = INDEX["LATERAL_STIFFNESS"]
_LFZO = INDEX["LFZO"]
_LCX = INDEX["LCX"]
_LMUX = INDEX["LMUX"]
_LEX = INDEX["LEX"]
_LKX = INDEX["LKX"]
_LHX = INDEX["LHX"]
_LVX = INDEX["LVX"]
_LGAX = INDEX["LGAX"]
_LCY = INDEX["LCY"]
_LMUY = INDEX["LMUY"]
_LEY = INDEX["LEY"]
_LKY = INDEX["LKY"]
_LHY = INDEX["LHY"]
_LVY = INDEX["LVY"]
_LGAY = INDEX["LGAY"]
_LTR = INDEX["LTR"]
_LRES = INDEX["LRES"]
_LGAZ = INDEX["LGAZ"]
_LXAL = INDEX["LXAL"]
_LYKA = INDEX["LYKA"]
_LVYKA = INDEX["LVYKA"]
_LS = INDEX["LS"]
_LSGKP = INDEX["LSGKP"]
_LSGAL = INDEX["LSGAL"]
_LMX = INDEX["LMX"]
_LVMX = INDEX["LVMX"]
_LMY = INDEX["LMY"]
_PCX1 = INDEX["PCX1"]
_PDX1 = INDEX["PDX1"]
_PDX2 = INDEX["PDX2"]
_PDX3 = INDEX["PDX3"]
_PEX1 = INDEX["PEX1"]
_PEX2 = INDEX["PEX2"]
_PEX3 = INDEX["PEX3"]
_PEX4 = INDEX["PEX4"]
_PKX1 = INDEX["PKX1"]
_PKX2 = INDEX["PKX2"]
_PKX3 = INDEX["PKX3"]
_PHX1 = INDEX["PHX1"]
_PHX2 = INDEX["PHX2"]
_PVX1 = INDEX["PVX1"]
_PVX2 = INDEX["PVX2"]
_RBX1 = INDEX["RBX1"]
_RBX2 = INDEX["RBX2"]
_RCX1 = INDEX["RCX1"]
_REX1 = INDEX["REX1"]
_REX2 = INDEX["REX2"]
_RHX1 = INDEX["RHX1"]
_PTX1 = INDEX["PTX1"]
_PTX2 = INDEX["PTX2"]
_PTX3 = INDEX["PTX3"]
_QSX1 = INDEX["QSX1"]
_QSX2 = INDEX["QSX2"]
_QSX3 = INDEX["QSX3"]
_PCY1 = INDEX["PCY1"]
_PDY1 = INDEX["PDY1"]
_PDY2 = INDEX["PDY2"]
_PDY3 = INDEX["PDY3"]
_PEY1 = INDEX["PEY1"]
_PEY2 = INDEX["PEY2"]
_PEY3 = INDEX["PEY3"]
_PEY4 = INDEX["PEY4"]
_PKY1 = INDEX["PKY1"]
_PKY2 = INDEX["PKY2"]
_PKY3 = INDEX["PKY3"]
_PHY1 = INDEX["PHY1"]
_PHY2 = INDEX["PHY2"]
_PHY3 = INDEX["PHY3"]
_PVY1 = INDEX["PVY1"]
_PVY2 = INDEX["PVY2"]
_PVY3 = INDEX["PVY3"]
_PVY4 = INDEX["PVY4"]
_RBY1 = INDEX["RBY1"]
_RBY2 = INDEX["RBY2"]
_RBY3 = INDEX["RBY3"]
_RCY1 = INDEX["RCY1"]
_REY1 = INDEX["REY1"]
_REY2 = INDEX["REY2"]
_RHY1 = INDEX["RHY1"]
_RHY2 = INDEX["RHY2"]
_RVY1 = INDEX["RVY1"]
_RVY2 = INDEX["RVY2"]
_RVY3 = INDEX["RVY3"]
_RVY4 = INDEX["RVY4"]
_RVY5 = INDEX["RVY5"]
_RVY6 = INDEX["RVY6"]
_PTY1 = INDEX["PTY1"]
_PTY2 = INDEX["PTY2"]
_QSY1 = INDEX["QSY1"]
_QSY2 = INDEX["QSY2"]
_QSY3 = INDEX["QSY3"]
_QSY4 = INDEX["QSY4"]
_QBZ1 = INDEX["QBZ1"]
_QBZ2 = INDEX["QBZ2"]
_QBZ3 = INDEX["QBZ3"]
_QBZ4 = INDEX["QBZ4"]
_QBZ5 = INDEX["QBZ5"]
_QBZ9 = INDEX["QBZ9"]
_QBZ10 = INDEX["QBZ10"]
_QCZ1 = INDEX["QCZ1"]
_QDZ1 = INDEX["QDZ1"]
_QDZ2 = INDEX["QDZ2"]
_QDZ3 = INDEX["QDZ3"]
_QDZ4 = INDEX["QDZ4"]
_QDZ6 = INDEX["QDZ6"]
_QDZ7 = INDEX["QDZ7"]
_QDZ8 = INDEX["QDZ8"]
_QDZ9 = INDEX["QDZ9"]
_QEZ1 = INDEX["QEZ1"]
_QEZ2 = INDEX["QEZ2"]
_QEZ3 = INDEX["QEZ3"]
_QEZ4 = INDEX["QEZ4"]
_QEZ5 = INDEX["QEZ5"]
_QHZ1 = INDEX["QHZ1"]
_QHZ2 = INDEX["QHZ2"]
_QHZ3 = INDEX["QHZ3"]
_QHZ4 = INDEX["QHZ4"]
_SSZ1 = INDEX["SSZ1"]
_SSZ2 = INDEX["SSZ2"]
_SSZ3 = INDEX["SSZ3"]
_SSZ4 = INDEX["SSZ4"]
_LKYC = INDEX["LKYC"]
_LKZC = INDEX["LKZC"]
_PPX1 = INDEX["PPX1"]
_PPX2 = INDEX["PPX2"]
_PPX3 = INDEX["PPX3"]
_PPX4 = INDEX["PPX4"]
_RBX3 = INDEX["RBX3"]
_QSX4 = INDEX["QSX4"]
_QSX5 = INDEX["QSX5"]
_QSX6 = INDEX["QSX6"]
_QSX7 = INDEX["QSX7"]
_QSX8 = INDEX["QSX8"]
_QSX9 = INDEX["QSX9"]
_QSX10 = INDEX["QSX10"]
_QSX11 = INDEX["QSX11"]
_QSX12 = INDEX["QSX12"]
_QSX13 = INDEX["QSX13"]
_QSX14 = INDEX["QSX14"]
_PPMX1 = INDEX["PPMX1"]
_PEY5 = INDEX["PEY5"]
_PKY4 = INDEX["PKY4"]
_PKY5 = INDEX["PKY5"]
_PKY6 = INDEX["PKY6"]
_PKY7 = INDEX["PKY7"]
_PPY1 = INDEX["PPY1"]
_PPY2 = INDEX["PPY2"]
_PPY3 = INDEX["PPY3"]
_PPY4 = INDEX["PPY4"]
_PPY5 = INDEX["PPY5"]
_RBY4 = INDEX["RBY4"]
_QSY5 = INDEX["QSY5"]
_QSY6 = INDEX["QSY6"]
_QSY7 = INDEX["QSY7"]
_QSY8 = INDEX["QSY8"]
_QDZ10 = INDEX["QDZ10"]
_QDZ11 = INDEX["QDZ11"]
_PPZ1 = INDEX["PPZ1"]
_PPZ2 = INDEX["PPZ2"]
_PCFX1 = INDEX["PCFX1"]
_PCFX2 = INDEX["PCFX2"]
_PCFX3 = INDEX["PCFX3"]
_PCFY1 = INDEX["PCFY1"]
_PCFY2 = INDEX["PCFY2"]
_PCFY3 = INDEX["PCFY3"]

EPS = 1e-9
G_ARG_MAX = 0.5 * math.pi * (1.0 - 1e-6)
#: cos(G_ARG_MAX): the smallest combined-slip weighting factor
G_MIN = math.cos(G_ARG_MAX)
HALF_PI = 0.5 * math.pi
#: smallest relaxation length [m] used (a file with zero PTX*/PTY*, or a lifted wheel)
SIGMA_MIN = 0.02
# the limit bits as floats (the mask travels in float tuples and arrays)
_B_FZ_MAX, _B_FZ_MIN, _B_KAPPA = float(LIM_FZ_MAX), float(LIM_FZ_MIN), float(LIM_KAPPA)
_B_ALPHA, _B_GAMMA = float(LIM_ALPHA), float(LIM_GAMMA)


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def _sgn(x: float) -> float:
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def _weight(B: float, C: float, E: float, x: float) -> float:
    """cos(C atan(Bx - E (Bx - atan Bx))), the argument clamped to +-G_ARG_MAX.  For C = 1 (the
    usual RCX1, RCY1) it is evaluated as 1/sqrt(1 + y^2) = cos(atan y), floored at G_MIN -- the same
    value, without an atan and a cos."""
    Bx = B * x
    y = Bx - E * (Bx - atan_poly(Bx))
    if C == 1.0:
        w = 1.0 / math.sqrt(1.0 + y * y)
        return G_MIN if w < G_MIN else w  # (a NaN passes on, as cos(NaN) would)
    arg = C * atan_poly(y)
    if arg > G_ARG_MAX:
        arg = G_ARG_MAX
    elif arg < -G_ARG_MAX:
        arg = -G_ARG_MAX
    return math.cos(arg)


# The helpers below, shared by the MF 5.2 and 6.x paths, are inlined by numba (inline="always") so
# that each caller is optimised as one function: under the "reassoc"/"contract" fastmath flags a
# separately compiled call lets LLVM regroup the caller's arithmetic differently, which changes the
# last bits of Fy and Mz.
@njit(cache=True, inline="always", error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def _combined_fxy(
    p: FloatArray,
    Fz: float,
    dfz: float,
    kappa: float,
    alpha: float,
    Fx0: float,
    Fy0: float,
    muy: float,
    fade: float,
    rbx1: float,
    rby1: float,
    gvy: float,
) -> tuple[float, float, float, float]:
    """Combined-slip forces from the pure-slip ones: ``(Fx, Fy, Gyk, SVyk)`` [N, N, -, N].

    ``Fx0``, ``Fy0`` [N] the pure-slip forces at load ``Fz`` [N] (``dfz`` [-] its normalised
    increment) and slips ``kappa`` [-], ``alpha`` [rad]; ``muy`` the lateral friction [-], ``fade``
    [-] the low-speed factor of SVyk.  The versions differ only in
    the camber terms, which come in as arguments: ``rbx1``, ``rby1`` the stiffness factors of the
    weights Gxa, Gyk (MF 5.2: RBX1, RBY1; MF 6.x: RBX1 + RBX3 gamma^2, RBY1 + RBY4 gamma^2) and
    ``gvy`` [rad] the camber of DVyk's RVY3 term (MF 5.2: gamma LGAY; MF 6.x: gamma)."""
    t1 = p[_RBX2] * kappa
    Bxa = rbx1 / math.sqrt(1.0 + t1 * t1) * p[_LXAL]  # cos(atan(x)) = 1/sqrt(1+x^2)
    Cxa = p[_RCX1]
    Exa = p[_REX1] + p[_REX2] * dfz
    if Exa > 1.0:
        Exa = 1.0
    SHxa = p[_RHX1]
    Gxa = _weight(Bxa, Cxa, Exa, alpha + SHxa)
    if SHxa != 0.0:
        Gxa = Gxa / _weight(Bxa, Cxa, Exa, SHxa)
    Fx = Gxa * Fx0

    t1 = p[_RVY4] * alpha
    DVyk = muy * Fz * (p[_RVY1] + p[_RVY2] * dfz + p[_RVY3] * gvy) / math.sqrt(1.0 + t1 * t1)
    SVyk = 0.0
    if DVyk != 0.0:
        SVyk = DVyk * math.sin(p[_RVY5] * atan_poly(p[_RVY6] * kappa)) * p[_LVYKA] * fade
    SHyk = p[_RHY1] + p[_RHY2] * dfz
    Eyk = p[_REY1] + p[_REY2] * dfz
    if Eyk > 1.0:
        Eyk = 1.0
    Cyk = p[_RCY1]
    t1 = p[_RBY2] * (alpha - p[_RBY3])
    Byk = rby1 / math.sqrt(1.0 + t1 * t1) * p[_LYKA]
    Gyk = _weight(Byk, Cyk, Eyk, kappa + SHyk)
    if SHyk != 0.0:
        Gyk = Gyk / _weight(Byk, Cyk, Eyk, SHyk)
    Fy = Gyk * Fy0 + SVyk
    return Fx, Fy, Gyk, SVyk


@njit(cache=True, inline="always", error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def _alpha_eq(q: float, kappa: float, at: float, ar: float) -> tuple[float, float]:
    """The equivalent slip angles [rad] of combined-slip Mz, ``sqrt(a^2 + (q kappa)^2) sgn(a)`` of
    ``at`` (trail) and ``ar`` (residual torque) [rad], at slip ratio ``kappa`` [-];
    ``q = Kx / Kya`` [rad]."""
    r2 = q * q * kappa * kappa
    return math.sqrt(at * at + r2) * _sgn(at), math.sqrt(ar * ar + r2) * _sgn(ar)


@njit(cache=True, inline="always", error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def _trail_residual(
    Bt: float, Ct: float, Dt: float, Et: float, Br: float, Dr: float, at: float, ar: float, cos_a: float
) -> tuple[float, float]:
    """``(t, Mzr)``: the pneumatic trail [m] at slip angle ``at`` and the residual torque [N m] at
    ``ar`` [rad], each with one factor ``cos_a = cos(alpha)`` [-]; ``Dt`` [m] and ``Dr`` [N m] the
    peaks, ``Bt``, ``Ct``, ``Et``, ``Br`` the shape factors [-]."""
    t1 = Bt * at
    t = Dt * math.cos(Ct * atan_poly(t1 - Et * (t1 - atan_poly(t1)))) * cos_a
    t1 = Br * ar
    return t, Dr / math.sqrt(1.0 + t1 * t1) * cos_a


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def mf_eval(
    p: FloatArray, fz: float, kappa: float, alpha: float, gamma: float, vx: float, mu: float, combined: int
) -> tuple[float, float, float, float, float]:
    """Fx, Fy, Mx, My, Mz [N, N m] of one tyre (W-axis system); see the module docstring."""
    fx, fy, mx, my, mz, _mask = mf_eval_flags(p, fz, kappa, alpha, gamma, vx, mu, combined)
    return fx, fy, mx, my, mz


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def mf_eval_flags(
    p: FloatArray, fz: float, kappa: float, alpha: float, gamma: float, vx: float, mu: float, combined: int
) -> tuple[float, float, float, float, float, float]:
    """:func:`mf_eval` plus the bitmask (a float) of the inputs outside the validity ranges
    (:mod:`offhighway.tire.limits` bits; 0 on lift-off): ``(Fx, Fy, Mx, My, Mz, mask)``."""
    if fz <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if p[_MIRROR] != 0.0:
        alpha = -alpha
        gamma = -gamma
    # validity ranges (the fitted side's; +-inf where the file gives none)
    limit = p[_LIMIT] != 0.0
    mask = 0.0
    Fz = fz
    if Fz > p[_FZMAX]:
        mask += _B_FZ_MAX
        if limit:
            Fz = p[_FZMAX]
    Fz_mz = Fz  # the load of the trail and the residual torque
    if Fz < p[_FZMIN]:
        mask += _B_FZ_MIN
        if limit:
            Fz_mz = p[_FZMIN]
    if kappa < p[_KPUMIN] or kappa > p[_KPUMAX]:
        mask += _B_KAPPA
        if limit:
            kappa = p[_KPUMIN] if kappa < p[_KPUMIN] else p[_KPUMAX]
    if alpha < p[_ALPMIN] or alpha > p[_ALPMAX]:
        mask += _B_ALPHA
        if limit:
            alpha = p[_ALPMIN] if alpha < p[_ALPMIN] else p[_ALPMAX]
    if gamma < p[_CAMMIN] or gamma > p[_CAMMAX]:
        mask += _B_GAMMA
        if limit:
            gamma = p[_CAMMIN] if gamma < p[_CAMMIN] else p[_CAMMAX]
    Fz0 = p[_FZ0]
    R0 = p[_R0]
    dfz = (Fz - Fz0) / Fz0
    # low-speed fade and smooth sign
    vxlow = p[_VXLOW]
    if vxlow < EPS:
        vxlow = EPS
    r = vx / vxlow
    if r > 1.0:
        r = 1.0
    elif r < -1.0:
        r = -1.0
    if r >= 1.0:
        fade = 1.0
        vsign = 1.0
    elif r <= -1.0:
        fade = 1.0
        vsign = -1.0
    else:
        fade = 0.5 * (1.0 - math.cos(math.pi * abs(r)))
        vsign = math.sin(HALF_PI * r)
    if p[_MFVER] != 0.0:
        Fx, Fy, Mx, My, Mz = _mf6_core(p, Fz, Fz_mz, kappa, alpha, gamma, vx, mu, combined, fade, vsign, limit)
        return _finish(p, Fx, Fy, Mx, My, Mz, mask)
    LMUX = p[_LMUX] * mu
    LMUY = p[_LMUY] * mu
    LMUYs = LMUY if LMUY > EPS else EPS

    # pure longitudinal
    gx = gamma * p[_LGAX]
    SHx = (p[_PHX1] + p[_PHX2] * dfz) * p[_LHX] * fade
    kx = kappa + SHx
    Cx = p[_PCX1] * p[_LCX]
    mux = (p[_PDX1] + p[_PDX2] * dfz) * (1.0 - p[_PDX3] * gx * gx) * LMUX
    Dx = mux * Fz
    Ex = (p[_PEX1] + p[_PEX2] * dfz + p[_PEX3] * dfz * dfz) * (1.0 - p[_PEX4] * _sgn(kx)) * p[_LEX]
    if Ex > 1.0:
        Ex = 1.0
    Kx = Fz * (p[_PKX1] + p[_PKX2] * dfz) * p[_LKX]
    if p[_PKX3] != 0.0:
        Kx *= math.exp(p[_PKX3] * dfz)
    CD = Cx * Dx
    Bx = Kx / (CD + (EPS if CD >= 0.0 else -EPS))
    SVx = Fz * (p[_PVX1] + p[_PVX2] * dfz) * p[_LVX] * LMUX * fade
    t1 = Bx * kx
    Fx0 = Dx * math.sin(Cx * atan_poly(t1 - Ex * (t1 - atan_poly(t1)))) + SVx

    # pure lateral
    gy = gamma * p[_LGAY]
    SHy = ((p[_PHY1] + p[_PHY2] * dfz) * p[_LHY] + p[_PHY3] * gy) * fade
    ay = alpha + SHy
    Cy = p[_PCY1] * p[_LCY]
    muy = (p[_PDY1] + p[_PDY2] * dfz) * (1.0 - p[_PDY3] * gy * gy) * LMUY
    Dy = muy * Fz
    Ey = (p[_PEY1] + p[_PEY2] * dfz) * (1.0 - (p[_PEY3] + p[_PEY4] * gy) * _sgn(ay)) * p[_LEY]
    if Ey > 1.0:
        Ey = 1.0
    u = Fz / (p[_PKY2] * Fz0 + EPS)
    Kya = p[_PKY1] * Fz0 * (2.0 * u / (1.0 + u * u)) * (1.0 - p[_PKY3] * abs(gy)) * p[_LKY]  # sin(2 atan u)
    CD = Cy * Dy
    By = Kya / (CD + (EPS if CD >= 0.0 else -EPS))
    SVy = Fz * ((p[_PVY1] + p[_PVY2] * dfz) * p[_LVY] + (p[_PVY3] + p[_PVY4] * dfz) * gy) * LMUY * fade
    t1 = By * ay
    Fy0 = Dy * math.sin(Cy * atan_poly(t1 - Ey * (t1 - atan_poly(t1)))) + SVy

    # aligning, pure parts
    gz = gamma * p[_LGAZ]
    SHt = p[_QHZ1] + p[_QHZ2] * dfz + (p[_QHZ3] + p[_QHZ4] * dfz) * gz
    Kya_s = Kya + (EPS if Kya >= 0.0 else -EPS)
    SHf = SHy + SVy / Kya_s
    at = alpha + SHt
    ar = alpha + SHf
    Bt = (
        (p[_QBZ1] + p[_QBZ2] * dfz + p[_QBZ3] * dfz * dfz)
        * (1.0 + p[_QBZ4] * gz + p[_QBZ5] * abs(gz))
        * p[_LKY]
        / LMUYs
    )
    Ct = p[_QCZ1]
    Dt = Fz_mz * (p[_QDZ1] + p[_QDZ2] * dfz) * (1.0 + p[_QDZ3] * gz + p[_QDZ4] * gz * gz) * (R0 / Fz0) * p[_LTR]
    Et = p[_QEZ1] + p[_QEZ2] * dfz + p[_QEZ3] * dfz * dfz
    t1 = p[_QEZ4] + p[_QEZ5] * gz
    if t1 != 0.0:
        Et *= 1.0 + t1 * (2.0 / math.pi) * atan_poly(Bt * Ct * at)
    if Et > 1.0:
        Et = 1.0
    Br = p[_QBZ9] * p[_LKY] / LMUYs + p[_QBZ10] * By * Cy
    Dr = Fz_mz * ((p[_QDZ6] + p[_QDZ7] * dfz) * p[_LRES] + (p[_QDZ8] + p[_QDZ9] * dfz) * gz) * R0 * LMUY * fade
    cos_a = math.cos(alpha)

    if combined != 0:
        Fx, Fy, _Gyk, SVyk = _combined_fxy(p, Fz, dfz, kappa, alpha, Fx0, Fy0, muy, fade, p[_RBX1], p[_RBY1], gy)
        at_eq, ar_eq = _alpha_eq(Kx / Kya_s, kappa, at, ar)
        s = (p[_SSZ1] + p[_SSZ2] * (Fy / Fz0) + (p[_SSZ3] + p[_SSZ4] * dfz) * gz) * R0 * p[_LS]
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at_eq, ar_eq, cos_a)
        Mz = -t * (Fy - SVyk) + Mzr + s * Fx
    else:
        Fx = Fx0
        Fy = Fy0
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a)
        Mz = -t * Fy0 + Mzr

    Mx = R0 * Fz * (p[_QSX1] * p[_LVMX] - p[_QSX2] * gamma + p[_QSX3] * Fy / Fz0) * p[_LMX]
    vr = vx / p[_V0]
    vr2 = vr * vr
    My = -vsign * R0 * Fz * (p[_QSY1] + p[_QSY2] * Fx / Fz0 + p[_QSY3] * abs(vr) + p[_QSY4] * vr2 * vr2) * p[_LMY]
    return _finish(p, Fx, Fy, Mx, My, Mz, mask)


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _finish(
    p: FloatArray, Fx: float, Fy: float, Mx: float, My: float, Mz: float, mask: float
) -> tuple[float, float, float, float, float, float]:
    """The USE_MODE groups and the mirroring applied to raw outputs; returns them with ``mask``."""
    if p[_USE_FX] == 0.0:
        Fx = 0.0
        My = 0.0
    if p[_USE_FY] == 0.0:
        Fy = 0.0
        Mx = 0.0
        Mz = 0.0
    if p[_MIRROR] != 0.0:
        Fy = -Fy
        Mx = -Mx
        Mz = -Mz
    return Fx, Fy, Mx, My, Mz, mask


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def pressure_dpi(p: FloatArray, limit: bool) -> tuple[float, float]:
    """(dpi, pressure [Pa]) of the pack: the ``PRES`` slot, clipped to [PRESMIN, PRESMAX] when
    ``limit``; ``dpi = (p - NOMPRES)/NOMPRES``, 0 where the file gives no NOMPRES."""
    pres = p[_PRES]
    if limit:
        if pres < p[_PRESMIN]:
            pres = p[_PRESMIN]
        elif pres > p[_PRESMAX]:
            pres = p[_PRESMAX]
    pi0 = p[_NOMPRES]
    if pi0 > 0.0:
        return (pres - pi0) / pi0, pres
    return 0.0, pres


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _kya6(p: FloatArray, Fz: float, dpi: float, g: float) -> float:
    """MF 6.x cornering stiffness Kya [N/rad] at load ``Fz`` [N], camber ``g`` [rad] (4.E25)."""
    Fz0 = p[_FZ0]
    u = Fz / ((p[_PKY2] + p[_PKY5] * g * g) * (1.0 + p[_PPY2] * dpi) * Fz0 + EPS)
    kya: float = (
        p[_PKY1]
        * Fz0
        * (1.0 + p[_PPY1] * dpi)
        * (1.0 - p[_PKY3] * abs(g))
        * math.sin(p[_PKY4] * atan_poly(u))
        * p[_LKY]
    )
    return kya


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _fy0_6(
    p: FloatArray, Fz: float, dfz: float, dpi: float, alpha: float, g: float, LMUY: float, fade: float
) -> tuple[float, float, float, float, float, float, float]:
    """MF 6.x pure lateral force at camber ``g``: (Fy0, Kya, By, Cy, muy, SHy, SVy) (4.E19-4.E30)."""
    Kya = _kya6(p, Fz, dpi, g)
    Kyg0 = Fz * (p[_PKY6] + p[_PKY7] * dfz) * (1.0 + p[_PPY5] * dpi) * p[_LKYC]
    SVyg = Fz * (p[_PVY3] + p[_PVY4] * dfz) * g * p[_LKYC] * LMUY
    Kya_s = Kya + (EPS if Kya >= 0.0 else -EPS)
    SHy = ((p[_PHY1] + p[_PHY2] * dfz) * p[_LHY] + (Kyg0 * g - SVyg) / Kya_s) * fade
    SVy = (Fz * (p[_PVY1] + p[_PVY2] * dfz) * p[_LVY] * LMUY + SVyg) * fade
    ay = alpha + SHy
    Cy = p[_PCY1] * p[_LCY]
    muy = (p[_PDY1] + p[_PDY2] * dfz) * (1.0 + p[_PPY3] * dpi + p[_PPY4] * dpi * dpi) * (1.0 - p[_PDY3] * g * g) * LMUY
    Dy = muy * Fz
    Ey = (p[_PEY1] + p[_PEY2] * dfz) * (1.0 + p[_PEY5] * g * g - (p[_PEY3] + p[_PEY4] * g) * _sgn(ay)) * p[_LEY]
    if Ey > 1.0:
        Ey = 1.0
    CD = Cy * Dy
    By = Kya / (CD + (EPS if CD >= 0.0 else -EPS))
    t1 = By * ay
    Fy0 = Dy * math.sin(Cy * atan_poly(t1 - Ey * (t1 - atan_poly(t1)))) + SVy
    return Fy0, Kya, By, Cy, muy, SHy, SVy


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _mf6_core(
    p: FloatArray,
    Fz: float,
    Fz_mz: float,
    kappa: float,
    alpha: float,
    gamma: float,
    vx: float,
    mu: float,
    combined: int,
    fade: float,
    vsign: float,
    limit: bool,
) -> tuple[float, float, float, float, float]:
    """MF 6.1/6.2 (Fx, Fy, Mx, My, Mz) of inputs already limited and mirrored (see
    :func:`offhighway.tire.mf6.forces` for the equations); the pressure is limited here."""
    dpi, pres = pressure_dpi(p, limit)
    Fz0 = p[_FZ0]
    Fz0n = Fz0 / p[_LFZO]  # FNOMIN, of Mx and My
    R0 = p[_R0]
    dfz = (Fz - Fz0) / Fz0
    g = gamma
    g2 = g * g
    LMUX = p[_LMUX] * mu
    LMUY = p[_LMUY] * mu
    LMUYs = LMUY if LMUY > EPS else EPS

    # pure longitudinal
    SHx = (p[_PHX1] + p[_PHX2] * dfz) * p[_LHX] * fade
    kx = kappa + SHx
    Cx = p[_PCX1] * p[_LCX]
    mux = (p[_PDX1] + p[_PDX2] * dfz) * (1.0 + p[_PPX3] * dpi + p[_PPX4] * dpi * dpi) * (1.0 - p[_PDX3] * g2) * LMUX
    Dx = mux * Fz
    Ex = (p[_PEX1] + p[_PEX2] * dfz + p[_PEX3] * dfz * dfz) * (1.0 - p[_PEX4] * _sgn(kx)) * p[_LEX]
    if Ex > 1.0:
        Ex = 1.0
    Kx = Fz * (p[_PKX1] + p[_PKX2] * dfz) * (1.0 + p[_PPX1] * dpi + p[_PPX2] * dpi * dpi) * p[_LKX]
    if p[_PKX3] != 0.0:
        Kx *= math.exp(p[_PKX3] * dfz)
    CD = Cx * Dx
    Bx = Kx / (CD + (EPS if CD >= 0.0 else -EPS))
    SVx = Fz * (p[_PVX1] + p[_PVX2] * dfz) * p[_LVX] * LMUX * fade
    t1 = Bx * kx
    Fx0 = Dx * math.sin(Cx * atan_poly(t1 - Ex * (t1 - atan_poly(t1)))) + SVx

    # pure lateral, with the camber and without it (the trail part of Mz acts on the latter)
    Fy0, Kya, By, Cy, muy, SHy, SVy = _fy0_6(p, Fz, dfz, dpi, alpha, g, LMUY, fade)
    if g == 0.0:
        Fy0_g0 = Fy0
    else:
        Fy0_g0 = _fy0_6(p, Fz, dfz, dpi, alpha, 0.0, LMUY, fade)[0]

    # aligning, pure parts
    SHt = p[_QHZ1] + p[_QHZ2] * dfz + (p[_QHZ3] + p[_QHZ4] * dfz) * g
    Kya_s = Kya + (EPS if Kya >= 0.0 else -EPS)
    SHf = SHy + SVy / Kya_s
    at = alpha + SHt
    ar = alpha + SHf
    Bt = (p[_QBZ1] + p[_QBZ2] * dfz + p[_QBZ3] * dfz * dfz) * (1.0 + p[_QBZ4] * g + p[_QBZ5] * abs(g)) * p[_LKY] / LMUYs
    Ct = p[_QCZ1]
    Dt = (
        Fz_mz
        * (p[_QDZ1] + p[_QDZ2] * dfz)
        * (1.0 - p[_PPZ1] * dpi)
        * (1.0 + p[_QDZ3] * g + p[_QDZ4] * g2)
        * (R0 / Fz0)
        * p[_LTR]
    )
    Et = p[_QEZ1] + p[_QEZ2] * dfz + p[_QEZ3] * dfz * dfz
    t1 = p[_QEZ4] + p[_QEZ5] * g
    if t1 != 0.0:
        Et *= 1.0 + t1 * (2.0 / math.pi) * atan_poly(Bt * Ct * at)
    if Et > 1.0:
        Et = 1.0
    Br = p[_QBZ9] * p[_LKY] / LMUYs + p[_QBZ10] * By * Cy
    Dr = (
        Fz_mz
        * R0
        * (
            (p[_QDZ6] + p[_QDZ7] * dfz) * p[_LRES]
            + ((p[_QDZ8] + p[_QDZ9] * dfz) * (1.0 + p[_PPZ2] * dpi) + (p[_QDZ10] + p[_QDZ11] * dfz) * abs(g))
            * g
            * p[_LKZC]
        )
        * LMUY
        * fade
    )
    cos_a = math.cos(alpha)

    if combined != 0:
        Fx, Fy, Gyk, _SVyk = _combined_fxy(
            p, Fz, dfz, kappa, alpha, Fx0, Fy0, muy, fade, p[_RBX1] + p[_RBX3] * g2, p[_RBY1] + p[_RBY4] * g2, g
        )
        at_eq, ar_eq = _alpha_eq(Kx / Kya_s, kappa, at, ar)
        s = (p[_SSZ1] + p[_SSZ2] * (Fy / Fz0) + (p[_SSZ3] + p[_SSZ4] * dfz) * g) * R0 * p[_LS]
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at_eq, ar_eq, cos_a)
        Mz = -t * (Gyk * Fy0_g0) + Mzr + s * Fx
    else:
        Fx = Fx0
        Fy = Fy0
        t, Mzr = _trail_residual(Bt, Ct, Dt, Et, Br, Dr, at, ar, cos_a)
        Mz = -t * Fy0_g0 + Mzr

    # overturning moment (QSX1-QSX14, PPMX1) and rolling resistance (QSY1-QSY8)
    fzr = Fz / Fz0n
    fyr = Fy / Fz0n
    ag = abs(g)
    Mx = R0 * Fz * p[_LMX] * (p[_QSX1] * p[_LVMX] - p[_QSX2] * g * (1.0 + p[_PPMX1] * dpi) + p[_QSX3] * fyr)
    if p[_QSX4] != 0.0:
        t1 = p[_QSX6] * fzr
        Mx += (
            R0
            * Fz
            * p[_LMX]
            * p[_QSX4]
            * math.cos(p[_QSX5] * atan_poly(t1 * t1))
            * math.sin(p[_QSX7] * g + p[_QSX8] * atan_poly(p[_QSX9] * fyr))
        )
    if p[_QSX10] != 0.0:
        Mx += R0 * Fz * p[_LMX] * p[_QSX10] * atan_poly(p[_QSX11] * fzr) * g
    Mx += R0 * p[_LMX] * (Fy * (p[_QSX13] + p[_QSX14] * ag) - Fz * p[_QSX12] * g * ag)
    vr = vx / p[_V0]
    vr2 = vr * vr
    scale = fzr if p[_QSY7] == 1.0 else fzr ** p[_QSY7]  # (Fz/FNOMIN)^QSY7 (p/NOMPRES)^QSY8
    if p[_QSY8] != 0.0 and p[_NOMPRES] > 0.0:
        scale *= (pres / p[_NOMPRES]) ** p[_QSY8]
    My = (
        -vsign
        * R0
        * Fz0n
        * p[_LMY]
        * (
            p[_QSY1]
            + p[_QSY2] * Fx / Fz0n
            + p[_QSY3] * abs(vr)
            + p[_QSY4] * vr2 * vr2
            + (p[_QSY5] + p[_QSY6] * fzr) * g2
        )
        * scale
    )
    return Fx, Fy, Mx, My, Mz


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def mf_batch(
    p: FloatArray,
    fz: FloatArray,
    kappa: FloatArray,
    alpha: FloatArray,
    gamma: FloatArray,
    vx: FloatArray,
    mu: FloatArray,
    combined: int,
    out: FloatArray,
) -> FloatArray:
    """Evaluate one tyre ``p`` over 1-D input arrays (same length n) into ``out`` (n, 5)."""
    for i in range(fz.shape[0]):
        fx, fy, mx, my, mz = mf_eval(p, fz[i], kappa[i], alpha[i], gamma[i], vx[i], mu[i], combined)
        out[i, 0] = fx
        out[i, 1] = fy
        out[i, 2] = mx
        out[i, 3] = my
        out[i, 4] = mz
    return out


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def mf_eval4(
    P: FloatArray,
    fz: FloatArray,
    kappa: FloatArray,
    alpha: FloatArray,
    gamma: FloatArray,
    vx: FloatArray,
    mu: FloatArray,
    combined: int,
    out: FloatArray,
) -> FloatArray:
    """Four wheels: ``P`` (4, N_PARAMS) packed rows, inputs of length 4, ``out`` (4, 5)."""
    for i in range(4):
        fx, fy, mx, my, mz = mf_eval(P[i], fz[i], kappa[i], alpha[i], gamma[i], vx[i], mu[i], combined)
        out[i, 0] = fx
        out[i, 1] = fy
        out[i, 2] = mx
        out[i, 3] = my
        out[i, 4] = mz
    return out


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _sigma6_x(p: FloatArray, Fz: float, dfz: float) -> float:
    """MF 6.x longitudinal relaxation length [m]: |Kxk / Cx| (LSGKP scaled), Cx the carcass's
    LONGITUDINAL_STIFFNESS with its load (PCFX1, PCFX2) and pressure (PCFX3) terms."""
    dpi, _pres = pressure_dpi(p, p[_LIMIT] != 0.0)
    Kx = (
        Fz
        * (p[_PKX1] + p[_PKX2] * dfz)
        * math.exp(p[_PKX3] * dfz)
        * (1.0 + p[_PPX1] * dpi + p[_PPX2] * dpi * dpi)
        * p[_LKX]
    )
    Cx = p[_LONGITUDINAL_STIFFNESS] * (1.0 + p[_PCFX1] * dfz + p[_PCFX2] * dfz * dfz) * (1.0 + p[_PCFX3] * dpi)
    sk: float = abs(Kx / (Cx if Cx != 0.0 else EPS)) * p[_LSGKP]
    return sk


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _sigma6_y(p: FloatArray, Fz: float, dfz: float, gamma: float) -> float:
    """MF 6.x lateral relaxation length [m]: |Kya / Cy| (LSGAL scaled), Cy the carcass's
    LATERAL_STIFFNESS with its load (PCFY1, PCFY2) and pressure (PCFY3) terms."""
    dpi, _pres = pressure_dpi(p, p[_LIMIT] != 0.0)
    Kya = _kya6(p, Fz, dpi, gamma)
    Cy = p[_LATERAL_STIFFNESS] * (1.0 + p[_PCFY1] * dfz + p[_PCFY2] * dfz * dfz) * (1.0 + p[_PCFY3] * dpi)
    sa: float = abs(Kya / (Cy if Cy != 0.0 else EPS)) * p[_LSGAL]
    return sa


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def _relaxation_lengths6(p: FloatArray, fz: float, gamma: float) -> tuple[float, float]:
    """MF 6.x (sigma_kappa, sigma_alpha) [m]: :func:`_sigma6_x` / :func:`_sigma6_y` where the file
    gives the carcass stiffness of that direction, else the MF 5.2 length; floored at SIGMA_MIN."""
    Fz = fz if fz > 0.0 else 0.0
    Fz0 = p[_FZ0]
    R0 = p[_R0]
    dfz = (Fz - Fz0) / Fz0
    if p[_LONGITUDINAL_STIFFNESS] > 0.0:
        sk = _sigma6_x(p, Fz, dfz)
    else:
        sk = Fz * (p[_PTX1] + p[_PTX2] * dfz) * (R0 / Fz0) * p[_LSGKP]
        if p[_PTX3] != 0.0:
            sk *= math.exp(-p[_PTX3] * dfz)
    if p[_LATERAL_STIFFNESS] > 0.0:
        sa = _sigma6_y(p, Fz, dfz, gamma)
    else:
        u = Fz / (p[_PTY2] * Fz0 + EPS)
        sa = (
            p[_PTY1]
            * (2.0 * u / (1.0 + u * u))
            * (1.0 - p[_PKY3] * abs(gamma))  # sin(2 atan u)
            * R0
            * p[_LFZO]
            * p[_LSGAL]
        )
    if sk < SIGMA_MIN:
        sk = SIGMA_MIN
    if sa < SIGMA_MIN:
        sa = SIGMA_MIN
    return sk, sa


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"}, **NO_REFCOUNT)
def relaxation_lengths(p: FloatArray, fz: float, gamma: float) -> tuple[float, float]:
    """(sigma_kappa, sigma_alpha) [m] at load ``fz`` [N], camber ``gamma`` [rad]
    (MF 5.2: PTX1..3, PTY1..2, LSGKP, LSGAL; MF 6.x with the carcass stiffnesses given:
    :func:`_sigma6_x`, :func:`_sigma6_y`), floored at :data:`SIGMA_MIN`."""
    if p[_MFVER] != 0.0:
        return _relaxation_lengths6(p, fz, gamma)
    Fz = fz if fz > 0.0 else 0.0
    Fz0 = p[_FZ0]
    R0 = p[_R0]
    dfz = (Fz - Fz0) / Fz0
    sk = Fz * (p[_PTX1] + p[_PTX2] * dfz) * (R0 / Fz0) * p[_LSGKP]
    if p[_PTX3] != 0.0:
        sk *= math.exp(-p[_PTX3] * dfz)
    u = Fz / (p[_PTY2] * Fz0 + EPS)
    sa = (
        p[_PTY1]
        * (2.0 * u / (1.0 + u * u))
        * (1.0 - p[_PKY3] * abs(gamma * p[_LGAY]))  # sin(2 atan u)
        * R0
        * p[_LFZO]
        * p[_LSGAL]
    )
    if sk < SIGMA_MIN:
        sk = SIGMA_MIN
    if sa < SIGMA_MIN:
        sa = SIGMA_MIN
    return sk, sa


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def relaxation_rhs(
    p: FloatArray, kappa_p: float, alpha_p: float, vx: float, vsx: float, vcy: float, fz: float, gamma: float
) -> tuple[float, float]:
    """d/dt of the transient slip states (kappa', alpha') [1/s].

    ``sigma_k dkappa'/dt + |Vx| kappa' = -Vsx`` and
    ``sigma_a dalpha'/dt + |Vx| alpha' = Vcy`` (first-order relaxation, the
    lengths of :func:`relaxation_lengths`, MF 5.2 or 6.x): at constant speed and slip the states follow the slip
    with time constant ``sigma/|Vx|``; at standstill they integrate the slip
    velocity, so the tyre acts as a spring (no singularity at Vx = 0).
    ``vx`` [m/s] wheel-centre speed along x_W, ``vsx = vx - Omega*Re`` [m/s]
    longitudinal slip velocity, ``vcy`` [m/s] lateral contact-point velocity.
    Feed ``kappa'``, ``alpha'`` to :func:`mf_eval` as the slips.
    """
    dk, da, _rk, _ra = relaxation_rhs_rates(p, kappa_p, alpha_p, vx, vsx, vcy, fz, gamma)
    return dk, da


@njit(cache=True, error_model="numpy", fastmath={"contract", "arcp", "nsz", "reassoc"})
def relaxation_rhs_rates(
    p: FloatArray, kappa_p: float, alpha_p: float, vx: float, vsx: float, vcy: float, fz: float, gamma: float
) -> tuple[float, float, float, float]:
    """:func:`relaxation_rhs` plus the decay rates ``|Vx|/sigma_kappa``, ``|Vx|/sigma_alpha`` [1/s]
    (minus the diagonal of the states' Jacobian, for semi-implicit integrators)."""
    sk, sa = relaxation_lengths(p, fz, gamma)
    avx = abs(vx)
    return (-vsx - avx * kappa_p) / sk, (vcy - avx * alpha_p) / sa, avx / sk, avx / sa


# compiled with numba's plain options (Python's error model, strict IEEE arithmetic), not the fast ones
# of the kernels above
@njit_default(cache=True, **NO_REFCOUNT)
def deflection_rhs_rates(
    p: FloatArray, u: float, v: float, vx: float, vsx: float, vcy: float, fz: float, gamma: float
) -> tuple[float, float, float, float, float, float, float, float]:
    """The contact patch's carcass deflections as the transient states: ``u`` [m] longitudinal,
    ``v`` [m] lateral, ``du/dt = -Vsx - |Vx| u / sigma_kappa``, ``dv/dt = Vcy - |Vx| v /
    sigma_alpha``; the transient slips are ``kappa' = u / sigma_kappa``, ``alpha' = v /
    sigma_alpha``.  Unlike slips as states (:func:`relaxation_rhs_rates`), a relaxation length
    that changes with the load changes the slip, not the deflection: a load swing cannot pump the
    state through d(sigma)/dt.  Returns ``(du/dt, dv/dt, |Vx|/sigma_kappa, |Vx|/sigma_alpha,
    kappa', alpha', sigma_kappa, sigma_alpha)``."""
    sk, sa = relaxation_lengths(p, fz, gamma)
    avx = abs(vx)
    kap = u / sk
    alp = v / sa
    return -vsx - avx * kap, vcy - avx * alp, avx / sk, avx / sa, kap, alp, sk, sa


#: deprecated kernel names -> the names to use (the kernels evaluate MF 5.2 and 6.x alike)
_DEPRECATED = {
    "mf52_eval": "mf_eval",
    "mf52_eval_flags": "mf_eval_flags",
    "mf52_eval4": "mf_eval4",
    "mf52_batch": "mf_batch",
}


def __getattr__(name: str) -> object:
    """A deprecated kernel name: the kernel, with a :class:`DeprecationWarning` at each use."""
    new = _DEPRECATED.get(name)
    if new is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    warnings.warn(f"offhighway.tire.kernel.{name} is deprecated: use {new}", DeprecationWarning, stacklevel=2)
    return globals()[new]
