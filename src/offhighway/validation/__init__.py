"""offhighway.validation: the real-time model against the multibody model.

>>> from offhighway.validation import validate
>>> val = validate(None, "all", "out/validation")        # doctest: +SKIP
>>> val.exit_status, val.report_path                      # doctest: +SKIP

* :mod:`.compare` -- common time base, NRMSE / peak error / max error per channel, likely causes;
* :mod:`.frf` -- comfort-bench frequency responses (H1, coherence);
* :mod:`.run` -- :func:`validate`, writing ``summary.json`` and ``report.html``;
* :mod:`.report` -- the self-contained HTML page;
* :mod:`.measurement` -- a measured run (MDF4 or CSV) read through a channel map, in SI units;
* :mod:`.measured` -- :func:`validate_measured`: the model(s) against a measurement, with the
  time offset estimated by cross-correlation;
* ``offhighway validate`` (``--reference`` for a measurement) is :mod:`offhighway.cli.validate`.

See ``docs/validation.md``.
"""
from .compare import (NOISE_FLOORS, ChannelMetrics, align, channel_metrics, common_time_base, diagnose, nrmse_pct,
                      peak_err_pct, resample, scalar_metrics)
from .measured import Alignment, estimate_offset, validate_measured
from .measurement import ChannelMap, ChannelSpec, channel_map_from_dict, load_channel_map, read_measurement
from .run import MANEUVERS, QUICK_DURATIONS, Validation, exit_status, format_table, read_summary, validate

__all__ = ["validate", "read_summary", "Validation", "exit_status", "format_table", "MANEUVERS", "QUICK_DURATIONS",
           "nrmse_pct", "peak_err_pct", "channel_metrics", "scalar_metrics", "common_time_base", "align", "resample",
           "diagnose", "ChannelMetrics", "NOISE_FLOORS", "validate_measured", "estimate_offset", "Alignment",
           "read_measurement", "load_channel_map", "channel_map_from_dict", "ChannelMap", "ChannelSpec"]
