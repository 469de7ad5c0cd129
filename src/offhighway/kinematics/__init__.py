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
from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "CURVES": ".bench", "EXTRA_QUANTITIES": ".bench", "QUANTITIES": ".bench", "SIDES": ".bench",
    "SOLVERS": ".bench", "TABLE_QUANTITIES": ".bench", "BenchSolver": ".bench", "HardpointSolver": ".bench",
    "KCTables": ".bench", "Poses": ".bench", "compare": ".bench", "kc_tables": ".bench", "motion_ratio": ".bench",
    "quantities": ".bench",
    "read_kc": ".io", "write_kc": ".io",
    "KinematicsError": ".solver", "Solution": ".solver", "solve": ".solver",
    "TEMPLATES": "..suspension", "DoubleWishbone": "..suspension", "McPherson": "..suspension",
    "SuspensionTemplate": "..suspension", "template_for": "..suspension",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals(), ("interp",))

__all__ = ["kc_tables", "KCTables", "read_kc", "write_kc", "compare", "KinematicsError", "solve", "Solution",
           "Poses", "BenchSolver", "HardpointSolver", "SOLVERS", "TEMPLATES", "SuspensionTemplate",
           "DoubleWishbone", "McPherson", "template_for", "quantities", "interp", "motion_ratio",
           "TABLE_QUANTITIES", "EXTRA_QUANTITIES", "QUANTITIES", "CURVES", "SIDES"]
