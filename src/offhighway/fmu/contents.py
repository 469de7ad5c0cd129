"""Where an FMU keeps what it embeds, and the inputs every FMU has.

The FMU's ``resources/`` folder holds the pythonfmu entry script (:data:`SCRIPT_NAME`) and the
folder :data:`DATA_DIR` with :data:`CONFIG_NAME` (what :func:`~offhighway.fmu.export.export` chose:
step, method, outputs, parameters, road), the vehicle file (:data:`VEHICLE_NAME`), its tyre
files (``tires/front.tir``, ``tires/rear.tir``), a surrogate strut's weights file
(:data:`STRUT_WEIGHTS_NAME`) and, for a road file, that file.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

#: the FMU's model name (and pythonfmu's model identifier: the binary's name)
MODEL_NAME = "OffhighwayRT"
#: the entry script pythonfmu loads (its class :data:`MODEL_NAME` is the slave)
SCRIPT_NAME = "offhighway_rt.py"
#: the folder of embedded data under ``resources/``
DATA_DIR = "offhighway_fmu"
CONFIG_NAME = "config.json"
VEHICLE_NAME = "vehicle.toml"
TIRES_DIR = "tires"
#: a surrogate front strut's weights file (``[front_suspension.strut] weights`` rewritten to it)
STRUT_WEIGHTS_NAME = "strut_weights.npz"


def strut_file_name(key: str, path) -> str:
    """The embedded name of a file the strut's table names under ``key`` (its ``files()``):
    ``strut_<key><suffix>`` (the weights: :data:`STRUT_WEIGHTS_NAME`)."""
    from pathlib import Path

    return f"strut_{key}{Path(str(path)).suffix}"


#: the config's format (bumped when its keys change)
CONFIG_FORMAT = 1

SCRIPT_TEXT = f'''"""pythonfmu entry of an offhighway real-time model FMU (needs Python with offhighway installed)."""
from offhighway.fmu.slave import OffhighwaySlave, hold_namespace

# pythonfmu 0.7 re-runs this script at each instantiation and then releases a reference to this
# namespace that it never took; one taken here per run keeps the namespace (and the slave class)
hold_namespace(globals())


class {MODEL_NAME}(OffhighwaySlave):
    """The offhighway real-time vehicle model; the vehicle and road are in resources/{DATA_DIR}."""
'''


@dataclass(frozen=True)
class InputSpec:
    """One FMU input: ``name``, its ``start`` value, bounds ``low``/``high`` (None: none),
    ``unit`` and ``doc`` (meaning and sign convention)."""

    name: str
    start: float
    low: float | None
    high: float | None
    unit: str
    doc: str

    def to_dict(self) -> dict:
        return asdict(self)


def input_specs(vehicle, max_road: float) -> list[InputSpec]:
    """The inputs of an FMU of ``vehicle``, in value-reference order (the slave relies on it):
    rack, steering angle, drive and brake torque, the four road heights."""
    d = vehicle.drive
    stroke = float(vehicle.steering.stroke)
    specs = [
        InputSpec(
            "rack",
            0.0,
            -stroke,
            stroke,
            "m",
            "rack travel, left + (steers left); reached linearly over the communication step",
        ),
        InputSpec(
            "steering_angle",
            0.0,
            None,
            None,
            "rad",
            "steering angle, left +: steering_ratio x the mean road-wheel steer angle; added to rack "
            "through the K&C steering gain (rack + steering_angle / steering_ratio * rack_per_rad)",
        ),
        InputSpec(
            "drive_torque",
            0.0,
            -float(d.max_wheel_torque),
            float(d.max_wheel_torque),
            "N*m",
            "drive torque of all wheels together (split by the vehicle's drive section), + drives forward; "
            "held over the communication step",
        ),
        InputSpec(
            "brake_torque",
            0.0,
            0.0,
            float(d.max_brake_torque),
            "N*m",
            "brake torque of all wheels together (>= 0; opposes each wheel's spin); held over the step",
        ),
    ]
    for w in ("fl", "fr", "rl", "rr"):
        specs.append(
            InputSpec(
                f"road.{w}",
                0.0,
                -max_road,
                max_road,
                "m",
                f"road height under the {w} wheel added to the embedded road, up +; "
                "reached linearly over the communication step",
            )
        )
    return specs
