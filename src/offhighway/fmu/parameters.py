"""The FMU's parameters: which values of the vehicle file a host may set at instantiation, and
how a set of values becomes dotted-key changes on the vehicle data.

A parameter is one numeric key of the vehicle file's mass, spring, damper and strut tables
(``masses.m_sp``, ``front_suspension.spring.rate`` ...: :mod:`offhighway.vehicle.changes`), the
inflation pressure of an axle's MF 6.x tyres (``tires.front_pressure``), one
Magic Formula scaling factor of a tyre (``tire.front.LMUY``: the vehicle's ``[tire.front]``
coefficient, :mod:`offhighway.vehicle.changes`), or a run setting (``initial_speed``,
``steering_ratio``).  Values are SI, whatever units the vehicle file is written in: a change is
passed to the vehicle data with its SI unit (``"118600.0 N/m"``), so the file's ``[units]`` cannot
reinterpret it.  The bounds are the vehicle schema's (the FMI ``min``/``max``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..errors import InvalidValueError

#: the vehicle-file tables whose numeric keys are parameters
TABLES = ("masses", "front_suspension.spring", "front_suspension.damper", "front_suspension.strut")
#: the tyre scaling factors that are parameters, per axle (dimensionless, 1 = the file's tyre):
#: the nominal load's (LFZO), the friction's and the slip stiffnesses'
TYRE_SCALINGS = ("LFZO", "LMUX", "LMUY", "LKX", "LKY")
#: bounds of a tyre scaling factor [-]
SCALING_BOUNDS = (0.0, 100.0)
#: largest initial speed [m/s] (the command line's tractors do 40 km/h; headroom)
MAX_INITIAL_SPEED = 40.0


@dataclass(frozen=True)
class Parameter:
    """One FMU parameter: ``name`` (the FMI variable name), ``default`` (SI), bounds ``low``/``high``
    (SI; None: none), ``unit``, ``doc``, ``kind``: ``"vehicle"`` (a vehicle-file key), ``"tyre"``
    (a Magic Formula coefficient, the vehicle's ``[tire.<axle>]`` key) or ``"run"``."""

    name: str
    default: float
    low: float | None
    high: float | None
    unit: str
    doc: str
    kind: str

    def to_dict(self) -> dict:
        return asdict(self)

    def check(self, value: float) -> float:
        """``value`` as a float if finite and within the bounds, else an
        :class:`~offhighway.errors.InvalidValueError` naming the parameter."""
        v = float(value)
        if not math.isfinite(v):
            raise InvalidValueError("<FMU parameter>", self.name, value, "must be finite")
        if (self.low is not None and v < self.low) or (self.high is not None and v > self.high):
            lo = "-inf" if self.low is None else f"{self.low:g}"
            hi = "inf" if self.high is None else f"{self.high:g}"
            raise InvalidValueError("<FMU parameter>", self.name, value, f"must be within [{lo}, {hi}] {self.unit}")
        return v


def _schema_field(dotted: str):
    """The schema's :class:`~offhighway.vehicle.schema.Field` of a dotted vehicle-file key (None
    when the key is not a field of the schema)."""
    from ..vehicle.schema import SCHEMA, Field

    node = SCHEMA
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node if isinstance(node, Field) else None


def _table(data: dict, dotted: str):
    node = data
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node if isinstance(node, dict) else None


def catalogue(vehicle) -> list[Parameter]:
    """Every parameter of an FMU of ``vehicle``, defaults from its data (SI)."""
    from ..vehicle.loader import _Reader  # the loader's own unit conversion of a key
    from ..vehicle.schema import si_unit

    raw = vehicle.raw
    from pathlib import Path

    reader = _Reader(vehicle.source, Path(vehicle.source).parent, raw.get("units", {}))
    out: list[Parameter] = []
    for table in TABLES:
        node = _table(raw, table)
        if node is None:
            continue
        for key, value in node.items():
            dotted = f"{table}.{key}"
            if isinstance(value, bool):
                continue
            field = _schema_field(dotted)
            if field is None:
                # the strut's table is not in the vehicle schema: it is SI by definition, its
                # units, meanings and physical ranges are the strut module's (docs/hydropneumatic.md)
                if table.endswith("strut") and isinstance(value, (int, float)) and not isinstance(value, bool):
                    from ..suspension.hydropneumatic import PARAMETER_DOCS, PARAMETER_RANGES

                    unit, meaning, _typical = PARAMETER_DOCS.get(key, ("-", key, ""))
                    low, high = PARAMETER_RANGES.get(key, (None, None))
                    out.append(
                        Parameter(
                            dotted,
                            float(value),
                            low,
                            high,
                            unit,
                            f"hydro-pneumatic strut: {meaning} (docs/hydropneumatic.md)",
                            "vehicle",
                        )
                    )
                continue
            if field.kind != "number" or not isinstance(value, (int, float, str)):
                continue
            si = reader.scalar(dotted, value, field)
            out.append(
                Parameter(
                    dotted,
                    float(si),
                    field.low,
                    field.high,
                    si_unit(field.unit) if field.unit else "-",
                    field.doc or dotted,
                    "vehicle",
                )
            )
    for axle in ("front", "rear"):
        tire = vehicle.tire(axle)
        if tire.pressure is not None:  # MF 6.x: the pressure, a vehicle-file key
            dotted = f"tires.{axle}_pressure"
            field = _schema_field(dotted)
            out.append(
                Parameter(
                    dotted, float(tire.pressure), field.low, field.high, si_unit(field.unit), field.doc, "vehicle"
                )
            )
        for name in TYRE_SCALINGS:
            out.append(
                Parameter(
                    f"tire.{axle}.{name}",
                    float(tire.params[name]),
                    *SCALING_BOUNDS,
                    "-",
                    f"Magic Formula scaling factor {name} of the {axle} tyres",
                    "tyre",
                )
            )
    return out


def run_parameters(initial_speed: float) -> list[Parameter]:
    """The run settings: the initial speed and the steering ratio of the angle input."""
    return [
        Parameter(
            "initial_speed",
            float(initial_speed),
            0.0,
            MAX_INITIAL_SPEED,
            "m/s",
            "forward speed at t = 0 (chassis moving, wheels rolling)",
            "run",
        ),
        Parameter(
            "steering_ratio",
            1.0,
            0.01,
            100.0,
            "-",
            "steering_angle input per mean road-wheel steer angle (1: the input is the road-wheel angle)",
            "run",
        ),
    ]


def changes(parameters, values) -> dict:
    """The vehicle changes (dotted keys, :meth:`Vehicle.with_changes
    <offhighway.vehicle.model.Vehicle.with_changes>`) for the ``values`` (name -> SI value) that
    differ from their parameters' defaults, each checked (a bad value: an
    :class:`~offhighway.errors.InvalidValueError` naming it).  Vehicle-file values carry their SI
    unit; Magic Formula coefficients are SI numbers."""
    from ..vehicle.schema import si_unit

    out = {}
    for par in parameters:
        v = par.check(values.get(par.name, par.default))
        if v == par.default or par.kind == "run":
            continue
        field = _schema_field(par.name) if par.kind == "vehicle" else None
        out[par.name] = f"{v!r} {si_unit(field.unit)}" if field is not None and field.unit else v
    return out
