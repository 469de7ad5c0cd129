"""ISO 2631-1 whole-body vibration: frequency weightings and evaluation values."""

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "SEATED_HEALTH_K": ".metrics",
    "combine_axes": ".metrics",
    "crest_factor": ".metrics",
    "evaluate": ".metrics",
    "mtvv": ".metrics",
    "rms": ".metrics",
    "running_rms": ".metrics",
    "vdv": ".metrics",
    "weighted_rms": ".metrics",
    "PARAMETERS": ".weighting",
    "analog": ".weighting",
    "digital_sos": ".weighting",
    "frequency_weighting": ".weighting",
    "weight": ".weighting",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .metrics import (
        SEATED_HEALTH_K as SEATED_HEALTH_K,
        combine_axes as combine_axes,
        crest_factor as crest_factor,
        evaluate as evaluate,
        mtvv as mtvv,
        rms as rms,
        running_rms as running_rms,
        vdv as vdv,
        weighted_rms as weighted_rms,
    )
    from .weighting import (
        PARAMETERS as PARAMETERS,
        analog as analog,
        digital_sos as digital_sos,
        frequency_weighting as frequency_weighting,
        weight as weight,
    )


__all__ = [
    "frequency_weighting",
    "weighted_rms",
    "weight",
    "analog",
    "digital_sos",
    "PARAMETERS",
    "running_rms",
    "mtvv",
    "vdv",
    "crest_factor",
    "combine_axes",
    "evaluate",
    "rms",
    "SEATED_HEALTH_K",
]
