"""``offhighway.simulate(vehicle, maneuver, model="rt"|"mb", ...)``: one entry point for every model.

Models register themselves in :data:`MODELS` (name -> "module:function"); each
function has the signature ``run(vehicle, maneuver, **options) -> Result``.
"""
from __future__ import annotations

import importlib
from typing import Any

from .errors import InvalidValueError
from .result import Result

#: the model a run uses unless told otherwise (the command line's default too)
DEFAULT_MODEL = "rt"

#: model name -> "module:function" implementing it
MODELS: dict[str, str] = {
    "mb": "offhighway.multibody:simulate_mb",
    "rt": "offhighway.realtime:simulate_rt",
}


def simulate(vehicle, maneuver, model: str = DEFAULT_MODEL, **options: Any):
    """Run ``maneuver`` (a :class:`~offhighway.maneuvers.Maneuver` or a standard name) on ``vehicle``.

    ``model``: ``"rt"`` (real-time functional model) or ``"mb"`` (Exudyn multibody
    reference).  Options are passed to the model (e.g. ``method="rk4"``, ``step=1e-3``).
    The tilt table (``"tilt-table"``) is no time history: it returns a
    :class:`~offhighway.tilt.TiltTableResult` (:func:`offhighway.tilt.tilt_table`).
    """
    if model not in MODELS:
        raise InvalidValueError("<argument>", "model", model, f"must be one of {sorted(MODELS)}")
    if isinstance(maneuver, str):
        from .maneuvers import standard
        maneuver = standard(maneuver, vehicle)
    from .maneuvers.tilt_table import TiltTable
    if isinstance(maneuver, TiltTable):      # a sequence of static states, not a time history
        from .tilt import tilt_table
        return tilt_table(vehicle, maneuver, models=(model,), **options)
    module_name, func_name = MODELS[model].split(":")
    run = getattr(importlib.import_module(module_name), func_name)
    return run(vehicle, maneuver, **options)
