"""``offhighway surrogate data|train|check``: a neural surrogate of a vehicle's hydro-pneumatic strut.

* ``data [--vehicle F] [--measured CSV|MF4 ...] [--seed N] [--quick] --out data.npz`` -- training data
  from the strut rig and the real-time maneuvers (:func:`offhighway.surrogate.data.build_dataset`);
* ``train DATA [--formulation state-mlp|narx] [--hidden 32,32] [--seed N] [--epochs N]
  [--max-rows N] [--rate-weight V] --out strut.npz [--curve curve.png]`` -- seeded training with
  a progress bar, the weights file and the learning curve (:func:`offhighway.surrogate.train.train`);
* ``check [--vehicle F] --weights W [--maneuvers a,b] [--plot loops.png] [--json OUT]`` -- the
  real-time model with the surrogate against it with the physics strut, per maneuver and channel,
  and the rig's loops of both: their largest force difference, with ``--plot`` overlaid
  (:mod:`offhighway.surrogate.checks`).
"""

from __future__ import annotations

import argparse
from pathlib import Path


def _hidden(text: str) -> tuple[int, ...]:
    """``--hidden``: comma-separated hidden layer widths, 1 to 6 layers of 1 to 256."""
    try:
        sizes = tuple(int(s) for s in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: comma-separated integers (e.g. 32,32)") from None
    if not 1 <= len(sizes) <= 6 or not all(1 <= n <= 256 for n in sizes):
        raise argparse.ArgumentTypeError(f"{text!r}: 1 to 6 hidden layers, each 1 to 256 wide")
    return sizes


_hidden.__name__ = "hidden layers"


def _path(text: str) -> Path:
    """An input path read when the command runs (the reader names it in a typed error)."""
    if not str(text).strip() or "\0" in str(text):
        raise argparse.ArgumentTypeError(f"{text!r}: a file path")
    return Path(text)


_path.__name__ = "file path"


def _rate(text: str) -> float:
    """``--rate-weight``: a compression rate [m/s], finite and > 0."""
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: a rate in m/s (e.g. 0.25)") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: a rate > 0 m/s")
    return v


_rate.__name__ = "rate [m/s]"


def register(sub) -> None:
    from ..maneuvers.standard import time_history_names as maneuver_names
    from ..surrogate.formulations import FORMULATIONS
    from . import args as ca
    from .output import json_option

    p = sub.add_parser("surrogate", help="a neural surrogate of the hydro-pneumatic strut: data, training, checks")
    ssub = p.add_subparsers(dest="surrogate_command", metavar="ACTION")
    d = ssub.add_parser("data", help="training data from the strut rig and the real-time maneuvers")
    ca.vehicle_option(d)
    d.add_argument(
        "--measured",
        metavar="F",
        action="append",
        default=[],
        type=ca.input_file("measured strut record", ("csv", "mf4")),
        help="a measured strut record (t [s], compression [m], rate [m/s], force [N], "
        "optional pressure [Pa]); repeatable",
    )
    d.add_argument("--seed", type=ca.integer(0, 2**31 - 1), default=0, help="seed of the random rig signals")
    d.add_argument("--quick", action="store_true", help="a small data set (examples, tests)")
    d.add_argument("--out", metavar="NPZ", required=True, type=ca.output_file(("npz",)), help="data file (.npz)")
    json_option(d, "the data set's summary")
    d.set_defaults(func=_data)
    t = ssub.add_parser("train", help="train a surrogate (seeded); write its weights file and learning curve")
    t.add_argument("data", metavar="DATA", type=_path, help="data file of `offhighway surrogate data`")
    t.add_argument(
        "--formulation",
        choices=FORMULATIONS,
        default="state-mlp",
        help="state-mlp (the strut's interface, for the vehicle models) or narx (lagged; offline)",
    )
    t.add_argument("--hidden", type=_hidden, default=(32, 32), metavar="N1,N2", help="hidden layer widths")
    t.add_argument("--seed", type=ca.integer(0, 2**31 - 1), default=0, help="training seed")
    t.add_argument("--epochs", type=ca.integer(1, 10000), default=60, help="epochs (default 60)")
    t.add_argument("--max-rows", type=ca.integer(10, 10**7), default=25000, help="training rows at most")
    t.add_argument(
        "--rate-weight",
        metavar="V",
        type=_rate,
        default=None,
        help="weight each row's error by 1 / (1 + (rate / V)^2), V in m/s (state-mlp; default unweighted)",
    )
    t.add_argument("--out", metavar="NPZ", required=True, type=ca.output_file(("npz",)), help="weights file (.npz)")
    t.add_argument("--curve", metavar="PNG", type=ca.output_file(("png",)), default=None, help="learning curve (PNG)")
    json_option(t, "the training's summary")
    t.set_defaults(func=_train)
    c = ssub.add_parser("check", help="the real-time model with the surrogate against the physics strut")
    ca.vehicle_option(c)
    c.add_argument(
        "--weights",
        metavar="NPZ",
        type=_path,
        default=None,
        help="weights file (default the bundled hydro tractor surrogate)",
    )
    c.add_argument(
        "--maneuvers", metavar="M1,M2", type=ca.names(maneuver_names()), default=None, help="maneuvers (default all)"
    )
    c.add_argument(
        "--plot",
        metavar="PNG",
        type=ca.output_file(("png",)),
        default=None,
        help="the rig's force-displacement loops, physics and surrogate (PNG)",
    )
    json_option(c, "the checks")
    c.set_defaults(func=_check)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _data(args) -> int:
    from ..surrogate.data import build_dataset, save_dataset
    from .output import emit_json, wrote
    from .strut import strut_of

    veh, _strut = strut_of(args.vehicle)
    ds = build_dataset(veh, measured=[str(m) for m in args.measured], seed=args.seed, quick=args.quick, progress=True)
    digest = save_dataset(ds, args.out)
    wrote(args.out)
    held = int((ds.split == 1).sum())
    doc = {
        "vehicle": veh.source,
        "out": str(args.out),
        "rows": int(ds.U.shape[0]),
        "segments": len(ds.sources),
        "held_out_rows": held,
        "sha256": digest,
    }
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{veh.name}: {doc['rows']} rows in {doc['segments']} segments ({held} held out), sha256 {digest[:12]}")
    return 0


def _train(args) -> int:
    from ..fileio import atomic_write_bytes
    from ..surrogate.data import load_dataset
    from .output import emit_json, wrote
    from ..surrogate.train import learning_curve_png, train

    ds, digest = load_dataset(args.data)
    w, curve = train(
        ds,
        args.formulation,
        hidden=args.hidden,
        seed=args.seed,
        epochs=args.epochs,
        data_sha256=digest,
        progress=True,
        max_rows=args.max_rows,
        rate_weight=args.rate_weight,
    )
    w.save(args.out)
    wrote(args.out)
    if args.curve:
        atomic_write_bytes(
            args.curve, learning_curve_png(curve, f"{args.formulation} {list(w.layers)}, seed {args.seed}")
        )
        wrote(args.curve)
    doc = {
        "formulation": args.formulation,
        "layers": list(w.layers),
        "seed": args.seed,
        "out": str(args.out),
        "train_mse_normalised": float(curve["train_mse"][-1]),
        "val_mse_normalised": float(curve["val_mse"][-1]),
    }
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(
        f"{args.formulation} {w.layers}: training MSE {doc['train_mse_normalised']:.3e}, held-out "
        f"{doc['val_mse_normalised']:.3e} (normalised)"
    )
    return 0


def default_weights() -> Path:
    """The bundled surrogate of the hydro tractor's strut."""
    return Path(__file__).resolve().parents[1] / "data" / "hydro_strut_surrogate.npz"


def range_json(report: dict | None) -> dict | None:
    """A run's input-range report (``meta["surrogate_range"]``: per front strut
    :func:`~offhighway.suspension.surrogate_strut.range_report`) as the check's JSON: the counts
    and the worst excursion (in envelope widths) as they are, and the worst input's value and
    envelope in its own SI unit, named beside them (docs/cli.md: a ``value`` beside its ``unit``):
    ``"worst": {"input": "rate", "value": 1.3, "envelope": [-1.0, 1.0], "unit": "m/s"}``, None
    while every input stays inside the envelope."""
    if report is None:
        return None
    from ..surrogate.data import INPUT_UNITS
    from ..suspension.surrogate_kernel import STATE_MLP_INPUTS

    units = dict(zip(STATE_MLP_INPUTS, INPUT_UNITS))
    out = {}
    for side, r in report.items():
        worst = None
        if r["worst_input"] is not None:
            worst = {
                "input": r["worst_input"],
                "value": r["worst_value"],
                "envelope": r["worst_envelope"],
                "unit": units[r["worst_input"]],
            }
        out[side] = {
            "samples": r["samples"],
            "samples_outside": r["samples_outside"],
            "outside_per_input": r["outside_per_input"],
            "worst_excursion": r["worst_excursion"],
            "worst": worst,
        }
    return out


def _check(args) -> int:
    from ..fileio import atomic_write_bytes
    from ..maneuvers.standard import time_history_names as maneuver_names
    from .output import emit_json, wrote
    from ..simulate import simulate
    from .strut import strut_of
    from ..surrogate.checks import (
        LOOP_AMPLITUDE,
        compare_models,
        loop_errors,
        loops_png,
        rig_loops,
        with_surrogate,
        worst,
    )
    from ..surrogate.data import HELD_OUT_MANEUVERS

    veh, _strut = strut_of(args.vehicle)
    sur = with_surrogate(veh, args.weights or default_weights())
    names = args.maneuvers or maneuver_names()
    doc = {"vehicle": veh.source, "weights": str(args.weights or default_weights()), "maneuvers": {}}
    for name in names:
        ref = simulate(veh, name, model="rt")
        cand = simulate(sur, name, model="rt")
        met = compare_models(cand, ref)
        ch, worst_pct = worst(met)
        doc["maneuvers"][name] = {
            "held_out": name in HELD_OUT_MANEUVERS,
            "worst_channel": ch,
            "worst_nrmse_pct": worst_pct,
            "rtf_physics": ref.meta["rtf"],
            "rtf_surrogate": cand.meta["rtf"],
            "surrogate_range": range_json(cand.meta.get("surrogate_range")),
            "channels": met,
        }
    phys_res, sur_res = rig_loops(veh.front_suspension.strut, sur.front_suspension.strut)
    doc["rig_loops"] = loop_errors(phys_res, sur_res)
    if args.plot:
        atomic_write_bytes(args.plot, loops_png(phys_res, sur_res, veh.name))
        wrote(args.plot)
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(f"{veh.name}: real-time model, strut surrogate against the physics strut (NRMSE, worst channel)")
    for name, m in doc["maneuvers"].items():
        rng = m["surrogate_range"] or {}
        out = sum(r["samples_outside"] for r in rng.values())
        print(
            f"  {name:16s} {'held out' if m['held_out'] else 'trained':8s} {m['worst_nrmse_pct']:6.2f} %  "
            f"{m['worst_channel']:26s} outside the envelope: {out} samples"
        )
    amp = LOOP_AMPLITUDE * 1e3
    for lp in doc["rig_loops"]:
        print(
            f"  rig loop {amp:g} mm {lp['frequency_hz']:4g} Hz (peak rate {lp['peak_rate_m_s']:.2f} m/s): "
            f"surrogate within {lp['max_force_error_n'] / 1e3:.2f} kN of the physics "
            f"(force range {lp['force_range_n'] / 1e3:.1f} kN)"
        )
    return 0
