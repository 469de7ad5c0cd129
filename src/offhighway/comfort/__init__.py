"""ISO 2631-1 whole-body vibration: frequency weightings and evaluation values."""
from .metrics import (SEATED_HEALTH_K, combine_axes, crest_factor, evaluate, mtvv, rms, running_rms, vdv,
                      weighted_rms)
from .weighting import PARAMETERS, analog, digital_sos, frequency_weighting, weight

__all__ = ["frequency_weighting", "weighted_rms", "weight", "analog", "digital_sos", "PARAMETERS",
           "running_rms", "mtvv", "vdv", "crest_factor", "combine_axes", "evaluate", "rms", "SEATED_HEALTH_K"]
