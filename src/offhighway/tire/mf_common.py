"""The parts of the Magic Formula's numpy path that MF 5.2 (:mod:`.mf52`) and 6.1/6.2 (:mod:`.mf6`)
share: the low-speed factors, the sine curve and the combined-slip weights, the trail and the
residual torque, the validity ranges as input limits and the outputs' finish (USE_MODE groups,
mirroring).

Axes, signs and units as in :mod:`offhighway.tire.mf52` (TYDEX/ISO W-axis; ``kappa`` [-],
``alpha``/``gamma`` [rad], loads and forces [N], moments [N m]).  ``c`` is a coefficient mapping,
name -> SI float (:attr:`offhighway.tire.Tire.params`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._types import Coefficients, FloatArray
from .limits import LIM_ALPHA, LIM_FZ_MAX, LIM_FZ_MIN, LIM_GAMMA, LIM_KAPPA

EPS = 1e-9
#: largest |C * atan(.)| argument of a combined-slip weighting cosine
G_ARG_MAX = 0.5 * math.pi * (1.0 - 1e-6)


def low_speed_factors(vx: ArrayLike, vxlow: float) -> tuple[FloatArray, FloatArray]:
    """(fade, sign) for speed ``vx`` [m/s]: ``fade`` rises 0 -> 1 as a half cosine over |vx| in
    [0, VXLOW]; ``sign`` is a smooth sign(vx), ``sin(pi/2 * clip(vx/VXLOW, -1, 1))``."""
    r = np.clip(np.asarray(vx, dtype=float) / max(vxlow, EPS), -1.0, 1.0)
    fade = 0.5 * (1.0 - np.cos(np.pi * np.abs(r)))
    return fade, np.sin(0.5 * np.pi * r)


def magic_formula(B: FloatArray, C: float, D: FloatArray, E: FloatArray, x: FloatArray) -> FloatArray:
    """The Magic Formula's sine curve ``D sin(C atan(Bx - E (Bx - atan Bx)))`` at ``x``."""
    Bx = B * x
    return D * np.sin(C * np.arctan(Bx - E * (Bx - np.arctan(Bx))))


def _weight(B: FloatArray, C: float, E: FloatArray, x: FloatArray | float) -> FloatArray:
    Bx = B * x
    arg = C * np.arctan(Bx - E * (Bx - np.arctan(Bx)))
    return np.cos(np.clip(arg, -G_ARG_MAX, G_ARG_MAX))


def combined_fxy(
    c: Coefficients,
    Fz: FloatArray,
    dfz: FloatArray,
    kappa: FloatArray,
    alpha: FloatArray,
    Fx0: FloatArray,
    Fy0: FloatArray,
    muy: FloatArray,
    fade: FloatArray,
    rbx1: FloatArray | float,
    rby1: FloatArray | float,
    gvy: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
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


def trail_residual(
    Bt: FloatArray,
    Ct: float,
    Dt: FloatArray,
    Et: FloatArray,
    Br: FloatArray,
    Dr: FloatArray,
    at: FloatArray,
    ar: FloatArray,
    cos_a: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """``(t, Mzr)``: the pneumatic trail [m] at slip angle ``at`` and the residual torque [N m] at
    ``ar`` [rad], each with one factor ``cos_a = cos(alpha)``."""
    t = Dt * np.cos(Ct * np.arctan(Bt * at - Et * (Bt * at - np.arctan(Bt * at)))) * cos_a
    return t, Dr * np.cos(np.arctan(Br * ar)) * cos_a


def ranges(c: Coefficients) -> tuple[float, float, float, float, float, float, float, float]:
    """The validity ranges of coefficient mapping ``c`` as floats, -inf/+inf where not given:
    ``(FZMIN, FZMAX, KPUMIN, KPUMAX, ALPMIN, ALPMAX, CAMMIN, CAMMAX)`` (SI)."""
    lo, hi = -math.inf, math.inf
    return (
        c.get("FZMIN", lo),
        c.get("FZMAX", hi),
        c.get("KPUMIN", lo),
        c.get("KPUMAX", hi),
        c.get("ALPMIN", lo),
        c.get("ALPMAX", hi),
        c.get("CAMMIN", lo),
        c.get("CAMMAX", hi),
    )


def limit_flags(
    c: Coefficients, fz: ArrayLike, kappa: ArrayLike, alpha: ArrayLike, gamma: ArrayLike, mirror: bool = False
) -> NDArray[np.int64]:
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


def limited_inputs(
    c: Coefficients, fz: FloatArray, kappa: FloatArray, alpha: FloatArray, gamma: FloatArray, mirror: bool, limit: bool
) -> tuple[NDArray[np.bool_], FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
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


def finish(
    Fx: FloatArray,
    Fy: FloatArray,
    Mx: FloatArray,
    My: FloatArray,
    Mz: FloatArray,
    loaded: NDArray[np.bool_],
    use_fx: bool,
    use_fy: bool,
    mirror: bool,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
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
