"""A reference tyre chain for tests and benchmarks (not used by either model): the steady-state
slip tyre wrench on one wheel from the tyre package's Python pieces (``Tire.contact``,
``vertical_force``, the W-axis geometry and slips, the MF kernel), independent of the compiled
chain :func:`offhighway.wheel.tire_on_road.tire_on_grid` the models call."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from offhighway.tire import mf_eval
from offhighway.wheel import geometry as wc


@dataclass
class WheelForces:
    force: np.ndarray  # (3,) inertial, on the wheel at its centre [N]
    moment: np.ndarray  # (3,) inertial, about the wheel centre [N m]
    fx: float
    fy: float
    fz: float
    mx: float
    my: float
    mz: float
    kappa: float
    alpha: float
    gamma: float
    deflection: float  # [m]
    in_contact: bool


ZERO3 = np.zeros(3)


class WheelTire:
    """Reference chain (not used by the simulation): a tyre mounted on one wheel, the contact
    model (``"point"``/``"enveloping"``), the MF kernel (``"compiled"`` or ``"numpy"``)."""

    def __init__(
        self, tire, side: str, contact_model: str | None = None, kernel: str = "compiled", mode: str | None = None
    ):
        if kernel not in ("compiled", "numpy"):
            raise ValueError("kernel must be 'compiled' or 'numpy'")
        self.tire, self.side, self.kernel = tire, side, kernel
        self.contact_model = contact_model or tire.contact_model
        self.combined = tire.combined if mode is None else (mode == "combined")
        self.packed = tire.pack(side)
        self.vxlow = float(tire.params.get("VXLOW", 1.0)) or 1.0

    def magic_formula(self, fz, kappa, alpha, gamma, vx, mu):
        if self.kernel == "compiled":
            return mf_eval(self.packed, fz, kappa, alpha, gamma, vx, mu, 1 if self.combined else 0)
        out = self.tire.steady_state(
            fz, kappa, alpha, gamma, vx=vx, mu=mu, side=self.side, mode="combined" if self.combined else "pure"
        )
        return tuple(float(np.asarray(o)) for o in out)


def wheel_forces(
    wt: WheelTire, road, center, spin_axis, v_center, omega_spin, *, road_velocity: float = 0.0
) -> WheelForces:
    """Reference: steady-state-slip tyre wrench on one wheel from the tyre package's Python pieces
    (``omega_spin`` [rad/s] the spin rate about ``spin_axis``)."""
    c = np.asarray(center, dtype=float)
    a = np.asarray(spin_axis, dtype=float)
    con = wt.tire.contact(road, c, a, model=wt.contact_model)
    x_w, y_w, z_w, gamma = wc.w_axis_frame(a, np.asarray(con.normal, dtype=float))
    rho = con.deflection
    if not con.in_contact:
        return WheelForces(ZERO3, ZERO3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, gamma, rho, False)
    v = np.asarray(v_center, dtype=float)
    rho_dot = -float(v @ z_w) + float(road_velocity) * float(z_w[2])
    fz = float(wt.tire.vertical_force(rho, rho_dot))
    re = float(wt.tire.effective_rolling_radius(deflection=rho))
    kappa, alpha, vcx, vcy = wc.slips(v, float(omega_spin), x_w, y_w, re, wt.vxlow)
    if fz <= 0.0:
        Fx = Fy = Mx = My = Mz = 0.0
    else:
        Fx, Fy, Mx, My, Mz = wt.magic_formula(fz, kappa, alpha, gamma, vcx, con.friction)
    F, M = wc.wrench_on_center(Fx, Fy, fz, Mx, My, Mz, x_w, y_w, z_w, np.asarray(con.point, dtype=float), c)
    return WheelForces(
        F,
        M,
        float(Fx),
        float(Fy),
        fz,
        float(Mx),
        float(My),
        float(Mz),
        float(kappa),
        float(alpha),
        float(gamma),
        float(rho),
        True,
    )
