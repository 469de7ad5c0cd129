"""``offhighway stability --maneuver NAME [--vehicle F] [--method M] [--linearizations N] [--json [OUT]] [--plot PNG]``.

The method defaults to the real-time model's (:data:`offhighway.realtime.integrators.DEFAULT_METHOD`).
"""

from __future__ import annotations

import io
import math


def register(sub) -> None:
    from . import args as ca
    from ..maneuvers.standard import time_history_names as maneuver_names
    from ..analysis.stability import ALL_METHODS
    from ..realtime.integrators import DEFAULT_METHOD
    from .output import json_option

    p = sub.add_parser("stability", help="fixed-step stability: linearise along a run, modes, largest stable step")
    p.add_argument(
        "--maneuver",
        required=True,
        metavar="NAME",
        choices=maneuver_names(),
        help=f"standard maneuver: {', '.join(maneuver_names())}",
    )
    ca.vehicle_option(p)
    p.add_argument(
        "--method",
        default=DEFAULT_METHOD,
        choices=ALL_METHODS,
        help=f"integration method: {', '.join(ALL_METHODS)} (default {DEFAULT_METHOD}, the real-time model's)",
    )
    p.add_argument(
        "--step", type=ca.step, default=None, help="step [s] shown in the plot (default: the real-time default)"
    )
    p.add_argument(
        "--linearizations",
        type=ca.integer(1, 50),
        default=5,
        metavar="N",
        help="linearisation times along the run (1 to 50)",
    )
    p.add_argument("--no-sensitivities", action="store_true", help="skip the parameter sensitivities (faster)")
    json_option(p, "the analysis")
    p.add_argument(
        "--plot",
        metavar="PNG",
        default=None,
        type=ca.output_file(("png",)),
        help="figure (PNG): h*lambda over the method's stability region",
    )
    p.set_defaults(func=_run)


def _run(args) -> int:
    from ..fileio import atomic_write_bytes
    from .output import emit_json, heartbeat, wrote
    from ..maneuvers import standard
    from ..vehicle import load_vehicle
    from ..analysis.along import analyse

    veh = load_vehicle(args.vehicle)
    man = standard(args.maneuver, veh)
    with heartbeat(f"stability {man.name}: linearising along the run"):
        rep = analyse(veh, man, method=args.method, n=args.linearizations, with_sensitivities=not args.no_sensitivities)
    doc = rep.to_dict()
    doc["vehicle"] = {"name": veh.name, "source": veh.source}
    if args.plot:
        from ..realtime import DEFAULT_STEP

        step = args.step if args.step else DEFAULT_STEP
        atomic_write_bytes(args.plot, plot_png(rep, args.method, step))
        wrote(args.plot)
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    _print(rep, args.method)
    return 0


def _fmt_h(h):
    return "none (no stable step)" if h == 0 else ("unlimited" if not math.isfinite(h) else f"{h * 1e3:.3f} ms")


def _print(rep, method) -> None:
    print(
        f"maneuver {rep.maneuver}: {len(rep.lins)} linearisations at t = "
        + ", ".join(f"{l.t:.2f}" for l in rep.lins)
        + " s"
    )
    print("largest stable step per method (minimum along the run):")
    for m, lim in rep.limits.items():
        name = lim.mode.name if lim.mode else "-"
        print(
            f"  {m:<14} {_fmt_h(lim.h):>22}   at t = {lim.t if lim.t is not None else float('nan'):.2f} s   mode: {name}"
        )
    lim = rep.limits[method]
    if lim.mode is not None:
        m = lim.mode
        print(
            f"critical mode for {method}: {m.name}, lambda = {m.eigenvalue.real:.4g} {m.eigenvalue.imag:+.4g}j "
            f"({m.freq_hz:.2f} Hz, zeta {m.zeta:.3f})"
        )
        print("  contributing states (participation):")
        for n, v in m.contributions[:6]:
            print(f"    {v:6.3f}  {n}")
    if rep.sensitivities:
        print("  sensitivities (d ln h_max / d ln p; d lambda / d ln p):")
        for s in rep.sensitivities[:8]:
            print(f"    {s.d_h_rel:+7.3f}   {s.d_lambda.real:+9.3f} {s.d_lambda.imag:+9.3f}j   {s.parameter}")
    lin = rep.lins[0]
    odd = [m for m in lin.modes if m.kind in ("neutral", "unstable")]
    if odd:
        print(f"neutral/unstable modes at t = {lin.t:.2f} s (not constraining the step):")
        for m in odd:
            print(f"    {m.kind:<9} lambda = {m.eigenvalue.real:.3g} {m.eigenvalue.imag:+.3g}j  {m.name}")


def plot_png(rep, method: str, step: float) -> bytes:
    """h*lambda of every linearisation over ``method``'s stability region at step ``step``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from ..analysis.stability import AMPLIFICATION, amplification_matrix, region_grid

    fig, ax = plt.subplots(figsize=(7, 6))
    if method in AMPLIFICATION:
        X, Y, A = region_grid(method, re=(-4, 1), im=(-4, 4))
        ax.contourf(X, Y, A, levels=[0, 1], colors=["#cfe8cf"])
        ax.contour(X, Y, A, levels=[1], colors=["g"])
        for l in rep.lins:
            z = step * l.eigenvalues
            ax.plot(z.real, z.imag, "x", ms=5, label=f"t = {l.t:.2f} s")
        ax.set_xlabel("Re(h lambda)")
        ax.set_ylabel("Im(h lambda)")
        ax.set_title(f"{rep.maneuver}: h lambda, {method}, h = {step * 1e3:g} ms (green: |R| <= 1)")
    else:  # the semi-implicit map: eigenvalues mu of M(h) against the unit circle
        th = np.linspace(0, 2 * np.pi, 400)
        ax.plot(np.cos(th), np.sin(th), "g")
        for l in rep.lins:
            mu = np.linalg.eigvals(amplification_matrix(l.J, step, method, l.lag_rates))
            ax.plot(mu.real, mu.imag, "x", ms=5, label=f"t = {l.t:.2f} s")
        ax.set_xlabel("Re(mu)")
        ax.set_ylabel("Im(mu)")
        ax.set_title(f"{rep.maneuver}: one-step map eigenvalues, {method}, h = {step * 1e3:g} ms")
        ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.legend(fontsize=7, loc="upper left")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()
