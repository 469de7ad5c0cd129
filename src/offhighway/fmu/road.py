"""What an FMU's run drives on: a standard maneuver's road and start, or a road file or spec.

The host steers, drives and brakes, so the maneuver's driver and input schedule are unused
(:class:`~offhighway.realtime.run.RealtimeRun` in its host-input mode); what the FMU takes from
it is the road sampled over the corridor the maneuver could reach (a wheel leaving that grid
stops the run with an error naming the time), the start pose and the initial speed.

* ``{"kind": "maneuver", "name": NAME}``: the standard maneuver ``NAME``
  (:func:`offhighway.maneuvers.standard`): its road, corridor, start, initial speed, duration.
* ``{"kind": "spec", "spec": SPEC, "length": L}``: the road of a road spec or file
  (:mod:`offhighway.road.spec`), driven from the origin along +x over ``L`` m of corridor (a
  straight path 20 m behind the start to ``L - 20`` m ahead, the lane a few metres wide each
  side), from rest; a road file is continued flat (at its edges' mean height) beyond its extent.
"""

from __future__ import annotations

import dataclasses

from ..errors import InvalidValueError

#: default length of the corridor along +x of a road spec or file [m]
DEFAULT_LENGTH = 120.0
#: bounds of that length [m] (the road is sampled at 10 mm x 50 mm over it: ~1 MB per metre)
LENGTH_BOUNDS = (10.0, 2000.0)
#: the simulated time [s] an FMU on a road spec reports as its default experiment
SPEC_DURATION = 10.0


def host_maneuver(vehicle, road: dict, initial_speed: float | None = None):
    """The maneuver an FMU's run is prepared on (see the module doc); ``initial_speed`` [m/s]
    replaces the maneuver's when given."""
    from ..maneuvers import standard
    from ..maneuvers.path import straight
    from ..maneuvers.standard import Maneuver

    kind = road.get("kind")
    if kind == "maneuver":
        man = standard(road["name"], vehicle)
    elif kind == "spec":
        from ..road.spec import from_spec, parse_spec

        length = float(road.get("length", DEFAULT_LENGTH))
        if not LENGTH_BOUNDS[0] <= length <= LENGTH_BOUNDS[1]:
            raise InvalidValueError(
                "<FMU road>", "length", length, f"must be within {LENGTH_BOUNDS[0]:g} .. {LENGTH_BOUNDS[1]:g} m"
            )
        # a road file is continued flat beyond its extent (the corridor may reach past it)
        file_kw = {"extension": "flat"} if parse_spec(road["spec"])[0] == "file" else {}
        surface = from_spec(road["spec"], **file_kw)
        man = Maneuver(
            "fmu-road",
            f"host-driven on {getattr(surface, 'name', road['spec'])}",
            surface,
            0.0,
            SPEC_DURATION,
            (),
            initial_speed=0.0,
            path=straight(length=length, x0=-20.0),
        )
    else:
        raise InvalidValueError("<FMU road>", "kind", kind, "'maneuver' or 'spec'")
    if initial_speed is not None and float(initial_speed) != man.initial_speed:
        man = dataclasses.replace(man, initial_speed=float(initial_speed))
    return man
