"""The upright's motion along the wheel travel from the hardpoints, and the motion ratio.

One corner's linkage (its template, :func:`~offhighway.suspension.templates.template_for`)
solved at flat configurations ``(travel[k], rack[k])`` [m] (travel: the wheel centre's vertical
displacement from design, positive in bump; rack: along ``steering.axis``): the upright's pose
and, by the solver's five-point difference along the travel, its derivatives at constant rack.
The K&C bench (:class:`offhighway.kinematics.bench.HardpointSolver`) hands these to its tables;
the vehicle's strut load (:mod:`offhighway.vehicle.strut_load`) takes the motion ratio from here,
the one layer below both.
"""

from __future__ import annotations

from typing import Any, Callable, NamedTuple

import numpy as np

from .loop_compiled import solve as compiled_solve
from .loop_solver import FINE_STEP, derivative5, solve
from .templates import template_for

from .._typing import FloatArray


class UprightMotion(NamedTuple):
    """The upright at N configurations (chassis frame, ISO 8855, [m]): a body point of design
    position ``P0`` is at ``origin + R @ (P0 - A0)`` (``A0`` the design wheel centre).
    ``*_dtravel`` are derivatives with respect to travel at constant rack."""

    R: FloatArray  # (N, 3, 3) rotation from design, chassis axes
    origin: FloatArray  # (N, 3) wheel centre A
    dR_dtravel: FloatArray  # (N, 3, 3)
    dorigin_dtravel: FloatArray  # (N, 3)
    kingpin_low: FloatArray  # (N, 3) steering-axis lower point
    kingpin_up: FloatArray  # (N, 3) steering-axis upper point
    damper_length: FloatArray  # (N,) |R2 - R1|
    damper_rate: FloatArray  # (N,) d damper_length / d travel (negative: shortens in bump)
    closure: FloatArray | None  # (N,) largest loop violation [m], if the solver has one


def upright_motion(
    vehicle: Any, side: str, travel: FloatArray, rack: FloatArray, compiled: bool = True
) -> UprightMotion:
    """The upright of ``vehicle``'s ``side`` (``"left"``, ``"right"``) at ``(travel[k], rack[k])``
    [m]: the loop solved by the compiled, warm-started solver (:mod:`.loop_compiled`) or with
    ``compiled=False`` the reference batch solver (:mod:`.loop_solver`; the same poses to the
    Newton tolerance).  Raises :class:`~offhighway.suspension.loop_solver.KinematicsError` naming
    the side's hardpoint field where the loop does not close."""
    tpl: Any = template_for(vehicle, side)  # a SuspensionTemplate of the corner's type
    fieldname = "front_suspension.hardpoints" + ("" if side == "left" else "_right")
    solve_ = compiled_solve if compiled else solve
    sol = solve_(tpl, travel, rack, source=vehicle.source, field=fieldname)
    q = sol.q

    def pose(qq: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        R, xD = tpl.upright(qq)
        return R, tpl.point(R, xD, "A"), tpl.damper_length(qq)

    # the pose and, by the solver's five-point difference along the travel (its rounding error
    # ~1e-13 does not depend on the root's last bits), its derivatives: one batch of 5 N
    n = q.shape[0]
    h = FINE_STEP
    qs = np.concatenate([q] + [q + s * sol.dq_dtravel for s in (-2.0 * h, -h, h, 2.0 * h)])
    Rs, os_, ls = pose(qs)
    R, origin, length = Rs[:n], os_[:n], ls[:n]

    def batch(a: FloatArray) -> Callable[[float], FloatArray]:
        # the block of the batch ``a`` at the offset s (one of -2h, -h, h, 2h)
        return lambda s: a[n * (1 + {-2: 0, -1: 1, 1: 2, 2: 3}[round(s / h)]) :][:n]

    dR, do, dl = (derivative5(batch(a)) for a in (Rs, os_, ls))
    low, up = tpl.kingpin(q)
    return UprightMotion(
        R=R,
        origin=origin,
        dR_dtravel=dR,
        dorigin_dtravel=do,
        kingpin_low=np.array(low),
        kingpin_up=np.array(up),
        damper_length=length,
        damper_rate=dl,
        closure=sol.closure,
    )


def motion_ratio(vehicle: Any, side: str = "left") -> float:
    """Strut travel per wheel travel at the design position and zero rack [-] (``-damper_rate``:
    positive, the strut compresses in bump)."""
    m = upright_motion(vehicle, side, np.zeros(1), np.zeros(1))
    return float(-m.damper_rate[0])
