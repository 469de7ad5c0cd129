"""offhighway.compare: vehicles x maneuvers x models, a KPI table, overlays, one MDF4, a report.

>>> import offhighway as oh
>>> hyd = oh.load_vehicle("hydro")
>>> v = hyd.with_changes({"front_suspension.strut.precharge_pressure": 3e6})
>>> comp = oh.compare({"hydro": hyd, "softer": v}, ["iso5008-rough", "moose"], models="both",
...                   out="out/compare")                                              # doctest: +SKIP
>>> comp.value("softer", "moose", "mb", "roll.peak")                                  # doctest: +SKIP

The module is callable: ``oh.compare(...)`` is :func:`compare` (``oh.compare.compare(...)`` too).

* :mod:`.runs` -- the inputs (vehicles, variants as data, maneuvers with options, models) and the
  runs, with a progress bar;
* :mod:`.kpis` -- the KPIs per maneuver, from the study metric library;
* :mod:`.comparison` -- :func:`compare` and :class:`Comparison` (lookup, table, files);
* :mod:`.export` -- the KPI table as CSV and JSON, every run in one MDF4 file;
* :mod:`.report` -- the HTML report and its figures;
* :mod:`.cli` -- ``offhighway compare`` and its inline variants (``--variant``).

See ``docs/compare.md``.
"""

from __future__ import annotations

import sys
import types

from .comparison import Comparison, compare
from .kpis import GENERIC, KPI_SETS, KPIS, Kpi, kpi, kpis_for
from .runs import ManeuverSpec, Run, VariantSpec, parse_maneuver

__all__ = [
    "compare",
    "Comparison",
    "Run",
    "Kpi",
    "KPIS",
    "KPI_SETS",
    "GENERIC",
    "kpi",
    "kpis_for",
    "parse_maneuver",
    "VariantSpec",
    "ManeuverSpec",
]


class _CallableModule(types.ModuleType):
    """This package as a module that can be called: ``offhighway.compare(...)`` runs
    :func:`compare` (importing a submodule binds the package, not a function, to
    ``offhighway.compare``, so the package itself is what must be callable)."""

    def __call__(self, *args, **kwargs) -> Comparison:
        return compare(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
