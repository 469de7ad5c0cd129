"""Make the SYNTHETIC measurement shipped in ``src/offhighway/data/measurements/``.

It is not a test on a real vehicle: one run of a vehicle model (default: the multibody model of
the bundled tractor over the asymmetric bump) made to look like a data logger's file, so that
``offhighway validate --reference`` has something to read and the tests know the truth:

* channels renamed to logger-like names, in logger units (deg, deg/s, g, mm, km/h, kN) and with
  the roll angle and the lateral acceleration in the opposite sign convention (the channel map
  says ``sign = -1``);
* two channel groups at different rates: ``IMU`` at 200 Hz, ``SUSP`` at 100 Hz, each with its
  own master channel ``time`` [s] (the logger's clock), float32 samples;
* the logger's clock runs :data:`OFFSET_S` behind the simulation (an event at model time t is
  logged at t + OFFSET_S; before the model's start the logger sees the model's first value);
* white Gaussian sensor noise of a fixed standard deviation per channel (:data:`CHANNELS`), seeded;
* each channel anti-aliased before it is sampled (:func:`offhighway.validation.compare.resample`).

Written with asammdf directly (as another tool would write it), with the facts above as JSON in
the ``offhighway-meta.json`` attachment (``"synthetic": true``).  Beside it: the channel map
(``synthetic_bump.map.toml``) and the noise-free model run in standard channels and SI units
(``synthetic_bump_truth.mf4``: :meth:`Result.to_mdf`, anti-aliased to 200 Hz), which the tests
compare against.

    python examples/make_synthetic_measurement.py [--model mb|rt] [--out-dir DIR] [--seed N]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import offhighway as oh
from offhighway.fileio import atomic_write_bytes, atomic_write_text
from offhighway.mdf import attach_meta, saved_bytes
from offhighway.result import Result
from offhighway.validation.compare import resample

ROOT = Path(__file__).resolve().parents[1]
OUT_DIR = ROOT / "src" / "offhighway" / "data" / "measurements"
NAME = "synthetic_bump"
MANEUVER = "bump"
#: the logger's clock behind the simulation [s] (an event at model time t is logged at t + OFFSET_S)
OFFSET_S = 0.137
#: logged time span [s], from the logger's 0
DURATION_S = 8.0
SEED = 20261218
#: channel groups: name -> sampling rate [Hz]
GROUPS = {"IMU": 200.0, "SUSP": 100.0}
#: logged channels: standard channel -> (group, logger name, logger unit, factor SI -> logger unit,
#: sign of the logger's convention, noise standard deviation in the logger unit)
CHANNELS = {
    "chassis.roll": ("IMU", "IMU_Roll", "deg", 180 / np.pi, -1, 0.02),
    "chassis.pitch": ("IMU", "IMU_Pitch", "deg", 180 / np.pi, 1, 0.02),
    "chassis.yaw_rate": ("IMU", "IMU_GyroZ", "deg/s", 180 / np.pi, 1, 0.05),
    "chassis.ay": ("IMU", "IMU_AccY", "g", 1 / 9.80665, -1, 0.002),
    "chassis.az": ("IMU", "IMU_AccZ", "g", 1 / 9.80665, 1, 0.003),
    "susp_fl.travel": ("SUSP", "Susp_FL_Pos", "mm", 1e3, 1, 0.2),
    "susp_fr.travel": ("SUSP", "Susp_FR_Pos", "mm", 1e3, 1, 0.2),
    "tire_fl.fz": ("SUSP", "WFT_FL_Fz", "kN", 1e-3, 1, 0.05),
    "chassis.speed": ("SUSP", "GPS_Speed", "km/h", 3.6, 1, 0.02),
}


def logged(run: Result, seed: int = SEED, offset_s: float = OFFSET_S, duration_s: float = DURATION_S,
           groups=GROUPS, channels=CHANNELS) -> dict:
    """group -> (logger times [s], {logger name: (values in the logger unit, unit)}) of ``run``."""
    rng = np.random.default_rng(seed)
    out = {}
    for group, rate in groups.items():
        t_log = np.arange(int(round(duration_s * rate)) + 1) / rate
        t_model = t_log - offset_s
        sig = {}
        for std, (g, name, unit, factor, sign, noise) in channels.items():
            if g != group:
                continue
            clean = sign * factor * resample(run.t, run[std], t_model)
            sig[name] = (clean + noise * rng.standard_normal(t_log.size), unit)
        out[group] = (t_log, sig)
    return out


def mdf_file(groups: dict, meta: dict) -> bytes:
    """The logger-style MDF4 file (asammdf directly) of :func:`logged`'s groups."""
    from asammdf import MDF, Signal
    mdf = MDF(version="4.10")
    try:
        for group, (t, sig) in groups.items():
            mdf.append([Signal(v.astype(np.float32), t, name=n, unit=u) for n, (v, u) in sig.items()],
                       comment=f"{group} {GROUPS[group]:g} Hz (SYNTHETIC)")
        mdf.header.comment = (f"SYNTHETIC measurement made from a {meta['source_model']} model run of "
                              f"'{meta['maneuver']}' by examples/make_synthetic_measurement.py; not a vehicle test")
        attach_meta(mdf, meta, "how this synthetic measurement was made (JSON)")
        return saved_bytes(mdf)
    finally:
        mdf.close()


def channel_map_text(channels=CHANNELS) -> str:
    lines = ["# Channel map of the SYNTHETIC bump measurement (examples/make_synthetic_measurement.py):",
             "# standard channel = measured channel; the logger's roll and lateral acceleration are of the",
             "# opposite sign convention.",
             'description = "SYNTHETIC logger of the bump run: IMU 200 Hz, SUSP 100 Hz"', "", "[channels]"]
    for std, (_g, name, unit, _f, sign, _n) in channels.items():
        extra = f", sign = {sign}" if sign != 1 else ""
        lines.append(f'"{std}" = {{ name = "{name}", unit = "{unit}"{extra} }}' if extra else f'"{std}" = "{name}"')
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--model", choices=("mb", "rt"), default="mb")
    ap.add_argument("--out-dir", type=Path, default=OUT_DIR)
    ap.add_argument("--seed", type=int, default=SEED)
    args = ap.parse_args(argv)
    veh = oh.load_vehicle()
    run = oh.simulate(veh, MANEUVER, model=args.model)
    meta = {"synthetic": True, "made_by": "examples/make_synthetic_measurement.py", "source_model": args.model,
            "vehicle": veh.name, "maneuver": MANEUVER, "offset_s": OFFSET_S, "seed": args.seed,
            "groups_hz": GROUPS, "model_step_s": run.meta.get("step"),
            "channels": {std: {"name": n, "group": g, "unit": u, "sign": s, "noise_std": sd}
                         for std, (g, n, u, _f, s, sd) in CHANNELS.items()}}
    d = args.out_dir
    atomic_write_bytes(d / f"{NAME}.mf4", mdf_file(logged(run, args.seed), meta))
    atomic_write_text(d / f"{NAME}.map.toml", channel_map_text())
    # the truth at the IMU's rate (anti-aliased): the model's 2 ms history would exceed the size budget
    t_truth = np.arange(run.t[0], run.t[-1] + 1e-9, 1.0 / GROUPS["IMU"])
    truth = Result(t_truth, {c: resample(run.t, run[c], t_truth) for c in CHANNELS}, {c: run.units[c] for c in CHANNELS},
                   {"synthetic": True, "what": "noise-free model run behind synthetic_bump.mf4 (model time)",
                    "source_model": args.model, "maneuver": MANEUVER, "vehicle": veh.name,
                    "step": run.meta.get("step")})
    truth.to_mdf(d / f"{NAME}_truth.mf4")
    for f in (f"{NAME}.mf4", f"{NAME}.map.toml", f"{NAME}_truth.mf4"):
        print(f"{d / f}: {(d / f).stat().st_size} bytes")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
