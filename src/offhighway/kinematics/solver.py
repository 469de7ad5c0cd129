"""The suspension loops' Newton solver by its K&C path: it lives in
:mod:`offhighway.suspension.loop_solver`, below the vehicle file that checks a linkage assembles."""

from ..suspension.loop_solver import (
    FD_STEP,
    FINE_STEP,
    KinematicsError,
    MAX_ITER,
    MAX_STEP,
    MAX_UPDATE,
    MIN_STEP,
    SINGULAR,
    Solution,
    TOL,
    derivative5,
    design_sign,
    fine_jacobian,
    finish,
    jacobian,
    solve,
)

__all__ = [
    "FD_STEP",
    "FINE_STEP",
    "KinematicsError",
    "MAX_ITER",
    "MAX_STEP",
    "MAX_UPDATE",
    "MIN_STEP",
    "SINGULAR",
    "Solution",
    "TOL",
    "derivative5",
    "design_sign",
    "fine_jacobian",
    "finish",
    "jacobian",
    "solve",
]
