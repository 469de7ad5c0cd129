"""The multibody model at rest on a road: its held static equilibrium as one library call.

:class:`HeldStatics` builds the multibody model with its tyres once and solves the held static
equilibrium (:meth:`.VehicleSimulation.settle` with ``held=True``: the touch-down pose laid on the
road and held in the road plane, then released onto tyres whose carcass deflections are the slip
displacements from touch-down, every wheel locked to its carrier by the brakes) on any number of
roads -- a tilt-table sweep calls it for rising tilt angles at a heading::

    hs = HeldStatics(veh)
    for beta in np.arange(20.0, 46.0, 1.0):
        try:
            st = hs.solve(oh.road.tilt_plane(beta, heading))
        except NoEquilibriumError as exc:       # TippingError / SlidingError: the limit
            ...
        st.fz, st.lifted                         # {fl, fr, rl, rr} loads [N]; wheels at zero load

:func:`mb_static_loads` is the one-shot form.  The vehicle stands with its reference point (the
front-axle centre on the ground) at ``start`` = (x, y) of the road frame, heading along +x (the
multibody model starts at yaw 0; a tilt table turns the platform, :func:`offhighway.road.tilt_plane`).
Each solve samples the road over the vehicle's footprint only (10 mm x 50 mm cells, as the
maneuvers' road grid) and reuses the built model: about 0.05-0.5 s per solve on this machine,
about 2 s where it ends in an error (the continuation tries the steps down to the limit).
"""

from __future__ import annotations

import time

from ..road.grid import sample_road
from .vehicle_sim import MbStaticState, VehicleSimulation

#: the road sampled around the vehicle: metres ahead of the front axle, behind the rear axle, and
#: to each side of the vehicle's centre line
MARGIN_X, MARGIN_Y = 2.0, 1.5
#: the footprint grid's cells [m] (along x, along y): the maneuvers' road grid
CELL = (0.01, 0.05)


class HeldStatics:
    """The multibody model of ``vehicle`` built once for held static solves (see the module doc).

    ``brake_torque`` [N m, all wheels; split by the vehicle's ``brake_front_share``]: the brakes'
    holding capacity (default the vehicle's ``drive.max_brake_torque``, the parking brake's torque
    of the standard driver); ``cell``: the footprint grid's (dx, dy) [m] (a plane is exact on any
    cells: the tilt table samples its platform coarser).  :attr:`sim` is the :class:`.VehicleSimulation`."""

    def __init__(self, vehicle, *, brake_torque: float | None = None, step: float = 2e-3, cell=CELL):
        from ..road.base import FlatRoad

        self.vehicle = vehicle
        self.cell = (float(cell[0]), float(cell[1]))
        self.brake_torque = float(vehicle.drive.max_brake_torque if brake_torque is None else brake_torque)
        w = float(vehicle.geometry["w"])
        half = max([1.0] + [abs(float(b.cog[1])) for b in vehicle.bodies.values()])  # widest body CoG
        self.extent = (-w - MARGIN_X, MARGIN_X, -half - MARGIN_Y, half + MARGIN_Y)
        self.sim = VehicleSimulation(vehicle, self._grid(FlatRoad(), (0.0, 0.0)), step=step)
        self.calls = 0

    def _grid(self, road, start):
        x0, y0 = start
        e = self.extent
        return sample_road(road, x0 + e[0], x0 + e[1], y0 + e[2], y0 + e[3], dx=self.cell[0], dy=self.cell[1])

    def solve(self, road, *, start=(0.0, 0.0), brake_torque: float | None = None) -> MbStaticState:
        """The held static equilibrium on ``road`` (any :class:`~offhighway.road.base.Road`) with the
        vehicle's reference point at ``start`` (x, y) [m], heading +x.  Returns the
        :class:`.MbStaticState` (``fz`` the wheel loads [N]; ``solve_s`` includes sampling the road).
        Raises :class:`~offhighway.errors.TippingError`, :class:`~offhighway.errors.SlidingError` or
        :class:`~offhighway.errors.NoEquilibriumError` (one line with the slope and loads) where the
        vehicle has no equilibrium there."""
        t0 = time.perf_counter()
        sim = self.sim
        start = (float(start[0]), float(start[1]))
        sim.set_road(self._grid(road, start), shift=start)
        sim.reset_pose()
        sim.error = None
        sim.settle(held=True, brake_torque=self.brake_torque if brake_torque is None else float(brake_torque))
        self.calls += 1
        st = sim.static
        st.solve_s = time.perf_counter() - t0
        return st


def mb_static_loads(
    vehicle, road, *, start=(0.0, 0.0), model: HeldStatics | None = None, brake_torque: float | None = None
) -> tuple[dict, MbStaticState]:
    """``(fz, state)``: the multibody model's wheel loads ``{fl, fr, rl, rr}`` [N] at its held static
    equilibrium on ``road`` (see :class:`HeldStatics`) and the whole :class:`.MbStaticState`.
    ``model``: a :class:`HeldStatics` of the same vehicle to reuse (built here if None)."""
    hs = HeldStatics(vehicle, brake_torque=brake_torque) if model is None else model
    if model is not None and model.vehicle is not vehicle:
        from ..errors import InvalidValueError

        raise InvalidValueError(
            "<argument>",
            "model",
            "HeldStatics of another vehicle",
            "pass the HeldStatics built for this vehicle (or None)",
        )
    st = hs.solve(road, start=start, brake_torque=brake_torque)
    return dict(st.fz), st
