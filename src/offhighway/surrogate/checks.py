"""Checks of a strut surrogate against the physics strut it was trained on.

* :func:`with_surrogate` -- a vehicle with its physics strut's force law replaced by a weights
  file (the vehicle file's ``type = "surrogate"``, made in memory);
* :func:`held_out_accuracy` -- per output, the NRMSE [%] on the held-out rows of a data set,
  separately for the rig and the maneuvers (:func:`offhighway.validation.compare.nrmse_pct`);
* :func:`compare_models` -- a maneuver on a candidate model / vehicle against a reference
  (e.g. RT with the surrogate against RT or MB with the physics strut): NRMSE per channel of
  the validation's channel set (:func:`offhighway.validation.compare.channel_metrics`);
* :func:`rig_loops` / :func:`loop_errors` / :func:`loops_png` -- the rig's sine-test
  force-displacement and force-velocity loops of both, their differences, overlaid.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..channels import STRUT_VALIDATION_CHANNELS, VALIDATION_CHANNELS
from .data import Dataset

if TYPE_CHECKING:
    from ..suspension.strut_rig import SineResult
    from ..suspension.surrogate_weights import SurrogateWeights

#: the channels compared per maneuver
CHANNELS = VALIDATION_CHANNELS + STRUT_VALIDATION_CHANNELS + ("strut_fr.gas_temperature", "strut_fr.oil_volume")
#: the rig loops of :func:`rig_loops` (``surrogate check --plot``): amplitude [m], frequencies [Hz]
LOOP_AMPLITUDE = 0.02
LOOP_FREQUENCIES = (0.5, 2.0, 3.5, 5.0)


def with_surrogate(vehicle: Any, weights: str | Path, on_range: str = "count") -> Any:
    """``vehicle`` (with a ``[front_suspension.strut]``) with ``type = "surrogate"`` and the
    weights file ``weights`` (its path made absolute); the physics table kept."""
    from ..vehicle import vehicle_from_dict

    data = copy.deepcopy(dict(vehicle.raw))
    strut = data["front_suspension"]["strut"]
    strut.update({"type": "surrogate", "weights": str(Path(weights).resolve()), "on_range": on_range})
    return vehicle_from_dict(
        data, source=f"{vehicle.source} (strut surrogate {Path(weights).name})", base_dir=Path(vehicle.source).parent
    )


def held_out_accuracy(ds: Dataset, weights: SurrogateWeights) -> dict[str, dict[str, float]]:
    """{group: {output: NRMSE [%]}} of the state-mlp ``weights`` on the held-out rows of ``ds``,
    per group (``rig``, ``maneuver``, ``measured``) that has held-out rows."""
    from ..validation.compare import nrmse_pct

    out: dict[str, dict[str, float]] = {}
    for group in ("rig", "maneuver", "measured"):
        m = ds.of_source(group + ":") & (ds.split == 1)
        if not m.any():
            continue
        pred = weights.predict(ds.U[m])
        out[group] = {name: float(nrmse_pct(pred[:, k], ds.Y[m, k])) for k, name in enumerate(weights.outputs)}
    return out


def compare_models(
    candidate: Any, reference: Any, channels: Sequence[str] = CHANNELS, threshold: float = 2.0
) -> dict[str, dict[str, Any]]:
    """{channel: metrics dict} of the ``candidate`` result against the ``reference`` result
    (:func:`offhighway.validation.compare.channel_metrics`, NRMSE gate ``threshold`` [%])."""
    from ..validation.compare import align, channel_metrics

    names = [c for c in channels if c in candidate.channels and c in reference.channels]
    t, pairs = align(candidate, reference, names)
    return {n: channel_metrics(t, a, b, n, reference.units[n], threshold).to_dict() for n, (a, b) in pairs.items()}


def worst(metrics: dict[str, dict[str, Any]]) -> tuple[str, float]:
    """The excited channel with the largest NRMSE of :func:`compare_models`' ``metrics``."""
    exc: dict[str, float] = {
        k: v["nrmse_pct"] for k, v in metrics.items() if v["excited"] and v["nrmse_pct"] is not None
    }
    if not exc:
        return "", 0.0
    k = max(exc, key=exc.__getitem__)
    return k, float(exc[k])


def rig_loops(
    physics: Any, surrogate: Any, amplitude: float = LOOP_AMPLITUDE, frequencies: Sequence[float] = LOOP_FREQUENCIES
) -> tuple[list[SineResult], list[SineResult]]:
    """The rig's sine test (:func:`~offhighway.suspension.strut_rig.sine_test`) of both struts:
    (physics results, surrogate results), ``amplitude`` [m] at each of ``frequencies`` [Hz].
    The default loops peak at 2 pi f A = 0.63 m/s (5 Hz), inside the bundled surrogate's rate
    envelope (about +-1.0 m/s); beyond its envelope a network extrapolates."""
    from ..suspension.strut_rig import sine_test

    return sine_test(physics, amplitude, frequencies), sine_test(surrogate, amplitude, frequencies)


def loop_errors(phys_res: Sequence[SineResult], sur_res: Sequence[SineResult]) -> list[dict[str, float]]:
    """Per frequency of :func:`rig_loops`: ``frequency_hz``, the loop's peak rate
    ``peak_rate_m_s`` [m/s], the largest force difference ``max_force_error_n`` [N] of the
    surrogate's loop from the physics' (the same sample instants) and the physics loop's force
    range ``force_range_n`` [N]."""
    return [
        {
            "frequency_hz": rp.frequency,
            "peak_rate_m_s": float(np.abs(rp.loop_v).max()),
            "max_force_error_n": float(np.abs(rs.loop_force - rp.loop_force).max()),
            "force_range_n": float(np.ptp(rp.loop_force)),
        }
        for rp, rs in zip(phys_res, sur_res)
    ]


def loops_png(phys_res: Sequence[SineResult], sur_res: Sequence[SineResult], title: str) -> bytes:
    """Force-displacement and force-velocity loops, physics (solid) and surrogate (dashed), as PNG
    (:func:`offhighway.htmlpage.loops_png`)."""
    from ..htmlpage import loops_png as draw

    return draw(
        [("physics", phys_res, "-"), ("surrogate", sur_res, "--")],
        f"{title}: physics strut (solid) and its neural surrogate (dashed), sine test",
    )
