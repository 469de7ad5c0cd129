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

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "NOISE_FLOORS": ".compare",
    "ChannelMetrics": ".compare",
    "align": ".compare",
    "channel_metrics": ".compare",
    "common_time_base": ".compare",
    "diagnose": ".compare",
    "nrmse_pct": ".compare",
    "peak_err_pct": ".compare",
    "resample": ".compare",
    "scalar_metrics": ".compare",
    "Alignment": ".measured",
    "estimate_offset": ".measured",
    "validate_measured": ".measured",
    "ChannelMap": ".measurement",
    "ChannelSpec": ".measurement",
    "channel_map_from_dict": ".measurement",
    "load_channel_map": ".measurement",
    "read_measurement": ".measurement",
    "MANEUVERS": ".run",
    "QUICK_DURATIONS": ".run",
    "Validation": ".run",
    "exit_status": ".run",
    "format_table": ".run",
    "read_summary": ".run",
    "validate": ".run",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .compare import (
        ChannelMetrics as ChannelMetrics,
        NOISE_FLOORS as NOISE_FLOORS,
        align as align,
        channel_metrics as channel_metrics,
        common_time_base as common_time_base,
        diagnose as diagnose,
        nrmse_pct as nrmse_pct,
        peak_err_pct as peak_err_pct,
        resample as resample,
        scalar_metrics as scalar_metrics,
    )
    from .measured import (
        Alignment as Alignment,
        estimate_offset as estimate_offset,
        validate_measured as validate_measured,
    )
    from .measurement import (
        ChannelMap as ChannelMap,
        ChannelSpec as ChannelSpec,
        channel_map_from_dict as channel_map_from_dict,
        load_channel_map as load_channel_map,
        read_measurement as read_measurement,
    )
    from .run import (
        MANEUVERS as MANEUVERS,
        QUICK_DURATIONS as QUICK_DURATIONS,
        Validation as Validation,
        exit_status as exit_status,
        format_table as format_table,
        read_summary as read_summary,
        validate as validate,
    )


__all__ = [
    "validate",
    "read_summary",
    "Validation",
    "exit_status",
    "format_table",
    "MANEUVERS",
    "QUICK_DURATIONS",
    "nrmse_pct",
    "peak_err_pct",
    "channel_metrics",
    "scalar_metrics",
    "common_time_base",
    "align",
    "resample",
    "diagnose",
    "ChannelMetrics",
    "NOISE_FLOORS",
    "validate_measured",
    "estimate_offset",
    "Alignment",
    "read_measurement",
    "load_channel_map",
    "channel_map_from_dict",
    "ChannelMap",
    "ChannelSpec",
]
