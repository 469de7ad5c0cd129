"""What the validation adds for a vehicle with hydro-pneumatic front struts.

* :func:`levelling_summary` -- on the load-step maneuver, per model: how far the ballast moves
  the strut from its design length and how long the levelling takes to bring it back inside the
  dead band, once the ballast is set on and once it is taken off;
* :func:`comfort_comparison` -- on the ISO 5008 tracks, the real-time model of the strut tractor
  against the same tractor on its linear stand-in spring and damper (the file's
  ``[front_suspension.spring]`` / ``damper`` without ``[front_suspension.strut]``): the seat's
  ISO 2631-1 weighted r.m.s. accelerations and the dynamic tyre-load coefficients
  (std(Fz) / mean(Fz), the ground-contact measure of ride safety).
"""

from __future__ import annotations

import copy

import numpy as np

from ..suspension.strut_rig import recovery_times

#: the tracks of the comfort comparison
COMFORT_MANEUVERS = ("iso5008-smooth", "iso5008-rough")


def strut_compression(result, vehicle, tag: str) -> np.ndarray:
    """Compression [m] (bump +) of front strut ``tag`` from its design length |R2 - R1|."""
    hp = vehicle.hardpoints_side("left" if tag == "fl" else "right")
    return float(np.linalg.norm(hp["R2"] - hp["R1"])) - np.asarray(result[f"susp_{tag}.damper_length"])


def levelling_summary(result, vehicle, maneuver) -> dict:
    """The load step's levelling on one model's ``result`` (see the module docstring): per front
    side the peak compression after the ballast goes on and the peak extension after it comes
    off [m], the times [s] back inside the dead band (None: not within the phase), the oil added
    while loaded [m^3]."""
    strut = vehicle.front_suspension.strut
    load = maneuver.load
    t = np.asarray(result.t)
    out = {"dead_band_m": strut.levelling_dead_band, "t_on_s": load.t_on, "t_off_s": load.t_off}
    for tag in ("fl", "fr"):
        x = strut_compression(result, vehicle, tag)
        oil = np.asarray(result[f"strut_{tag}.oil_volume"])
        on = (t >= load.t_on) & (t < load.t_off)
        off = t >= load.t_off
        rec_on, rec_off = recovery_times(t, x, [load.t_on, load.t_off], strut.levelling_dead_band)
        out[tag] = {
            "peak_compression_on_m": float(x[on].max()) if on.any() else None,
            "peak_extension_off_m": float(-x[off].min()) if off.any() else None,
            "recovery_on_s": rec_on,
            "recovery_off_s": rec_off,
            "oil_added_m3": float(oil[on][-1] - oil[0]) if on.any() else None,
            "final_compression_m": float(x[-1]),
        }
    return out


def linear_stand_in(vehicle):
    """The same vehicle on its linear stand-in spring and damper (no ``[front_suspension.strut]``)."""
    from pathlib import Path

    from ..vehicle.loader import vehicle_from_dict

    data = copy.deepcopy(dict(vehicle.raw))
    data["front_suspension"].pop("strut", None)
    return vehicle_from_dict(data, source=f"{vehicle.source} (linear stand-in)", base_dir=Path(vehicle.source).parent)


def ride_values(result) -> dict:
    """Seat ISO 2631-1 values [m/s^2] and the dynamic tyre-load coefficient of each wheel [-]."""
    from ..comfort import evaluate

    t = np.asarray(result.t)
    fs = 1.0 / float(np.median(np.diff(t)))
    c = evaluate(np.asarray(result["seat.ax"]), np.asarray(result["seat.ay"]), np.asarray(result["seat.az"]), fs)
    out = {
        "aw_x": float(c["x"]["rms"]),
        "aw_y": float(c["y"]["rms"]),
        "aw_z": float(c["z"]["rms"]),
        "a_v": float(c["a_v"]),
    }
    for w in ("fl", "fr", "rl", "rr"):
        fz = np.asarray(result[f"tire_{w}.fz"])
        out[f"dlc_{w}"] = float(np.std(fz) / np.mean(fz))
    return out


def comfort_comparison(vehicle, maneuvers=COMFORT_MANEUVERS, *, rt_options: dict | None = None) -> dict:
    """Per maneuver (names of standard maneuvers, or Maneuver objects -- the same test for both
    vehicles): :func:`ride_values` of the real-time model with the struts (``"hydro"``) and on
    the linear stand-in (``"linear"``)."""
    from ..maneuvers import standard
    from ..simulate import simulate

    linear = linear_stand_in(vehicle)
    out = {}
    for man in maneuvers:
        man = standard(man, vehicle) if isinstance(man, str) else man
        out[man.name] = {
            key: ride_values(simulate(veh, man, model="rt", **dict(rt_options or {})))
            for key, veh in (("hydro", vehicle), ("linear", linear))
        }
    return out
