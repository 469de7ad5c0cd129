"""offhighway.analysis: linearisation and fixed-step stability of the real-time model (see docs/stability.md).

* :func:`max_stable_step` (pure): the largest step of an explicit method for a set of eigenvalues;
* :func:`map_stable_step`: the same from the Jacobian by the one-step map (any method, incl. semi-implicit);
* :func:`jacobian`, :func:`rt_jacobian`: finite-difference Jacobians (central, Richardson);
* :func:`modes`: eigenvalues, natural frequency, damping ratio, shapes, participation factors;
* :func:`analyse`: linearise a maneuver run at N times, limits per method, critical mode, sensitivities.
"""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "jacobian": ".jacobian",
    "rt_jacobian": ".jacobian",
    "Mode": ".modes",
    "modes": ".modes",
    "AMPLIFICATION": ".stability",
    "MapLimit": ".stability",
    "StepLimit": ".stability",
    "amplification": ".stability",
    "amplification_matrix": ".stability",
    "classify": ".stability",
    "map_stable_step": ".stability",
    "max_stable_step": ".stability",
    "ray_exit": ".stability",
}
# the run-level API imports the real-time model
_NAMES.update(
    {
        name: ".along"
        for name in (
            "analyse",
            "linearize_run",
            "linearize",
            "limits_along",
            "sensitivities",
            "RunSampler",
            "explain_divergence",
            "Linearization",
            "StabilityReport",
        )
    }
)
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .jacobian import jacobian as jacobian, rt_jacobian as rt_jacobian
    from .modes import Mode as Mode, modes as modes
    from .stability import (
        AMPLIFICATION as AMPLIFICATION,
        MapLimit as MapLimit,
        StepLimit as StepLimit,
        amplification as amplification,
        amplification_matrix as amplification_matrix,
        classify as classify,
        map_stable_step as map_stable_step,
        max_stable_step as max_stable_step,
        ray_exit as ray_exit,
    )


__all__ = [
    "max_stable_step",
    "map_stable_step",
    "StepLimit",
    "MapLimit",
    "amplification",
    "amplification_matrix",
    "classify",
    "ray_exit",
    "AMPLIFICATION",
    "jacobian",
    "rt_jacobian",
    "modes",
    "Mode",
    "analyse",
    "linearize_run",
    "linearize",
    "limits_along",
    "sensitivities",
    "RunSampler",
    "explain_divergence",
]
