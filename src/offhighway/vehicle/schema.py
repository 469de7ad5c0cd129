"""The vehicle-file schema: every key, its unit, its default and its check.

A vehicle file is TOML.  Each leaf field is described by a :class:`Field`
whose ``unit`` is an expression over the file's base quantities
(``length``, ``mass``, ``time``, ``angle``, ``force``, ``power``), e.g.
``"force/length"`` for a spring rate.  The ``[units]`` section of a file
chooses the unit of each base quantity (default SI); any numeric value may
also be written as a string with its own unit, e.g. ``"2700 mm"``.

Every number has a physical range (``low`` .. ``high``, SI, inclusive), generous enough
for any agricultural tractor, loader, telehandler, forestry machine or truck, so that a typo
(``m_sp = 4490e30``) is an error naming the key instead of an overflow deep inside a model.

Masses and geometry use the reference study's nomenclature (``m_sp``, ``w_f`` ...).
See ``docs/vehicle-file.md`` for the meaning of each key.
"""

from __future__ import annotations

from dataclasses import MISSING, dataclass, fields
from typing import Any

from ..suspension import TEMPLATES

REQUIRED = object()


@dataclass(frozen=True)
class Field:
    """One leaf of the schema.

    kind: ``"number"``, ``"vector3"``, ``"tensor3"`` (3x3 or 3 diagonal values),
          ``"array"`` (1-D numbers), ``"string"``, ``"path"``.
    unit: unit expression over the base quantities ('' = dimensionless).
    default: value (already SI) or :data:`REQUIRED`.
    check: ``"positive"``, ``"nonnegative"``, ``"fraction"``, ``"finite"``,
           ``"inertia"``, ``"increasing"`` or ``None``.
    choices: valid strings for ``kind="string"``.
    doc: one line with the meaning and the sign convention.
    low, high: physical range of the value (of each element of a vector, array or tensor),
           in SI units, inclusive; ``None`` for strings and paths.
    """

    kind: str
    unit: str = ""
    default: Any = REQUIRED
    check: str | None = "finite"
    choices: tuple[str, ...] = ()
    doc: str = ""
    low: float | None = None
    high: float | None = None


#: a vehicle file larger than this is refused unread [bytes]: the bundled ones are ~10 kB, a file
#: with a spring and a damper table of MAX_TABLE_POINTS each fits; the TOML reader needs ~10 s
#: for a file of this size packed with short numbers, so more would look like a hang
MAX_FILE_BYTES = 1024 * 1024
#: most points of a spring or damper table (a measured curve needs a few hundred)
MAX_TABLE_POINTS = 10_000
#: every hardpoint and body CoG coordinate lies within +-this of the chassis origin [m]
MAX_COORDINATE = 50.0
#: each principal moment I of a body of mass m has its radius of gyration sqrt(I/m) in this
#: range [m]: a 0.1 mm thin rod .. a 50 m long body
GYRATION_RADIUS = (1e-4, 25.0)
#: the tyre property file's parameters the vehicle loader checks: SI range of each
TIRE_PARAMETER_RANGES: dict[str, tuple[float, float, str]] = {
    "UNLOADED_RADIUS": (0.05, 5.0, "m"),
    "VERTICAL_STIFFNESS": (1.0e3, 1.0e9, "N/m"),
    "FNOMIN": (10.0, 1.0e7, "N"),
}

#: SI unit of each base quantity of the schema's unit expressions
SI_UNIT_NAMES = {"length": "m", "mass": "kg", "time": "s", "angle": "rad", "force": "N", "power": "W"}


def si_unit(expr: str) -> str:
    """The SI unit of a schema unit expression, e.g. ``"force/length"`` -> ``"N/m"``."""
    import re

    return re.sub(r"[a-z]+", lambda m: SI_UNIT_NAMES.get(m.group(0), m.group(0)), expr) if expr else "-"


def range_text(spec: "Field") -> str:
    """The physical range of ``spec`` as written in the docs, e.g. ``"100 .. 1e+05 kg"``."""
    if spec.low is None and spec.high is None:
        return "-"
    unit = si_unit(spec.unit)
    text = f"{spec.low:g} .. {spec.high:g}"
    return text if unit == "-" else f"{text} {unit}"


def _mass(doc: str, low: float, high: float) -> Field:
    return Field("number", "mass", check="positive", doc=doc, low=low, high=high)


def _inertia(doc: str) -> Field:
    # entries in kg*m^2; each principal moment is also checked against the body's mass (GYRATION_RADIUS)
    return Field("tensor3", "mass*length^2", check="inertia", doc=doc, low=-1.0e8, high=1.0e8)


def _length(doc: str, low: float, high: float, check: str | None = "finite", **kw: Any) -> Field:
    return Field("number", "length", check=check, doc=doc, low=low, high=high, **kw)


def _point(doc: str, default: Any = None) -> Field:
    return Field("vector3", "length", default=default, doc=doc, low=-MAX_COORDINATE, high=MAX_COORDINATE)


#: names of the bodies with a mass in [masses] and an inertia tensor in [inertias]
BODY_MASS_NAMES: dict[str, str] = {
    "sprung": "m_sp",
    "axle": "m_axle",
    "wheel_f": "m_wheel_f",
    "wheel_r": "m_wheel_r",
    "strut_f": "m_strut_f",
    "strut_r": "m_strut_r",
    "wishbone_up": "m_wishbone_up",
    "wishbone_low": "m_wishbone_low",
    "steer_link": "m_steer_link",
    "steer_cyl": "m_steer_cyl",
}

#: hardpoints each suspension type needs (left side, chassis frame): its template's
SUSPENSION_HARDPOINTS: dict[str, dict[str, str]] = {name: dict(cls.HARDPOINTS) for name, cls in TEMPLATES.items()}

#: most entries of a vehicle file's ``[[added_masses]]``
MAX_ADDED_MASSES = 1000

#: the keys of one ``[[added_masses]]`` entry: a rigid mass fixed to the sprung body
ADDED_MASS_FIELDS: dict[str, Field] = {
    "name": Field(
        "string",
        default=None,
        check=None,
        doc="what it is (front weights, a mounted implement, fuel, the operator); unique; "
        "default `mass N` (N its place in the list, from 1)",
    ),
    "mass": Field("number", "mass", check="positive", low=1.0e-3, high=1.0e6, doc="its mass"),
    "position": Field(
        "vector3",
        "length",
        check="finite",
        low=-MAX_COORDINATE,
        high=MAX_COORDINATE,
        doc="its CoG `[x, y, z]` in the chassis frame; y must be 0 (both models and the "
        "equilibrium take the sprung CoG on the centre plane)",
    ),
    "inertia": Field(
        "vector3",
        "mass*length^2",
        default=(0.0, 0.0, 0.0),
        check="finite",
        low=0.0,
        high=1.0e8,
        doc="principal moments `[Ixx, Iyy, Izz]` about its own CoG, chassis axes (zeros: a point mass); I1 + I2 >= I3",
    ),
}

SCHEMA: dict[str, Any] = {
    "meta": {
        "name": Field("string", default="unnamed vehicle", check=None, doc="display name"),
        "description": Field("string", default="", check=None, doc="free text"),
        "schema_version": Field(
            "number",
            default=1.0,
            low=1.0,
            high=2.0,
            doc="vehicle-file schema version: 1 or 2 (2: a double wishbone's damper "
            "lower point R1 is on the spindle unless damper_mount says otherwise; "
            "1: on the lower wishbone)",
        ),
    },
    "masses": {
        "m_sp": _mass("sprung mass (chassis, engine, cab, transmission) without the front axle housing", 100.0, 1.0e6),
        "m_wheel_f": _mass("one front wheel (tyre + rim)", 1.0, 1.0e4),
        "m_wheel_r": _mass("one rear wheel (tyre + rim)", 1.0, 1.0e4),
        "m_strut_f": _mass("one front wheel structure: upright/spindle with hub and final drive", 1.0, 1.0e4),
        "m_strut_r": _mass("one rear wheel structure: hub and final-drive housing", 1.0, 1.0e4),
        "m_axle": _mass("front axle housing (fixed to the chassis), sprung", 1.0, 2.0e4),
        "m_wishbone_up": _mass("one upper wishbone", 0.1, 5.0e3),
        "m_wishbone_low": _mass("one lower wishbone", 0.1, 5.0e3),
        "m_steer_link": _mass("one steering link (tie rod)", 0.1, 5.0e3),
        "m_steer_cyl": _mass(
            "the moving part (rod) of the steering cylinder; the equilibrium lumps it with "
            "the axle housing (eq A1, ours: not in the reference study's eq 3.7)",
            0.1,
            5.0e3,
        ),
        "perc_sprung": Field(
            "number",
            default=0.5,
            check="fraction",
            low=0.0,
            high=1.0,
            doc="share of wishbone and steering-link mass lumped with the sprung mass "
            "(the reference study's eqs 3.7, 3.9)",
        ),
    },
    # [[added_masses]]: ballast, implements ... combined with the sprung body (vehicle/masses.py)
    "added_masses": "ADDED_MASSES",
    # [tire.front] / [tire.rear]: Magic Formula coefficients replacing the tyre file's (vehicle/changes.py)
    "tire": "TIRE_COEFFICIENTS",
    "geometry": {
        "w": _length("wheelbase", 0.5, 20.0, "positive"),
        "w_f": _length(
            "longitudinal distance from the sprung-mass CoG back to the front axle (0 < w_f < w)",
            0.01,
            20.0,
            "positive",
        ),
        "h_cog": _length("sprung-mass CoG height above ground (design)", 0.05, 10.0, "positive"),
        "x_axle_cog": _length(
            "x of the front-axle-housing CoG in the chassis frame (ahead of the front axle +); "
            "the reference study's `x_axle_CoG` (eqs 3.10-3.11, distance behind the front axle line) "
            "is `-x_axle_cog`",
            -MAX_COORDINATE,
            MAX_COORDINATE,
        ),
        "z_axle_cog": _length("height of the front-axle-housing CoG above ground (design)", 0.01, 10.0, "positive"),
        "track_f": _length("front track, wheel centre to wheel centre", 0.2, 10.0, "positive"),
        "track_r": _length("rear track, wheel centre to wheel centre", 0.2, 10.0, "positive"),
        "overall_width": _length("overall vehicle width", 0.2, 20.0, "positive"),
        "g": Field(
            "number",
            "length/time^2",
            default=9.81,
            check="positive",
            doc="gravity (the Moon's to 10 g)",
            low=0.1,
            high=100.0,
        ),
        "seat_point": _point(
            "driver's seat reference point (ISO 2631 input), chassis frame; default (-w + 0.65, 0, h_cog + 0.9)"
        ),
    },
    "inertias": {
        f"I_{name[2:]}": _inertia(f"inertia tensor of {body} about its own CoG, chassis axes")
        for body, name in BODY_MASS_NAMES.items()
    },
    "cogs": {
        body: _point(f"CoG of {body} in the chassis frame (default derived from hardpoints)")
        for body in BODY_MASS_NAMES
        if body not in ("sprung", "axle")
    },
    "front_suspension": {
        "type": Field(
            "string",
            default="double_wishbone",
            check=None,
            choices=tuple(SUSPENSION_HARDPOINTS),
            doc="suspension template",
        ),
        "travel_min": _length("rebound travel limit of the wheel centre (negative, m)", -1.0, 0.0),
        "travel_max": _length("bump travel limit of the wheel centre (positive, m)", 0.0, 1.0),
        "damper_mount": Field(
            "string",
            default=None,
            check=None,
            choices=("spindle", "lower_wishbone", "upper_wishbone"),
            doc="the body the damper's lower point R1 is on (double wishbone); default "
            "spindle (the reference study's template) in schema_version 2 files, lower_wishbone "
            "in version 1 files; a McPherson strut's R1 is on the upright",
        ),
        "hardpoints": "HARDPOINTS",
        "hardpoints_right": "HARDPOINTS_OPTIONAL",
        # the hydro-pneumatic strut (SI numbers or strings with units), read by offhighway.suspension.hydropneumatic;
        # see docs/hydropneumatic.md
        "strut": "STRUT_OPTIONAL",
        # the bump and rebound stops at the travel limits (suspension/end_stops.py)
        "end_stops": {
            "bump_clearance": Field(
                "number",
                "length",
                default=0.0,
                check="nonnegative",
                low=0.0,
                high=1.0,
                doc="wheel travel beyond travel_max at which the bump stop starts to act",
            ),
            "rebound_clearance": Field(
                "number",
                "length",
                default=0.0,
                check="nonnegative",
                low=0.0,
                high=1.0,
                doc="wheel travel beyond travel_min (downwards) at which the rebound stop acts",
            ),
            "stiffness": Field(
                "number",
                "force/length",
                default=1.0e6,
                check="positive",
                low=1.0e2,
                high=1.0e10,
                doc="stop stiffness at the wheel centre, in wheel travel (elastic buffer)",
            ),
            "damping": Field(
                "number",
                "force*time/length",
                default=5.0e3,
                check="nonnegative",
                low=0.0,
                high=1.0e7,
                doc="stop damping at the wheel centre, in wheel travel (only in contact)",
            ),
            "damping_ramp": Field(
                "number",
                "length",
                default=0.005,
                check="positive",
                low=1.0e-5,
                high=1.0,
                doc="penetration over which the stop's damping fades in (no force jump)",
            ),
        },
        "spring": {
            "type": Field(
                "string",
                default="linear",
                check=None,
                choices=("linear", "table"),
                doc="linear: rate + force_at_design; table: length -> force",
            ),
            "rate": Field(
                "number",
                "force/length",
                default=None,
                check="positive",
                low=10.0,
                high=1.0e9,
                doc="spring rate along R1-R2",
            ),
            "force_at_design": Field(
                "number",
                "force",
                default=None,
                check="nonnegative",
                low=0.0,
                high=1.0e7,
                doc="spring force (compression +) at the design length |R1-R2|",
            ),
            "length": Field(
                "array",
                "length",
                default=None,
                check="increasing",
                low=1.0e-3,
                high=20.0,
                doc="table: spring length R1-R2",
            ),
            "force": Field(
                "array", "force", default=None, doc="table: spring force, compression +", low=-1.0e7, high=1.0e7
            ),
        },
        "damper": {
            "type": Field(
                "string",
                default="linear",
                check=None,
                choices=("linear", "table"),
                doc="linear: coefficient; table: velocity -> force",
            ),
            "coefficient": Field(
                "number",
                "force*time/length",
                default=None,
                check="positive",
                low=1.0,
                high=1.0e7,
                doc="damping coefficient along R1-R2",
            ),
            "velocity": Field(
                "array",
                "length/time",
                default=None,
                check="increasing",
                low=-100.0,
                high=100.0,
                doc="table: extension velocity (rebound +)",
            ),
            "force": Field(
                "array",
                "force",
                default=None,
                low=-1.0e7,
                high=1.0e7,
                doc="table: damper force resisting the motion (rebound/tension +)",
            ),
        },
    },
    "steering": {
        "stroke": Field(
            "number",
            "length",
            check="positive",
            low=1.0e-3,
            high=2.0,
            doc="steering-cylinder rod travel each way from centre (rack travel limit)",
        ),
        "axis": Field(
            "vector3",
            "",
            default=(0.0, 1.0, 0.0),
            low=-1.0e3,
            high=1.0e3,
            doc="direction of rack travel in the chassis frame (positive = +rack)",
        ),
    },
    "drive": {
        "layout": Field("string", default="4wd", check=None, choices=("4wd", "rwd"), doc="driven axles"),
        "front_torque_share": Field(
            "number",
            default=0.4,
            check="fraction",
            low=0.0,
            high=1.0,
            doc="share of drive torque to the front axle (4wd)",
        ),
        "engine_power": Field("number", "power", check="positive", doc="rated engine power", low=100.0, high=1.0e7),
        "max_wheel_torque": Field(
            "number",
            "force*length",
            check="positive",
            low=1.0,
            high=1.0e7,
            doc="total drive torque limit at the wheels",
        ),
        "max_brake_torque": Field(
            "number",
            "force*length",
            check="positive",
            low=1.0,
            high=1.0e7,
            doc="total brake torque limit at the wheels",
        ),
        "brake_front_share": Field(
            "number", default=0.0, check="fraction", low=0.0, high=1.0, doc="share of brake torque at the front wheels"
        ),
    },
    "tires": {
        "front": Field("path", check=None, doc=".tir file of the front tyres (relative to the vehicle file)"),
        "rear": Field("path", check=None, doc=".tir file of the rear tyres (relative to the vehicle file)"),
        "front_pressure": Field(
            "number",
            "force/length^2",
            default=None,
            check="positive",
            low=1.0e4,
            high=1.0e7,
            doc="inflation pressure of the front tyres (MF 6.x files only; default the "
            "file's INFLPRES); the Magic Formula clips it to PRESMIN..PRESMAX",
        ),
        "rear_pressure": Field(
            "number",
            "force/length^2",
            default=None,
            check="positive",
            low=1.0e4,
            high=1.0e7,
            doc="inflation pressure of the rear tyres (as front_pressure)",
        ),
    },
    "rear_axle": {
        "type": Field(
            "string",
            default="rigid",
            check=None,
            choices=("rigid",),
            doc="rear axle: rigid to the chassis (unsuspended)",
        ),
        "wheel_center_z": _length("rear wheel-centre height above ground (design)", 0.05, 5.0, "positive"),
    },
}


DOC_INTRO = """# The vehicle file

A vehicle is described once, in one TOML file; every model (multibody,
real-time) is derived from it. `offhighway.load_vehicle(path)` reads and
validates it; `offhighway.load_vehicle()` loads the bundled default tractor
(`src/offhighway/data/default_tractor.toml`, its assumptions in
`default_tractor.md` beside it). Start a new vehicle by copying that file.

## Conventions

* **Units.** Inside the program everything is SI. A file may choose the unit
  of each base quantity in a `[units]` section (`length`, `mass`, `time`,
  `angle`, `force`, `power`; e.g. `length = "mm"`); each key's unit below is
  written in those base quantities. A single value may also carry its own unit
  as a string: `w = "2700 mm"`, `rate = "250 N/mm"`. Known symbols: kg g t lb,
  m mm cm km in ft, s ms min h, rad deg, N kN lbf kgf, W kW hp, Pa kPa MPa bar
  psi, Hz; combine with `*`, `/` and `^`.
* **Axes.** Chassis frame per ISO 8855: x forward, y left, z up; origin on the
  ground below the midpoint of the front wheel centres, vehicle at rest in its
  design position. Hardpoints are the **left** front wheel's; the right side
  is mirrored (y -> -y) unless `[front_suspension.hardpoints_right]` is given.
* **Inertia tensors** are about the body's own CoG in chassis axes, written
  `[Ixx, Iyy, Izz]` (principal, aligned with the chassis) or as a 3x3 list of
  rows of the tensor (off-diagonal entries are the tensor's, i.e. `-∫xy dm`).
  They must be symmetric, positive definite, and satisfy I1 + I2 >= I3.
* **Body CoGs** default to: sprung `(-w_f, 0, h_cog)`, axle
  `(x_axle_cog, 0, z_axle_cog)`, front wheel at `A`, upright at the centroid of
  `K, D, A`, wishbones at the centroid of their three points, steering link at
  the middle of `M–N`, steering-cylinder rod at `(N_x, 0, N_z)`, rear wheel and
  hub at `(-w, track_r/2, wheel_center_z)`. Override any in `[cogs]`.
* **Spring** force is positive in compression (it pushes R1 and R2 apart);
  **damper** force is positive in rebound (it resists extension). A table
  spring's force must fall strictly as it lengthens; a table damper's force
  must have the sign of the velocity.
* **Physical ranges.** Every number must be finite and lie within its key's
  *range* below (SI, inclusive; for a vector, an array or a tensor: each
  element). The ranges are generous -- they cover any agricultural tractor,
  loader, telehandler, forestry machine or truck -- so that a slip such as
  `m_sp = 4490e30` or a length in mm in a file of metres is an error naming the
  key, not an overflow deep inside a model. Further: each hardpoint and CoG
  coordinate within +-{MAX_COORDINATE:g} m of the chassis origin; each body's principal
  moments of inertia I with radii of gyration sqrt(I/m) of {GYR_LO:g} .. {GYR_HI:g} m
  for its mass m; a spring or damper table of at most {MAX_TABLE_POINTS} points;
  the tyre files' {TIRE_RANGES}.
* **File.** A vehicle file is UTF-8 text (a byte-order mark is allowed) of at
  most {MAX_MIB} MiB; a tyre file is a regular file of at most the same size. A
  value with its own unit is at most 100 characters; a unit's powers are at most
  9 (`m^2`, `s^-2`); a `[units]` base unit is 1e-9 .. 1e9 times its SI unit.
* **Errors.** An unknown key (typo), a missing field, a unit that cannot be
  converted, a value that is not a number (a string, a table, a date,
  `true`/`false`), a NaN/inf or out-of-range value, a zero/negative mass or
  inertia, a NaN or coincident hardpoint, a linkage locked at its design
  position, `perc_sprung` outside [0, 1], inconsistent track/hardpoints, a file
  that is not UTF-8 or not TOML, a tyre file that is missing, a directory or
  not a tyre property file: each raises a typed `offhighway.errors.InputError`
  subclass whose message names the file, the field and the value in one line
  (a tyre file's error names the vehicle's `tires.front`/`tires.rear` as well).

## Keys

"""


def describe_markdown() -> str:
    """``docs/vehicle-file.md``: the conventions and every key as Markdown tables (unit, default,
    physical range, meaning).

    Regenerate the doc with ``offhighway vehicle schema > docs/vehicle-file.md``.
    """
    from ..suspension.hydropneumatic import STRUT_TYPE as HYDRO_TYPE

    tire_ranges = ", ".join(
        f"`{name}` {lo:g} .. {hi:g} {unit}" for name, (lo, hi, unit) in TIRE_PARAMETER_RANGES.items()
    )
    lines: list[str] = [
        DOC_INTRO.format(
            MAX_COORDINATE=MAX_COORDINATE,
            GYR_LO=GYRATION_RADIUS[0],
            GYR_HI=GYRATION_RADIUS[1],
            MAX_TABLE_POINTS=MAX_TABLE_POINTS,
            TIRE_RANGES=tire_ranges,
            MAX_MIB=MAX_FILE_BYTES // 1024**2,
        )
    ]

    def walk(prefix: str, table: dict[str, Any]) -> None:
        rows = []
        subs = []
        for key, spec in table.items():
            if isinstance(spec, dict):
                subs.append((f"{prefix}.{key}" if prefix else key, spec))
            elif spec == "ADDED_MASSES":  # an array of tables: its own section below
                continue
            elif spec == "STRUT_OPTIONAL":
                rows.append(
                    f"| `{key}` | SI or unit strings | optional | see below | the hydro-pneumatic strut, table "
                    f'`[{prefix}.{key}]` with `type = "{HYDRO_TYPE}"` (see below and '
                    "docs/hydropneumatic.md) |"
                )
            elif isinstance(spec, str):
                rows.append(
                    f"| `{key}` | length (m) | {'required' if spec == 'HARDPOINTS' else 'mirrored from the left'} "
                    f"| -{MAX_COORDINATE:g} .. {MAX_COORDINATE:g} m | table of hardpoints `NAME = [x, y, z]` "
                    "(see below) |"
                )
            else:
                default = (
                    "required"
                    if spec.default is REQUIRED
                    else ("derived" if spec.default is None else f"`{spec.default}`")
                )
                unit = spec.unit or "-"
                extra = f" One of {', '.join(repr(c) for c in spec.choices)}." if spec.choices else ""
                rows.append(f"| `{key}` | {unit} | {default} | {range_text(spec)} | {spec.doc}.{extra} |")
        if rows:
            lines.extend(
                [
                    f"### `[{prefix}]`",
                    "",
                    "| key | unit | default | range (SI) | meaning |",
                    "| --- | --- | --- | --- | --- |",
                    *rows,
                    "",
                ]
            )
        for name, sub in subs:
            walk(name, sub)

    walk("", {k: v for k, v in SCHEMA.items()})
    lines.extend(
        [
            "### `[[added_masses]]` (optional, any number)",
            "",
            "`added_masses` is an array of tables: rigid masses fixed to the sprung body (ballast, an "
            "implement, fuel, an operator), at most "
            f"{MAX_ADDED_MASSES}. The loaded vehicle combines them with the bare sprung body of "
            "`[masses]`, `[geometry]` and `[inertias]` by the parallel-axis theorem "
            '(`offhighway.vehicle.masses`): `Vehicle.masses["m_sp"]`, `geometry["w_f"]`, '
            '`geometry["h_cog"]`, `bodies["sprung"]` and the equilibrium, both models and '
            "everything downstream see the combined body; the file keeps the bare body "
            "(`Vehicle.bare_sprung`) and the list (`Vehicle.added_masses`). The seat point's "
            "default follows the bare body's `h_cog` (the seat is on the chassis). The combined "
            "CoG must lie between the axles and at least 0.05 m above the ground. "
            "`Vehicle.with_masses([...])` adds entries; `offhighway vehicle derive --add-mass`.",
            "",
            "```toml",
            "[[added_masses]]",
            'name = "front weights"',
            "mass = 800.0",
            "position = [0.9, 0.0, 0.75]",
            "inertia = [150.0, 40.0, 150.0]",
            "```",
            "",
            "| key | unit | default | range (SI) | meaning |",
            "| --- | --- | --- | --- | --- |",
        ]
    )
    for key, spec in ADDED_MASS_FIELDS.items():
        default = (
            "required"
            if spec.default is REQUIRED
            else ("derived" if spec.default is None else f"`{list(spec.default)}`")
        )
        lines.append(f"| `{key}` | {spec.unit or '-'} | {default} | {range_text(spec)} | {spec.doc}. |")
    lines.append("")
    lines.extend(
        [
            "### `[tire.front]`, `[tire.rear]` (optional)",
            "",
            "`tire` holds, per axle, Magic Formula coefficients that replace the tyre file's for "
            "that axle's tyres: any "
            "scaling factor (`LMUY`, `LKY`, `LFZO` ...) or coefficient (`PDY1`, `PKY1` ...) of "
            "the tyre model, as an SI number (the value the tyre's `params` hold after its "
            "`[UNITS]` conversion; the file's `[units]` do not apply). Each is checked against "
            "the plausibility limits of a tyre file's value, and the changed tyre is evaluated "
            "where it is valid. `Vehicle.tire(axle)` returns the changed tyre, so both models, "
            "the static equilibrium and a saved file see the same one. The dotted key "
            "`tire.front.LMUY` of a study variable, a batch variant, an FMU parameter, "
            "`Vehicle.with_changes` and `vehicle derive --set` is this table's key.",
            "",
            "```toml",
            "[tire.front]",
            "LMUY = 0.9      # 10 % less lateral grip",
            "```",
            "",
        ]
    )
    for stype, names in SUSPENSION_HARDPOINTS.items():
        lines.extend([f'### Hardpoints of `type = "{stype}"`', "", "| name | meaning |", "| --- | --- |"])
        lines.extend(f"| `{n}` | {m} |" for n, m in names.items())
        lines.append("")
    from ..suspension.hydropneumatic import ORIFICE_RANGES, PARAMETER_DOCS, PARAMETER_RANGES, HydroStrut

    defaults = {f.name: f.default for f in fields(HydroStrut)}
    defaults["rod_diameter"] = 0.0  # the reader's default: single-acting
    lines.extend(
        [
            f'### `[front_suspension.strut]` (`type = "{HYDRO_TYPE}"`, SI or unit strings)',
            "",
            "Each value is a number in the SI unit of the table (whatever `[units]` says) or a string "
            'with its unit: `precharge_pressure = "25 bar"`, `accumulator_volume = "1.4 l"`, '
            '`bump_area = "45 mm^2"`, `pump_flow = "0.9 l/min"`, temperatures in `K`. The strut\'s '
            "design state is at the stand-in spring's force at the design length; the load it is "
            "checked at (precharge below the levelled static pressure) is the vehicle's own static "
            "front-corner load over the motion ratio (docs/hydropneumatic.md).",
            "",
            "| key | unit | default | range (SI) | meaning | typical |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
    )
    for name, (unit, meaning, typical) in PARAMETER_DOCS.items():
        d = defaults.get(name, MISSING)
        d = "required" if d is MISSING else (f"`{d}`" if d is not None else "-")
        if name in PARAMETER_RANGES:
            lo, hi = PARAMETER_RANGES[name]
            rng = f"{lo:g} .. {hi:g}"
        elif unit == "table":
            rng = "; ".join(f"{k} {lo:g} .. {hi:g}" for k, (lo, hi) in ORIFICE_RANGES.items())
        else:
            rng = "-"
        lines.append(f"| `{name}` | {unit} | {d} | {rng} | {meaning} | {typical} |")
    from ..suspension.strut_types import strut_types

    lines.append("")
    for kind in strut_types().values():  # the other strut laws' own tables
        if kind.reference:
            lines.append(kind.reference)
    return "\n".join(lines)
