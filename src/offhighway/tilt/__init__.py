"""The tilt-table test on the vehicle models: the static stability angle per heading, both models,
against the rigid ISO 16231-2 style calculation.

``tilt_table(vehicle, table=None, models=("rt",))`` -> :class:`TiltTableResult`; the test itself is
data (:class:`offhighway.maneuvers.tilt_table.TiltTable`, ``standard("tilt-table", veh)``), the
sweep is model-agnostic (:mod:`.sweep`), each model's static state on the platform is in
:mod:`.models`, the HTML report in :mod:`.report`.  ``offhighway stability-angle`` is its command.

With both models, the multibody sweep starts from the real-time model's limits (its bisection
brackets them, a few of its angles below them sample the loads): the multibody static solve costs
~100 times the real-time one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import math
import time
from dataclasses import dataclass, field

from ..errors import InvalidValueError
from ..maneuvers.tilt_table import TiltTable
from .models import SOLVERS, mb_statics, solver


from .._lazy import lazy_names

# the sweep imports the compiled wheel-load indicators (numba): loaded on first use
__getattr__, __dir__ = lazy_names(__name__, {"HeadingSweep": ".sweep", "sweep": ".sweep"}, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .sweep import HeadingSweep as HeadingSweep, sweep as sweep


__all__ = ["tilt_table", "TiltTableResult", "HeadingSweep", "TiltTable"]


@dataclass
class TiltTableResult:
    """The tilt table on one vehicle: per model its sweeps by heading, and the rigid calculation.

    ``sweeps[model][i]``: the :class:`~.sweep.HeadingSweep` at ``table.headings[i]``;
    ``rigid[i]``: :func:`offhighway.vehicle.rigid_stability_angle` there;
    ``cpu_s[model]``: the CPU time of its sweeps [s]."""

    vehicle: str
    table: TiltTable
    sweeps: dict
    rigid: list
    cpu_s: dict = field(default_factory=dict)

    def stability_angle(self, model: str = "rt") -> float:
        """The static stability angle [deg] of ``model``: the smallest overturning angle over the
        headings (a heading where the tyres slid first counts with the angle it held)."""
        return min(s.beta_tip for s in self.sweeps[model])

    def first_lift_angle(self, model: str = "rt") -> float:
        """The smallest tilt [deg] at which a wheel of ``model`` lifts, over the headings."""
        return min(s.beta_lift if s.beta_lift is not None else s.beta_tip for s in self.sweeps[model])

    def rigid_angle(self) -> float:
        """The rigid calculation's stability angle [deg]: its smallest over the headings."""
        return min(r.angle_deg for r in self.rigid)

    def rows(self) -> list[dict]:
        """One row per heading: each model's lift-off and overturning angles, the rigid angle."""
        out = []
        for i, h in enumerate(self.table.headings):
            row = {"heading_deg": h, "rigid_deg": self.rigid[i].angle_deg, "rigid_edge": self.rigid[i].edge_name}
            for model, sweeps in self.sweeps.items():
                s = sweeps[i]
                row[f"{model}_lift_deg"] = s.beta_lift
                row[f"{model}_lift_wheel"] = s.lift_wheel
                row[f"{model}_tip_deg"] = s.beta_tip
                row[f"{model}_limit"] = s.limit
            out.append(row)
        return out

    def to_dict(self) -> dict:
        models = list(self.sweeps)
        d = {
            "vehicle": self.vehicle,
            "test": self.table.to_dict(),
            "models": models,
            "stability_angle_deg": {m: self.stability_angle(m) for m in models},
            "first_lift_angle_deg": {m: self.first_lift_angle(m) for m in models},
            "rigid_stability_angle_deg": self.rigid_angle(),
            "rows": self.rows(),
            "cpu_s": self.cpu_s,
            "sweeps": {m: [s.to_dict() for s in sw] for m, sw in self.sweeps.items()},
            "rigid": [r.to_dict() for r in self.rigid],
        }
        if "rt" in self.sweeps and "mb" in self.sweeps:
            d["rt_minus_mb_deg"] = [a.beta_tip - b.beta_tip for a, b in zip(self.sweeps["rt"], self.sweeps["mb"])]
        return d


def tilt_table(vehicle, table: TiltTable | None = None, models=("rt",), progress: bool = False) -> TiltTableResult:
    """Run the tilt-table test ``table`` (default ``standard("tilt-table", vehicle)``) on each of
    ``models`` (``"rt"``, ``"mb"``); ``progress``: a bar with the ETA on stderr."""
    from ..vehicle.stability_angle import rigid_stability_angles
    from .sweep import sweep as _sweep

    if table is None:
        table = TiltTable()
    if not isinstance(table, TiltTable):
        raise InvalidValueError("<argument>", "table", type(table).__name__, "a TiltTable (standard('tilt-table'))")
    models = (models,) if isinstance(models, str) else tuple(models)
    for m in models:
        if m not in SOLVERS:
            raise InvalidValueError("<argument>", "models", m, f"each one of {sorted(SOLVERS)}")
    # the rigid calculation first: a vehicle that cannot stand is refused before any model runs
    rigid = rigid_stability_angles(vehicle, table.headings)
    order = [m for m in ("rt", "mb") if m in models]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(order) * len(table.headings), desc="tilt table", unit="heading", dynamic_ncols=True)
    sweeps, cpu = {}, {}
    statics = None  # the multibody model, built once for every heading
    try:
        for m in order:
            c0 = time.process_time()
            sweeps[m] = []
            for i, heading in enumerate(table.headings):
                start = 0.0
                if m != "rt" and "rt" in sweeps:
                    hint = sweeps["rt"][i]
                    lows = [b for b in (hint.beta_lift, hint.beta_tip) if b is not None]
                    start = max(0.0, math.floor((min(lows) - 3.0) / table.step) * table.step) if lows else 0.0
                if bar is not None:
                    bar.set_postfix_str(f"{m} heading {heading:g} deg")
                if m == "rt":
                    solve = solver(m, vehicle, table, heading)
                else:
                    if statics is None:
                        statics = mb_statics(vehicle, table)
                    solve = solver(m, vehicle, table, heading, statics=statics)
                sweeps[m].append(_sweep(solve, heading, table.step, table.resolution, start=start))
                if bar is not None:
                    bar.update(1)
            cpu[m] = time.process_time() - c0
    finally:
        if bar is not None:
            bar.close()
    return TiltTableResult(
        vehicle=str(getattr(vehicle, "name", "") or getattr(vehicle, "source", "")),
        table=table,
        sweeps=sweeps,
        rigid=rigid,
        cpu_s=cpu,
    )
