"""``offhighway simulate --model mb|rt --maneuver NAME [--vehicle F] --out results.csv|results.mf4``.

A thin layer over :func:`offhighway.simulate.simulate` (the model is dispatched there, so
``--model rt`` works as soon as ``offhighway.realtime:simulate_rt`` exists).
"""
from __future__ import annotations

import json
import sys

from ..result import FORMATS as RESULT_FORMATS


def register(sub) -> None:
    from . import args as ca
    from ..maneuvers.standard import time_history_names as maneuver_names
    p = sub.add_parser("simulate", help="run a standard maneuver on a vehicle model, write the channels as CSV or MDF4")
    p.add_argument("--model", default="mb", choices=("mb", "rt"), help="model: mb (Exudyn multibody) or rt (real-time)")
    p.add_argument("--maneuver", required=True, metavar="NAME", choices=maneuver_names(),
                   help=f"standard maneuver: {', '.join(maneuver_names())}")
    p.add_argument("--vehicle", metavar="F", type=ca.vehicle, default=None, help="vehicle TOML file (default: bundled tractor)")
    p.add_argument("--out", metavar="FILE", required=True, type=ca.output_file(RESULT_FORMATS),
                   help="output file, by its suffix: .csv (name [unit] header) or .mf4 (ASAM MDF4); "
                        "written atomically")
    from ..realtime.integrators import DEFAULT_METHOD, INTEGRATORS
    p.add_argument("--method", default=None, choices=tuple(INTEGRATORS),
                   help=f"rt integration method: {', '.join(INTEGRATORS)} (default {DEFAULT_METHOD})")
    p.add_argument("--step", type=ca.step, default=None, help="time step [s]")
    p.add_argument("--duration", type=ca.duration, default=None, help="simulated time [s] (default: the maneuver's)")
    p.add_argument("--json", action="store_true", help="print the run's metadata as JSON")
    p.set_defaults(func=_simulate)


def _simulate(args) -> int:
    from ..maneuvers import standard
    from ..simulate import simulate
    from ..vehicle import load_vehicle
    if args.method is not None and args.model != "rt":
        from ..errors import InvalidValueError
        raise InvalidValueError("<argument>", "--method", args.method,
                                "the integration method applies to --model rt (the multibody model uses "
                                "implicit generalized-alpha; set --step)")
    veh = load_vehicle(args.vehicle)
    man = standard(args.maneuver, veh)
    opts = {}
    if args.step is not None:
        opts["step"] = args.step
    if args.method is not None:
        opts["method"] = args.method
    if args.duration is not None:
        opts["duration"] = args.duration
    res = simulate(veh, man, model=args.model, **opts)
    res.write(args.out)
    if args.json:
        json.dump(res.meta, sys.stdout, indent=2, default=str)
        sys.stdout.write("\n")
    else:
        print(f"{args.model} {man.name}: {len(res.t)} samples, {len(res.channels)} channels -> {args.out}")
    return 0
