"""``simulate_rt(vehicle, maneuver, method=..., step=...) -> Result``: a maneuver on the real-time model.

A thin layer over :class:`~offhighway.realtime.run.RealtimeRun` (prepare, then run to the end).
"""

from __future__ import annotations

from ..result import Result
from .layout import X_STRUT
from .run import DEFAULT_METHOD, DEFAULT_STEP, RealtimeRun


def simulate_rt(
    vehicle,
    maneuver,
    *,
    method: str = DEFAULT_METHOD,
    step: float = DEFAULT_STEP,
    duration: float | None = None,
    output_period: float | None = None,
    kc=None,
    combined: bool = True,
    road_dx: float | None = None,
    setup=None,
    kc_extrapolation: bool = False,
    limit_inputs: bool | None = None,
) -> Result:
    """Run ``maneuver`` on the real-time model of ``vehicle``; returns the standard channels.

    ``method``: one of :data:`~offhighway.realtime.integrators.INTEGRATORS`; ``step`` [s] (the
    driver is sampled every round(10 ms / step) steps).  ``setup`` reuses a packed model from
    :func:`~offhighway.realtime.run.prepare`.  The returned Result also carries ``res.states``
    (the model states at ``res.t``: 28, 34 with hydro-pneumatic struts, order
    :data:`~offhighway.realtime.layout.STATE_NAMES`) and ``res.setup`` (the packed model).
    ``kc_extrapolation``: a front travel beyond the K&C tables continues them (recorded in
    ``meta["kc_extrapolated"]``) instead of raising
    :class:`~offhighway.errors.KinematicRangeError`.  ``meta["cpu_s"]`` is the integration alone (the compile
    and the preparation excluded; ``meta["prep_s"]`` is the preparation).  ``limit_inputs``:
    the tyres' validity-range limiting (None: each tyre's own setting, default on); how often each
    input was out of range is in ``meta["tire_limits"]``.
    """
    run = RealtimeRun(
        vehicle,
        maneuver,
        method=method,
        step=step,
        duration=duration,
        output_period=output_period,
        kc=kc,
        combined=combined,
        road_dx=road_dx,
        setup=setup,
        kc_extrapolation=kc_extrapolation,
        limit_inputs=limit_inputs,
    )
    res = run.run()
    strut = getattr(vehicle.front_suspension, "strut", None)
    if strut is not None:  # what the strut's law adds to the run (a surrogate's range guard)
        strut.annotate_result(
            res, vehicle, res.states[:, X_STRUT : X_STRUT + 6] if res.states.shape[1] > X_STRUT else None
        )
    return res
