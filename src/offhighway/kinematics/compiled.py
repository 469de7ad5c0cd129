"""The compiled loop solver by its K&C path: it lives in :mod:`offhighway.suspension.loop_compiled`,
beside the reference solver, below the vehicle package whose strut load needs the motion ratio."""

from ..suspension.loop_compiled import KINDS, available, chain, design_hadamard, pack, residual, residuals, solve

__all__ = ["KINDS", "available", "chain", "design_hadamard", "pack", "residual", "residuals", "solve"]
