"""offhighway.kinematics: suspension kinematics from hardpoints and the virtual K&C bench.

::

    import offhighway as oh
    veh = oh.load_vehicle()
    kc = oh.kinematics.kc_tables(veh, travel=(-0.05, 0.05, 41), rack=(-0.12, 0.12, 21))
    kc.get("left", "camber")            # (41, 21) array [travel, rack], rad
    kc.curve("roll_centre_height")      # vs kc.travel, m
    kc.write("kc.npz"); kc2 = oh.kinematics.read_kc("kc.npz")

Definitions, sign conventions and the file format: ``docs/kinematics.md`` and
:mod:`offhighway.kinematics.bench`.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "CURVES": ".tables",
    "EXTRA_QUANTITIES": ".tables",
    "QUANTITIES": ".tables",
    "SIDES": ".tables",
    "SOLVERS": ".bench",
    "TABLE_QUANTITIES": ".tables",
    "BenchSolver": ".bench",
    "HardpointSolver": ".bench",
    "KCTables": ".tables",
    "Poses": ".bench",
    "compare": ".bench",
    "kc_tables": ".bench",
    "motion_ratio": "..suspension.motion",
    "quantities": ".bench",
    "read_kc": ".io",
    "write_kc": ".io",
    "KinematicsError": ".solver",
    "Solution": ".solver",
    "solve": ".solver",
    "TEMPLATES": "..suspension",
    "DoubleWishbone": "..suspension",
    "McPherson": "..suspension",
    "SuspensionTemplate": "..suspension",
    "template_for": "..suspension",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals(), ("interp",))

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from ..suspension import (
        DoubleWishbone as DoubleWishbone,
        McPherson as McPherson,
        SuspensionTemplate as SuspensionTemplate,
        TEMPLATES as TEMPLATES,
        template_for as template_for,
    )
    from ..suspension.motion import motion_ratio as motion_ratio
    from .bench import (
        BenchSolver as BenchSolver,
        HardpointSolver as HardpointSolver,
        Poses as Poses,
        SOLVERS as SOLVERS,
        compare as compare,
        kc_tables as kc_tables,
        quantities as quantities,
    )
    from .io import read_kc as read_kc, write_kc as write_kc
    from .solver import KinematicsError as KinematicsError, Solution as Solution, solve as solve
    from .tables import (
        CURVES as CURVES,
        EXTRA_QUANTITIES as EXTRA_QUANTITIES,
        KCTables as KCTables,
        QUANTITIES as QUANTITIES,
        SIDES as SIDES,
        TABLE_QUANTITIES as TABLE_QUANTITIES,
    )


__all__ = [
    "kc_tables",
    "KCTables",
    "read_kc",
    "write_kc",
    "compare",
    "KinematicsError",
    "solve",
    "Solution",
    "Poses",
    "BenchSolver",
    "HardpointSolver",
    "SOLVERS",
    "TEMPLATES",
    "SuspensionTemplate",
    "DoubleWishbone",
    "McPherson",
    "template_for",
    "quantities",
    "interp",
    "motion_ratio",
    "TABLE_QUANTITIES",
    "EXTRA_QUANTITIES",
    "QUANTITIES",
    "CURVES",
    "SIDES",
]
