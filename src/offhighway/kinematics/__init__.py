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
from . import interp
from .bench import (CURVES, EXTRA_QUANTITIES, QUANTITIES, SIDES, SOLVERS, TABLE_QUANTITIES, BenchSolver,
                    HardpointSolver, KCTables, Poses, compare, kc_tables, motion_ratio, quantities)
from .io import read_kc, write_kc
from .solver import KinematicsError, Solution, solve
from ..suspension import TEMPLATES, DoubleWishbone, McPherson, SuspensionTemplate, template_for

__all__ = ["kc_tables", "KCTables", "read_kc", "write_kc", "compare", "KinematicsError", "solve", "Solution",
           "Poses", "BenchSolver", "HardpointSolver", "SOLVERS", "TEMPLATES", "SuspensionTemplate",
           "DoubleWishbone", "McPherson", "template_for", "quantities", "interp", "motion_ratio",
           "TABLE_QUANTITIES", "EXTRA_QUANTITIES", "QUANTITIES", "CURVES", "SIDES"]
