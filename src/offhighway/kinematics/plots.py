"""Figures of the K&C tables: each quantity versus pure bounce, pure roll and pure steer.

Uses matplotlib's object API with the Agg canvas (no global backend switch); each
figure is written atomically as PNG.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..fileio import atomic_write_bytes
from .tables import QUANTITIES, KCTables

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

#: display scale and unit per SI unit
_DISPLAY = {
    "rad": (180.0 / math.pi, "deg"),
    "m": (1000.0, "mm"),
    "m/m": (1.0, "m/m"),
    "1": (100.0, "%"),
    "%": (1.0, "%"),
}


def _figure(width: float = 12.0, height: float = 3.8) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return atomic_write_bytes(path, buf.getvalue())


def plot_quantity(kc: KCTables, quantity: str, path: str | os.PathLike[str]) -> Path:
    """Three panels: versus travel (both wheels, pure bounce), versus opposite travel (pure roll:
    left +travel, right -travel, plotted over the left travel) and versus rack (pure steer)."""
    unit = QUANTITIES.get(quantity, ("", ""))[0]
    scale, shown = _DISPLAY.get(unit, (1.0, unit))
    t = np.linspace(kc.travel[0], kc.travel[-1], 201)
    r = np.linspace(kc.rack[0], kc.rack[-1], 201)
    zero = np.zeros_like(t)
    fig = _figure()
    axes = fig.subplots(1, 3)
    for side, style in (("left", "-"), ("right", "--")):
        if side not in kc.tables:
            continue
        bounce = kc.evaluate(side, quantity, t, zero)[0]
        roll = kc.evaluate(side, quantity, t if side == "left" else -t, zero)[0]
        steer = kc.evaluate(side, quantity, np.zeros_like(r), r)[0]
        axes[0].plot(t * 1e3, bounce * scale, style, label=side)
        axes[1].plot(t * 1e3, roll * scale, style, label=side)
        axes[2].plot(r * 1e3, steer * scale, style, label=side)
    titles = ("pure bounce (rack 0)", "pure roll (right = -left travel)", "pure steer (travel 0)")
    xlabels = ("wheel travel [mm] (bump +)", "left wheel travel [mm]", "rack travel [mm]")
    for ax, title, xl in zip(axes, titles, xlabels):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xl)
        ax.set_ylabel(f"{quantity} [{shown}]")
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8)
    fig.suptitle(f"{quantity}: {QUANTITIES.get(quantity, ('', ''))[1]}", fontsize=10)
    fig.tight_layout()
    return _save(fig, Path(path))


def plot_curves(kc: KCTables, path: str | os.PathLike[str]) -> Path:
    """Roll centre, anti-dive, road-wheel steer angles and Ackermann error."""
    fig = _figure(12.0, 7.5)
    axes = fig.subplots(2, 2).ravel()
    t, r = kc.travel * 1e3, kc.rack * 1e3
    deg = 180.0 / math.pi
    c = kc.curves
    if c:
        axes[0].plot(t, c["roll_centre_height"] * 1e3, label="pure bounce")
        axes[0].plot(t, c["roll_centre_height_roll"] * 1e3, "--", label="pure roll (left travel)")
        axes[0].set(title="roll-centre height above ground", xlabel="travel [mm]", ylabel="[mm]")
        axes[1].plot(t, c["anti_dive_left"] * 100, label="left")
        axes[1].plot(t, c["anti_dive_right"] * 100, "--", label="right")
        axes[1].set(title="anti-dive (outboard brakes)", xlabel="travel [mm]", ylabel="[%]")
        axes[2].plot(r, c["steer_left"] * deg, label="left")
        axes[2].plot(r, c["steer_right"] * deg, "--", label="right")
        axes[2].set(title="road-wheel steer angle (travel 0)", xlabel="rack [mm]", ylabel="[deg]")
        axes[3].plot(r, c["ackermann_error"] * deg, label="outer - Ackermann")
        axes[3].set(title="Ackermann error", xlabel="rack [mm]", ylabel="[deg]")
    for ax in axes:
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, Path(path))


def plot_all(kc: KCTables, out_dir: str | os.PathLike[str]) -> list[Path]:
    out = Path(out_dir)
    paths = [plot_quantity(kc, q, out / f"kc_{q}.png") for q in kc.quantities]
    if kc.curves:
        paths.append(plot_curves(kc, out / "kc_curves.png"))
    return paths


__all__ = ["plot_quantity", "plot_curves", "plot_all"]
