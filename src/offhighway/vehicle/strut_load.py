"""The hydro-pneumatic strut's static load: the vehicle's own, from its static equilibrium.

At rest the wheel travel's balance (virtual work at the design position) puts one front
corner's suspension load ``Fz_susp_f_corner`` [N] (eq A2 on eq 3.10: the combined sprung body,
``[[added_masses]]`` included, and the lumped axle housing and links over the front axle) on the
strut through the motion ratio ``MR`` (strut compression per wheel travel, design position)::

    F_s = Fz_susp_f_corner / MR

This is the load both vehicle models level their struts to (the real-time model's static solve
finds the same force from its full pose, within about 0.1 % for the bundled tractor: the wheel
centre's path is not quite vertical).  It is not the linear stand-in spring's design force
(``front_suspension.spring`` at its design length), which stays the strut's design-state
reference (:attr:`~offhighway.suspension.hydropneumatic.HydroStrut.static_force`).

The motion ratio comes from the upright's motion on the hardpoints
(:func:`offhighway.suspension.motion.motion_ratio`, the one the K&C bench reports), imported when
called: its compiled loop solver loads only for a vehicle with a strut.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..errors import OffhighwayError
from .equilibrium import Equilibrium, equilibrium

if TYPE_CHECKING:  # pragma: no cover
    from .model import Vehicle


class StrutLoad(NamedTuple):
    """One front strut's static load: ``force`` [N] (push-apart +), the corner's suspension load
    ``corner_load`` [N] (``Fz_susp_f_corner``, refined) and the ``motion_ratio`` [-] it goes
    through."""

    force: float
    corner_load: float
    motion_ratio: float


#: motion ratios by the left corner's kinematics (a loop solve costs ~30 ms, most of a variant's
#: load: the variants of a study that keep the hardpoints share it)
_MOTION_RATIOS: dict[bytes, float] = {}
_MOTION_RATIOS_KEPT = 64


def _motion_ratio(vehicle: Vehicle) -> float:
    """:func:`offhighway.suspension.motion.motion_ratio` of ``vehicle``, kept by what it depends on: the
    suspension type, the damper mount, the steering axis and the left hardpoints."""
    fs = vehicle.front_suspension
    parts = [fs.type.encode(), str(fs.damper_mount).encode(), np.asarray(vehicle.steering.axis, dtype=float).tobytes()]
    parts += [name.encode() + np.asarray(fs.hardpoints[name], dtype=float).tobytes() for name in sorted(fs.hardpoints)]
    key = b"|".join(parts)
    mr = _MOTION_RATIOS.get(key)
    if mr is None:
        from ..suspension.motion import motion_ratio

        mr = motion_ratio(vehicle)
        if len(_MOTION_RATIOS) >= _MOTION_RATIOS_KEPT:
            _MOTION_RATIOS.clear()
        _MOTION_RATIOS[key] = mr
    return mr


def static_strut_load(vehicle: Vehicle, eq: Equilibrium | None = None) -> StrutLoad:
    """The static load of the vehicle's front strut (either side: the vehicle is symmetric at rest)
    from its equilibrium ``eq`` (default :func:`~offhighway.vehicle.equilibrium.equilibrium`)."""
    eq = equilibrium(vehicle) if eq is None else eq
    corner = float(eq.refined["Fz_susp_f_corner"])
    mr = _motion_ratio(vehicle)
    return StrutLoad(corner / mr, corner, mr)


def check_strut_load(vehicle: Vehicle) -> None:
    """The vehicle's strut must hold the vehicle's own static load
    (:meth:`~offhighway.suspension.hydropneumatic.HydroStrut.check_load`: the precharge below the
    levelled static pressure, gas left at the bump stroke); a typed error naming the strut field
    otherwise.  A vehicle without a strut, or whose equilibrium or kinematics fail (their own
    errors come where they are used), is not checked here."""
    strut = vehicle.front_suspension.strut
    if strut is None:
        return
    try:
        load = static_strut_load(vehicle)
    except OffhighwayError:
        return
    strut.check_load(
        load.force,
        f"the vehicle's static front-corner load {load.corner_load:.0f} N "
        f"over the motion ratio {load.motion_ratio:.3f}",
    )
