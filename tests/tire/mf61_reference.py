"""An independent, scalar, plain-Python Magic Formula 6.1 steady-state model -- the test oracle
for :mod:`offhighway.tire.mf6` and the compiled kernel.

Written from the published equations, not from the package's code: Pacejka, *Tire and Vehicle
Dynamics*, 3rd ed. (2012), section 4.3.2, eqs (4.E1)-(4.E78), with the changes of Besselink,
Schmeitz and Pacejka (2010), "An improved Magic Formula/Swift tyre model that can handle inflation
pressure changes", Vehicle System Dynamics 48 suppl. 1, appendix (A47 Mx, A48 My, A58 Bt, A60 Dt).
Each quantity is one line named after its equation.  No turn slip (every zeta = 1), no
``alpha* = tan(alpha)`` (the slip angle enters as it is), LMUV = 0 and Amu = 1 (so LMUX* = LMUX'
= mu LMUX), as the package documents.  The model's documented choices it shares: ``Mzr`` carries
one ``cos(alpha)``; ``alpha_t,eq`` / ``alpha_r,eq`` are the book's square-root forms (4.E77, 4.E78);
the curvature factors are capped at 1; the low-speed fade ``0.5 (1 - cos(pi |vx|/VXLOW))`` of SHx,
SVx, SHy, SVy, SVyk, Dr and the smooth sign of My; no input limiting (the tests compare the raw
fit).  The tiny epsilons of the book (4.E6a) that only guard a division by zero are left out.

``evaluate(c, fz, kappa, alpha, gamma, vx, p, combined)`` returns ``(Fx, Fy, Mx, My, Mz)`` [N, N m]
for a coefficient mapping ``c`` (SI; every name present) at one point.
"""

from __future__ import annotations

import math


def _sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0)


def _magic(B, C, D, E, x):
    """D sin[C arctan{B x - E (B x - arctan(B x))}]  (4.E9 / 4.E19 core)."""
    return D * math.sin(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


def _cosine_weight(B, C, E, x):
    """cos[C arctan{B x - E (B x - arctan(B x))}]  (4.E51 / 4.E59 core)."""
    return math.cos(C * math.atan(B * x - E * (B * x - math.atan(B * x))))


class _Basic:
    """Eqs (4.E1), (4.E2a), (4.E2b), (4.E7), (4.E8) and the low-speed fade."""

    def __init__(self, c, fz, gamma, vx, p, mu=1.0):
        self.Fz0p = c["LFZO"] * c["FNOMIN"]  # (4.E1)
        self.dfz = (fz - self.Fz0p) / self.Fz0p  # (4.E2a)
        self.dpi = (p - c["NOMPRES"]) / c["NOMPRES"]  # (4.E2b)
        self.lmux = mu * c["LMUX"]  # (4.E7), (4.E8) with LMUV = 0, Amu = 1
        self.lmuy = mu * c["LMUY"]
        r = min(abs(vx) / c["VXLOW"], 1.0)
        self.fade = 0.5 * (1.0 - math.cos(math.pi * r))
        self.vsign = math.sin(0.5 * math.pi * max(-1.0, min(1.0, vx / c["VXLOW"])))


def _fx0(c, b, fz, kappa, gamma):
    """Pure longitudinal force and slip stiffness, (4.E9)-(4.E18)."""
    dfz, dpi = b.dfz, b.dpi
    SHx = (c["PHX1"] + c["PHX2"] * dfz) * c["LHX"] * b.fade  # (4.E17)
    kx = kappa + SHx  # (4.E10)
    Cx = c["PCX1"] * c["LCX"]  # (4.E11)
    mux = (
        (c["PDX1"] + c["PDX2"] * dfz) * (1 + c["PPX3"] * dpi + c["PPX4"] * dpi**2) * (1 - c["PDX3"] * gamma**2) * b.lmux
    )  # (4.E13)
    Dx = mux * fz  # (4.E12)
    Ex = min(
        (c["PEX1"] + c["PEX2"] * dfz + c["PEX3"] * dfz**2) * (1 - c["PEX4"] * _sign(kx)) * c["LEX"], 1.0
    )  # (4.E14)
    Kxk = (
        fz
        * (c["PKX1"] + c["PKX2"] * dfz)
        * math.exp(c["PKX3"] * dfz)
        * (1 + c["PPX1"] * dpi + c["PPX2"] * dpi**2)
        * c["LKX"]
    )  # (4.E15)
    Bx = Kxk / (Cx * Dx)  # (4.E16)
    SVx = fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * b.lmux * b.fade  # (4.E18)
    return _magic(Bx, Cx, Dx, Ex, kx) + SVx, Kxk  # (4.E9)


def _fy0(c, b, fz, alpha, gamma):
    """Pure lateral force at camber ``gamma``, (4.E19)-(4.E30): (Fy0, Kya, By, Cy, muy, SHy, SVy)."""
    dfz, dpi = b.dfz, b.dpi
    Kya = (
        c["PKY1"]
        * b.Fz0p
        * (1 + c["PPY1"] * dpi)
        * (1 - c["PKY3"] * abs(gamma))
        * math.sin(c["PKY4"] * math.atan((fz / b.Fz0p) / ((c["PKY2"] + c["PKY5"] * gamma**2) * (1 + c["PPY2"] * dpi))))
        * c["LKY"]
    )  # (4.E25)
    SVyg = fz * (c["PVY3"] + c["PVY4"] * dfz) * gamma * c["LKYC"] * b.lmuy  # (4.E28)
    Kyg0 = fz * (c["PKY6"] + c["PKY7"] * dfz) * (1 + c["PPY5"] * dpi) * c["LKYC"]  # (4.E30)
    SHy = (
        (c["PHY1"] + c["PHY2"] * dfz) * c["LHY"] + (Kyg0 * gamma - SVyg) / Kya
    ) * b.fade  # (4.E27), zeta0 = zeta4 = 1
    SVy = (fz * (c["PVY1"] + c["PVY2"] * dfz) * c["LVY"] * b.lmuy + SVyg) * b.fade  # (4.E29)
    ay = alpha + SHy  # (4.E20)
    Cy = c["PCY1"] * c["LCY"]  # (4.E21)
    muy = (
        (c["PDY1"] + c["PDY2"] * dfz) * (1 + c["PPY3"] * dpi + c["PPY4"] * dpi**2) * (1 - c["PDY3"] * gamma**2) * b.lmuy
    )  # (4.E23)
    Dy = muy * fz  # (4.E22)
    Ey = min(
        (c["PEY1"] + c["PEY2"] * dfz)
        * (1 + c["PEY5"] * gamma**2 - (c["PEY3"] + c["PEY4"] * gamma) * _sign(ay))
        * c["LEY"],
        1.0,
    )  # (4.E24)
    By = Kya / (Cy * Dy)  # (4.E26)
    return _magic(By, Cy, Dy, Ey, ay) + SVy, Kya, By, Cy, muy, SHy, SVy  # (4.E19)


def evaluate(c, fz, kappa, alpha, gamma, vx, p, combined=True, mu=1.0):
    """(Fx, Fy, Mx, My, Mz) of MF 6.1 at one point (see the module docstring)."""
    fz, kappa, alpha, gamma, vx, p = (float(v) for v in (fz, kappa, alpha, gamma, vx, p))
    if fz <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0
    b = _Basic(c, fz, gamma, vx, p, mu)
    dfz, dpi, R0, Fz0p = b.dfz, b.dpi, c["UNLOADED_RADIUS"], b.Fz0p
    Fx0, Kxk = _fx0(c, b, fz, kappa, gamma)
    Fy0, Kya, By, Cy, muy, SHy, SVy = _fy0(c, b, fz, alpha, gamma)
    Fy0_nocamber = _fy0(c, b, fz, alpha, 0.0)[0]  # for (4.E32), (4.E74)

    # aligning torque parts, (4.E34)-(4.E47) with (A58), (A60)
    SHt = c["QHZ1"] + c["QHZ2"] * dfz + (c["QHZ3"] + c["QHZ4"] * dfz) * gamma  # (4.E35)
    SHf = SHy + SVy / Kya  # (4.E38)
    alpha_t = alpha + SHt  # (4.E34)
    alpha_r = alpha + SHf  # (4.E37)
    Bt = (
        (c["QBZ1"] + c["QBZ2"] * dfz + c["QBZ3"] * dfz**2)
        * (1 + c["QBZ4"] * gamma + c["QBZ5"] * abs(gamma))
        * c["LKY"]
        / b.lmuy
    )  # (A58)
    Ct = c["QCZ1"]  # (4.E41)
    Dt = (
        (c["QDZ1"] + c["QDZ2"] * dfz)
        * (1 - c["PPZ1"] * dpi)
        * (1 + c["QDZ3"] * gamma + c["QDZ4"] * gamma**2)
        * fz
        * (R0 / Fz0p)
        * c["LTR"]
    )  # (A60)
    Et = min(
        (c["QEZ1"] + c["QEZ2"] * dfz + c["QEZ3"] * dfz**2)
        * (1 + (c["QEZ4"] + c["QEZ5"] * gamma) * (2 / math.pi) * math.atan(Bt * Ct * alpha_t)),
        1.0,
    )  # (4.E44)
    Br = c["QBZ9"] * c["LKY"] / b.lmuy + c["QBZ10"] * By * Cy  # (4.E45)
    Cr = 1.0  # (4.E46), zeta7 = 1
    Dr = (
        fz
        * R0
        * (
            (c["QDZ6"] + c["QDZ7"] * dfz) * c["LRES"]
            + ((c["QDZ8"] + c["QDZ9"] * dfz) * (1 + c["PPZ2"] * dpi) + (c["QDZ10"] + c["QDZ11"] * dfz) * abs(gamma))
            * gamma
            * c["LKZC"]
        )
        * b.lmuy
    ) * b.fade  # (4.E47)

    def trail(a_t):  # (4.E33) / (4.E73)
        return Dt * math.cos(Ct * math.atan(Bt * a_t - Et * (Bt * a_t - math.atan(Bt * a_t)))) * math.cos(alpha)

    def residual(a_r):  # (4.E36) / (4.E75)
        return Dr * math.cos(Cr * math.atan(Br * a_r)) * math.cos(alpha)

    if combined:
        # longitudinal force, (4.E50)-(4.E57)
        Bxa = (c["RBX1"] + c["RBX3"] * gamma**2) * math.cos(math.atan(c["RBX2"] * kappa)) * c["LXAL"]  # (4.E54)
        Cxa = c["RCX1"]  # (4.E55)
        Exa = min(c["REX1"] + c["REX2"] * dfz, 1.0)  # (4.E56)
        SHxa = c["RHX1"]  # (4.E57)
        Gxa = _cosine_weight(Bxa, Cxa, Exa, alpha + SHxa) / _cosine_weight(Bxa, Cxa, Exa, SHxa)  # (4.E51)-(4.E53)
        Fx = Gxa * Fx0  # (4.E50)
        # lateral force, (4.E58)-(4.E67)
        DVyk = (
            muy * fz * (c["RVY1"] + c["RVY2"] * dfz + c["RVY3"] * gamma) * math.cos(math.atan(c["RVY4"] * alpha))
        )  # (4.E67)
        SVyk = DVyk * math.sin(c["RVY5"] * math.atan(c["RVY6"] * kappa)) * c["LVYKA"] * b.fade  # (4.E66)
        SHyk = c["RHY1"] + c["RHY2"] * dfz  # (4.E65)
        Eyk = min(c["REY1"] + c["REY2"] * dfz, 1.0)  # (4.E64)
        Cyk = c["RCY1"]  # (4.E63)
        Byk = (
            (c["RBY1"] + c["RBY4"] * gamma**2) * math.cos(math.atan(c["RBY2"] * (alpha - c["RBY3"]))) * c["LYKA"]
        )  # (4.E62)
        Gyk = _cosine_weight(Byk, Cyk, Eyk, kappa + SHyk) / _cosine_weight(Byk, Cyk, Eyk, SHyk)  # (4.E59)-(4.E61)
        Fy = Gyk * Fy0 + SVyk  # (4.E58)
        # aligning torque, (4.E71)-(4.E78)
        ratio2 = (Kxk / Kya) ** 2 * kappa**2
        alpha_t_eq = math.sqrt(alpha_t**2 + ratio2) * _sign(alpha_t)  # (4.E77)
        alpha_r_eq = math.sqrt(alpha_r**2 + ratio2) * _sign(alpha_r)  # (4.E78)
        s = R0 * (c["SSZ1"] + c["SSZ2"] * (Fy / Fz0p) + (c["SSZ3"] + c["SSZ4"] * dfz) * gamma) * c["LS"]  # (4.E76)
        Fy_prime = Gyk * Fy0_nocamber  # (4.E74)
        Mz = -trail(alpha_t_eq) * Fy_prime + residual(alpha_r_eq) + s * Fx  # (4.E71), (4.E72)
    else:
        Fx, Fy = Fx0, Fy0
        Mz = -trail(alpha_t) * Fy0_nocamber + residual(alpha_r)  # (4.E31), (4.E32)

    # overturning couple (A47, with the QSX12-QSX14 terms of the MF-Tyre 6.1 manual)
    Fz0 = c["FNOMIN"]
    Mx = R0 * fz * c["LMX"] * (
        c["QSX1"] * c["LVMX"]
        - c["QSX2"] * gamma * (1 + c["PPMX1"] * dpi)
        + c["QSX3"] * Fy / Fz0
        + c["QSX4"]
        * math.cos(c["QSX5"] * math.atan((c["QSX6"] * fz / Fz0) ** 2))
        * math.sin(c["QSX7"] * gamma + c["QSX8"] * math.atan(c["QSX9"] * Fy / Fz0))
        + c["QSX10"] * math.atan(c["QSX11"] * fz / Fz0) * gamma
    ) + R0 * c["LMX"] * (Fy * (c["QSX13"] + c["QSX14"] * abs(gamma)) - fz * c["QSX12"] * gamma * abs(gamma))
    # rolling resistance moment (A48), negative when rolling forwards
    vr = vx / c["LONGVL"]
    My = (
        -b.vsign
        * R0
        * Fz0
        * c["LMY"]
        * (
            c["QSY1"]
            + c["QSY2"] * Fx / Fz0
            + c["QSY3"] * abs(vr)
            + c["QSY4"] * vr**4
            + (c["QSY5"] + c["QSY6"] * fz / Fz0) * gamma**2
        )
        * (fz / Fz0) ** c["QSY7"]
        * (p / c["NOMPRES"]) ** c["QSY8"]
    )
    return Fx, Fy, Mx, My, Mz
