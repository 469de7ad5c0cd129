"""offhighway.analysis: linearisation and fixed-step stability of the real-time model (see docs/stability.md).

* :func:`max_stable_step` (pure): the largest step of an explicit method for a set of eigenvalues;
* :func:`map_stable_step`: the same from the Jacobian by the one-step map (any method, incl. semi-implicit);
* :func:`jacobian`, :func:`rt_jacobian`: finite-difference Jacobians (central, Richardson);
* :func:`modes`: eigenvalues, natural frequency, damping ratio, shapes, participation factors;
* :func:`analyse`: linearise a maneuver run at N times, limits per method, critical mode, sensitivities.
"""
from .jacobian import jacobian, rt_jacobian
from .modes import Mode, modes
from .stability import (AMPLIFICATION, MapLimit, StepLimit, amplification, amplification_matrix, classify,
                        map_stable_step, max_stable_step, ray_exit)


def __getattr__(name):   # the run-level API imports the real-time model: load it on demand
    if name in ("analyse", "linearize_run", "linearize", "limits_along", "sensitivities", "RunSampler",
                "explain_divergence", "Linearization", "StabilityReport"):
        from . import along
        return getattr(along, name)
    raise AttributeError(name)


__all__ = ["max_stable_step", "map_stable_step", "StepLimit", "MapLimit", "amplification", "amplification_matrix",
           "classify", "ray_exit", "AMPLIFICATION", "jacobian", "rt_jacobian", "modes", "Mode", "analyse",
           "linearize_run", "linearize", "limits_along", "sensitivities", "RunSampler", "explain_divergence"]
