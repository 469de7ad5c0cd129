"""``offhighway tire show F.tir [--json [OUT]]`` and ``offhighway tire curves F.tir --out fig.png``
(Magic Formula 5.2, 6.1 and 6.2 property files)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import io

import numpy as np

from . import args as ca
from ..fileio import atomic_write_bytes

if TYPE_CHECKING:
    from ..tire.model import Tire
from .output import emit_json, json_option, wrote


def register(sub) -> None:
    p = sub.add_parser("tire", help="inspect a Magic Formula tyre (.tir: MF 5.2, 6.1, 6.2)")
    tsub = p.add_subparsers(dest="tire_command", metavar="ACTION")
    show = tsub.add_parser("show", help="parameters (SI), defaults used and validity ranges")
    show.add_argument("file", metavar="F.tir", type=ca.input_file("tyre property file"))
    json_option(show, "the tyre's summary")
    show.set_defaults(func=_show)
    curves = tsub.add_parser("curves", help="plot Fx-kappa, Fy-alpha, Mz-alpha at several loads and cambers")
    curves.add_argument("file", metavar="F.tir", type=ca.input_file("tyre property file"))
    curves.add_argument(
        "--out",
        metavar="FIG.png",
        required=True,
        type=ca.figure_file,
        help="figure file (png, pdf, svg, ...: the suffix chooses)",
    )
    curves.add_argument(
        "--loads",
        metavar="F",
        type=ca.real(0.0, 5.0, low_open=True),
        nargs="+",
        default=None,
        help="loads as fractions of FNOMIN, each in (0, 5] (default 0.5 1 1.5)",
    )
    curves.add_argument(
        "--cambers",
        metavar="DEG",
        type=ca.real(-30.0, 30.0, unit="deg"),
        nargs="+",
        default=[0.0, 4.0],
        help="camber angles in degrees, each in [-30, 30] (default 0 4)",
    )
    curves.add_argument(
        "--vx",
        type=ca.real(0.0, 150.0, unit="m/s", low_open=True),
        default=None,
        help="speed [m/s] in (0, 150] (default LONGVL)",
    )
    curves.set_defaults(func=_curves)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


def _show(args) -> int:
    from ..tire.model import Tire

    tire = Tire.from_tir(args.file)
    doc = tire.summary()
    if args.json is not None:
        emit_json(doc, args.json)
        return 0
    print(
        f"{doc['file']}\n  format {doc['format']}, USE_MODE {doc['use_mode']}, TYRESIDE {doc['tyreside']}, "
        f"contact {doc['contact_model']}"
    )
    d = doc["dimension"]
    print("  dimension [m]: " + ", ".join(f"{k}={v:g}" for k, v in d.items() if v is not None))
    v = doc["vertical"]
    print(
        f"  vertical: FNOMIN={v['FNOMIN']:g} N, stiffness={v['VERTICAL_STIFFNESS']:g} N/m, "
        f"damping={v['VERTICAL_DAMPING']:g} N s/m, load curve={'yes' if v['DEFLECTION_LOAD_CURVE'] else 'no'}, "
        f"bottoming curve={'yes' if v['BOTTOMING_CURVE'] else 'no'}, "
        f"BREFF={v['BREFF']:g} DREFF={v['DREFF']:g} FREFF={v['FREFF']:g}"
    )
    kx, ky = tire.slip_stiffness(tire.fnomin)
    dx, dy = tire.peak_factors(tire.fnomin)
    sk, sa = tire.relaxation_lengths(tire.fnomin)
    print(
        f"  at FNOMIN: Kx={float(kx):.4g} N, Kya={float(ky):.4g} N/rad, mu_x={float(dx) / tire.fnomin:.3f}, "
        f"mu_y={float(dy) / tire.fnomin:.3f}, sigma_kappa={float(sk):.3f} m, sigma_alpha={float(sa):.3f} m"
    )
    print("  validity ranges:")
    r = doc["ranges"]
    for lo, hi, unit in (
        ("KPUMIN", "KPUMAX", "-"),
        ("ALPMIN", "ALPMAX", "rad"),
        ("CAMMIN", "CAMMAX", "rad"),
        ("FZMIN", "FZMAX", "N"),
    ):
        a, b = r[lo], r[hi]
        txt = (
            "not given"
            if a is None and b is None
            else f"[{a if a is not None else '-inf'}, {b if b is not None else 'inf'}] {unit}"
        )
        print(f"    {lo[:-3]:<4} {txt}")
    for group, coeffs in doc["coefficients"].items():
        print(f"  [{group}]")
        items = [f"{k}={val:g}" for k, val in coeffs.items()]
        for i in range(0, len(items), 6):
            print("    " + "  ".join(items[i : i + 6]))
    if doc["defaulted"]:
        print(f"  defaulted (not in file): {', '.join(doc['defaulted'])}")
    if doc["vendor_sections"]:
        print(f"  other sections kept: {', '.join(doc['vendor_sections'])}")
    return 0


def curves_figure(tire: "Tire", loads=None, cambers_deg=(0.0, 4.0), vx=None):
    """A matplotlib Figure (Agg) with Fx-kappa, Fy-alpha and Mz-alpha (pure slip) at ``loads``
    (fractions of FNOMIN) and ``cambers_deg``."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    loads = loads or [0.5, 1.0, 1.5]
    fig = Figure(figsize=(13, 4.2), constrained_layout=True)
    axs = fig.subplots(1, 3)
    kappa = np.linspace(-1.0, 1.0, 401)
    alpha = np.linspace(-0.6, 0.6, 401)
    styles = ["-", "--", ":", "-."]
    for li, f in enumerate(loads):
        fz = f * tire.fnomin
        for ci, cam in enumerate(cambers_deg):
            g = np.deg2rad(cam)
            ls = styles[ci % len(styles)]
            lab = f"Fz={fz / 1e3:.1f} kN, γ={cam:g}°"
            color = f"C{li}"
            fx = tire.steady_state(fz, kappa, 0.0, g, vx=vx, mode="pure")[0]
            fy, _, _, mz = tire.steady_state(fz, 0.0, alpha, g, vx=vx, mode="pure")[1:]
            axs[0].plot(kappa, fx / 1e3, ls, color=color, label=lab)
            axs[1].plot(np.rad2deg(alpha), fy / 1e3, ls, color=color, label=lab)
            axs[2].plot(np.rad2deg(alpha), mz, ls, color=color, label=lab)
    for ax, xl, yl in zip(axs, ("κ [-]", "α [deg]", "α [deg]"), ("Fx [kN]", "Fy [kN]", "Mz [N m]")):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
    axs[0].set_title("longitudinal force (pure slip)")
    axs[1].set_title("lateral force (pure slip)")
    axs[2].set_title("aligning moment (pure slip)")
    axs[1].legend(fontsize=7)
    doc = tire.summary()
    version = int(doc["mf_version"])
    fig.suptitle(f"{tire.path} — {doc['format']} (MF {version // 10}.{version % 10}), W-axis", fontsize=9)
    return fig


def _curves(args) -> int:
    from ..tire.model import Tire

    tire = Tire.from_tir(args.file)
    fig = curves_figure(tire, args.loads, args.cambers, args.vx)
    fmt = args.out.suffix[1:].lower()
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=120)
    atomic_write_bytes(args.out, buf.getvalue())
    wrote(args.out)
    return 0
