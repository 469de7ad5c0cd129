"""Each model's static state on the tilted platform, as the sweep asks for it: ``solve(beta_deg)``
-> wheel loads [N].

* ``"rt"``: the real-time model's held static equilibrium
  (:func:`offhighway.realtime.statics.held_static_state`) on the platform sampled on 0.25 m cells
  (a plane: the bicubic grid reproduces it exactly), the K&C tables and the packed tyres reused
  across the angles;
* ``"mb"``: the multibody model's held static solve (:func:`offhighway.multibody.held_static_loads`).

Both start from the vehicle's front-axle ground point at the platform's origin, heading along +x,
the brakes holding with the table's torque.
"""

from __future__ import annotations

import importlib

from ..errors import InvalidValueError
from ..maneuvers.standard import Maneuver
from ..road import tilt_plane

#: model name -> "module:function" making its solver: ``factory(vehicle, table, heading_deg)``
SOLVERS = {"rt": "offhighway.tilt.models:rt_solver", "mb": "offhighway.tilt.models:mb_solver"}
#: the platform's grid cells [m] (a plane: any cell size is exact)
PLATFORM_CELL = 0.25


def platform(table, beta_deg: float, heading_deg: float) -> Maneuver:
    """The vehicle standing on the platform tilted by ``beta_deg`` at ``heading_deg``, as a maneuver
    both models prepare like any other (at rest, the parking brake holding with the static law)."""
    road = tilt_plane(beta_deg, heading_deg, mu=table.mu)
    return Maneuver(
        "tilt-table",
        f"standing on the tilt table at {beta_deg:.3f} deg, heading {heading_deg:g} deg",
        road,
        0.0,
        1.0,
        ("tire_fl.fz",),
        initial_speed=0.0,
        driver_options=dict(parking_brake=True, brake_hold=True),
    )


def rt_solver(vehicle, table, heading_deg: float):
    """``solve(beta_deg)`` -> wheel loads [N] of the real-time model at ``heading_deg``."""
    from ..maneuvers.corridor import corridor
    from ..realtime.params import build
    from ..realtime.statics import held_static_state
    from ..road.grid import sample_road

    torque = table.holding_torque(vehicle)
    box = corridor(vehicle, platform(table, 0.0, heading_deg))

    def solve(beta_deg: float) -> dict:
        # one-off platforms: sampled and packed without entering the maneuvers' road caches
        grid = sample_road(platform(table, beta_deg, heading_deg).road, *box, dx=PLATFORM_CELL, dy=PLATFORM_CELL)
        setup = build(vehicle, grid, keep_road=False)
        st = held_static_state(setup, 0.0, 0.0, 0.0, torque, guess=last[0])
        last[0] = st.offset  # the next angle starts from this one's release
        return st.fz

    last = [None]
    return solve


def mb_solver(vehicle, table, heading_deg: float, statics=None):
    """``solve(beta_deg)`` -> wheel loads [N] of the multibody model at ``heading_deg``;
    ``statics``: a :class:`offhighway.multibody.HeldStatics` of ``vehicle`` to reuse (the model is
    built once for every heading)."""
    if statics is None:
        statics = mb_statics(vehicle, table)

    def solve(beta_deg: float) -> dict:
        return statics.solve(platform(table, beta_deg, heading_deg).road).fz

    return solve


def mb_statics(vehicle, table):
    """The multibody model of ``vehicle`` built for the table's held static solves."""
    from ..multibody import HeldStatics

    return HeldStatics(vehicle, brake_torque=table.holding_torque(vehicle), cell=(PLATFORM_CELL, PLATFORM_CELL))


def solver(model: str, vehicle, table, heading_deg: float, **options):
    """The ``solve`` function of ``model`` (a key of :data:`SOLVERS`)."""
    if model not in SOLVERS:
        raise InvalidValueError("<argument>", "model", model, f"one of {sorted(SOLVERS)}")
    module, name = SOLVERS[model].split(":")
    return getattr(importlib.import_module(module), name)(vehicle, table, heading_deg, **options)
