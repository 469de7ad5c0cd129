"""The strut surrogate in both vehicle models, against the multibody model with the physics strut.

For the bundled hydro tractor, on each maneuver of ``--maneuvers`` (default the validation's
standard set for a strut vehicle: bump, iso5008-smooth, iso5008-rough, moose, comfort-bench,
load-step), four runs of the same :class:`~offhighway.maneuvers.Maneuver`: the real-time model
(RT) and the multibody model (MB), each with the physics strut and with the surrogate.  Per
maneuver the worst excited channel's NRMSE [%] of the reference's range
(:func:`offhighway.surrogate.checks.compare_models`: the validation's channels and all strut
channels) of four pairs, candidate against reference:

* RT surrogate against MB physics (the goal: within 2 %);
* RT physics against MB physics (the real-time model's own error, for reference);
* MB surrogate against MB physics (the surrogate alone, in the multibody model);
* RT surrogate against RT physics (as ``offhighway surrogate check``);

and per surrogate run the output samples outside the training envelope (both front struts;
``meta["surrogate_range"]``).  The multibody runs take ~2 s CPU per simulated second: the default
set, ~240 s simulated per vehicle, ~20 min on one core.

Usage: ``python bench/bench_strut_surrogate_models.py [--weights W] [--maneuvers a,b]
[--duration T] [--json OUT]`` (``--duration`` [s] cuts every maneuver short, the load step
taking its ballast off at half of it; ``--json`` writes every channel's metrics, atomically).
"""

from __future__ import annotations

import argparse
import time

import offhighway as oh
from offhighway.maneuvers import standard
from offhighway.surrogate.checks import compare_models, with_surrogate, worst
from offhighway.cli.surrogate import default_weights
from offhighway.surrogate.data import HELD_OUT_MANEUVERS
from offhighway.validation.run import MANEUVERS, STRUT_MANEUVERS

#: (key, candidate run, reference run, heading)
PAIRS = (
    ("rt_surrogate_vs_mb_physics", "rt surrogate", "mb physics", "RT surrogate vs MB physics"),
    ("rt_physics_vs_mb_physics", "rt physics", "mb physics", "RT physics vs MB physics"),
    ("mb_surrogate_vs_mb_physics", "mb surrogate", "mb physics", "MB surrogate vs MB physics"),
    ("rt_surrogate_vs_rt_physics", "rt surrogate", "rt physics", "RT surrogate vs RT physics"),
)


def maneuver_of(name: str, vehicle, duration: float | None):
    """The standard maneuver ``name``, cut to ``duration`` [s] (as ``offhighway validate --duration``)."""
    over = {}
    if duration is not None:
        over["duration"] = float(duration)
        if name == "load-step":
            over["t_off"] = 0.5 * float(duration)
    return standard(name, vehicle, **over)


def outside(result) -> int:
    """Output samples of either front strut outside the surrogate's training envelope."""
    rep = result.meta.get("surrogate_range") or {}
    return int(sum(r["samples_outside"] for r in rep.values()))


def run(maneuvers, weights, duration=None, progress=print) -> dict:
    """{maneuver: {pair key: {"worst_channel", "worst_nrmse_pct", "channels"}, "outside": {run:
    samples}, "cpu_s": {run: s}}} of the four runs (module docstring)."""
    phys = oh.load_vehicle("hydro")
    sur = with_surrogate(phys, weights)
    doc = {}
    for name in maneuvers:
        man = maneuver_of(name, phys, duration)
        res, cpu = {}, {}
        for model in ("rt", "mb"):
            for label, veh in (("physics", phys), ("surrogate", sur)):
                c0 = time.process_time()
                res[f"{model} {label}"] = oh.simulate(veh, man, model=model)
                cpu[f"{model} {label}"] = time.process_time() - c0
                progress(f"  {name}: {model} {label} done ({cpu[f'{model} {label}']:.1f} s CPU)")
        entry = {
            "duration_s": float(man.duration),
            "held_out": name in HELD_OUT_MANEUVERS,
            "outside": {k: outside(r) for k, r in res.items() if "surrogate" in k},
            "cpu_s": cpu,
        }
        for key, cand, ref, _head in PAIRS:
            met = compare_models(res[cand], res[ref])
            ch, pct = worst(met)
            entry[key] = {"worst_channel": ch, "worst_nrmse_pct": pct, "channels": met}
        doc[name] = entry
    return doc


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", default=str(default_weights()))
    ap.add_argument("--maneuvers", default=",".join(MANEUVERS + STRUT_MANEUVERS))
    ap.add_argument("--duration", type=float, default=None, help="cut every maneuver to this many seconds")
    ap.add_argument("--json", default=None, metavar="OUT", help="write the metrics as JSON (atomically)")
    args = ap.parse_args()
    names = [m.strip() for m in args.maneuvers.split(",") if m.strip()]
    doc = run(names, args.weights, args.duration)
    for key, _cand, _ref, head in PAIRS:
        print(f"{head} (worst excited channel, NRMSE of the reference's range):")
        for name, e in doc.items():
            r = e[key]
            print(f"  {name:16s} {r['worst_nrmse_pct']:6.2f} %  {r['worst_channel']}")
    print("samples outside the training envelope (both front struts):")
    for name, e in doc.items():
        print(f"  {name:16s} " + ", ".join(f"{k} {v}" for k, v in e["outside"].items()))
    if args.json:
        from offhighway.fileio import atomic_write_json

        atomic_write_json(args.json, {"weights": args.weights, "duration_s": args.duration, "maneuvers": doc})
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
