"""``offhighway.simulate(vehicle, maneuver, model="rt"|"mb", ...)``: one entry point for every model.

Models register themselves in :data:`MODELS` (name -> "module:function"); each
function has the signature ``run(vehicle, maneuver, **options) -> Result``.

A real-time run that fails -- it diverged, oscillated at the step rate, or a travel left the K&C
tables -- with a fixed step beyond the largest stable step of its method at the start state
(:mod:`offhighway.analysis`: the model linearised there, only on failure) names that as the likely
cause at the front of the error's message.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any, Mapping

from .errors import InvalidValueError, KinematicRangeError, SimulationError

if TYPE_CHECKING:
    from .maneuvers.standard import Maneuver
    from .maneuvers.tilt_table import TiltTable
    from .result import Result
    from .tilt import TiltTableResult
    from .vehicle.model import Vehicle

#: the model a run uses unless told otherwise (the command line's default too)
DEFAULT_MODEL = "rt"

#: model name -> "module:function" implementing it
MODELS: dict[str, str] = {
    "mb": "offhighway.multibody:simulate_mb",
    "rt": "offhighway.realtime:simulate_rt",
}


def simulate(
    vehicle: Vehicle, maneuver: Maneuver | TiltTable | str, model: str = DEFAULT_MODEL, **options: Any
) -> Result | TiltTableResult:
    """Run ``maneuver`` (a :class:`~offhighway.maneuvers.Maneuver` or a standard name) on ``vehicle``.

    ``model``: ``"rt"`` (real-time functional model) or ``"mb"`` (Exudyn multibody
    reference).  Options are passed to the model (e.g. ``method="rk4"``, ``step=1e-3``).
    The tilt table (``"tilt-table"``) is no time history: it returns a
    :class:`~offhighway.tilt.TiltTableResult` (:func:`offhighway.tilt.tilt_table`).
    """
    if model not in MODELS:
        raise InvalidValueError("<argument>", "model", model, f"must be one of {sorted(MODELS)}")
    if isinstance(maneuver, str):
        from .maneuvers.standard import standard

        maneuver = standard(maneuver, vehicle)
    from .maneuvers.tilt_table import TiltTable

    if isinstance(maneuver, TiltTable):  # a sequence of static states, not a time history
        from .tilt import tilt_table

        return tilt_table(vehicle, maneuver, models=(model,), **options)
    module_name, func_name = MODELS[model].split(":")
    run = getattr(importlib.import_module(module_name), func_name)
    try:
        result: Result = run(vehicle, maneuver, **options)
        return result
    except SimulationError as exc:
        if model == "rt":
            _name_unstable_step(exc, vehicle, maneuver, options)
        raise


def unstable_start_step(vehicle: Vehicle, maneuver: Maneuver, method: str, step: float) -> float | None:
    """The largest stable step [s] of ``method`` for the real-time model at the start state of
    ``maneuver`` (:func:`offhighway.analysis.along.step_limit` at the linearisation there) when
    ``step`` [s] exceeds it, else None."""
    from .analysis.along import RunSampler, linearize, step_limit

    lin = linearize(*RunSampler(vehicle, maneuver).state_at(0.0))
    h_max, _index = step_limit(lin, method)
    return float(h_max) if step > h_max else None


def _name_unstable_step(exc: SimulationError, vehicle: Vehicle, maneuver: Maneuver, options: Mapping[str, Any]) -> None:
    """Put "step X exceeds the largest stable step Y for METHOD at the start state" in front of the
    message of a failed real-time run (divergence, oscillation, off the K&C tables) whose step does."""
    from .realtime import DEFAULT_METHOD, DEFAULT_STEP
    from .realtime.run import StepDivergedError

    if not isinstance(exc, (StepDivergedError, KinematicRangeError)):
        return
    method = options.get("method", DEFAULT_METHOD)
    step = float(options.get("step", DEFAULT_STEP))
    try:
        h_max = unstable_start_step(vehicle, maneuver, method, step)
    except Exception:  # noqa: BLE001 (the run's own error is the one to report)
        return
    if h_max is not None:
        exc.args = (
            f"step {step * 1e3:.3g} ms exceeds the largest stable step {h_max * 1e3:.3g} ms for "
            f"{method} at the start state: {exc}",
        ) + exc.args[1:]
