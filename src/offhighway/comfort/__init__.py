"""ISO 2631-1 whole-body vibration: frequency weightings and evaluation values."""
from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "SEATED_HEALTH_K": ".metrics", "combine_axes": ".metrics", "crest_factor": ".metrics", "evaluate": ".metrics",
    "mtvv": ".metrics", "rms": ".metrics", "running_rms": ".metrics", "vdv": ".metrics", "weighted_rms": ".metrics",
    "PARAMETERS": ".weighting", "analog": ".weighting", "digital_sos": ".weighting",
    "frequency_weighting": ".weighting", "weight": ".weighting",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

__all__ = ["frequency_weighting", "weighted_rms", "weight", "analog", "digital_sos", "PARAMETERS",
           "running_rms", "mtvv", "vdv", "crest_factor", "combine_axes", "evaluate", "rms", "SEATED_HEALTH_K"]
