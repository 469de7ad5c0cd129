"""Load cases: ballast and implements as masses added to the sprung body.

A load case's masses are combined with the base vehicle's bare sprung body by
:func:`offhighway.vehicle.masses.combined_body` (the parallel-axis theorem, the vehicle layer's one
implementation, which also combines a vehicle file's ``[[added_masses]]``); the result is written
back into the vehicle-file fields ``masses.m_sp``, ``geometry.w_f``, ``geometry.h_cog`` and
``inertias.I_sp``, so every model and the static equilibrium see the loaded tractor.
"""
from __future__ import annotations

import numpy as np

from ..errors import InvalidValueError
from ..vehicle.masses import combined_body, inertia_matrix


def combined_sprung_body(m_sp: float, cog: np.ndarray, inertia: np.ndarray, masses) -> tuple:
    """(mass [kg], CoG [m], inertia about the CoG [kg m^2]) of the sprung body with ``masses``
    (objects with ``mass``, ``position``, ``inertia``) added:
    :func:`offhighway.vehicle.masses.combined_body`."""
    return combined_body(m_sp, cog, inertia, masses)


def load_case_changes(vehicle, load_case) -> dict:
    """The vehicle-file changes (``masses.m_sp``, ``geometry.w_f``, ``geometry.h_cog``,
    ``inertias.I_sp``) that put ``load_case``'s masses on ``vehicle`` (a loaded vehicle, or
    anything with its file data as ``raw`` and a ``source``); empty for none.  The file must give
    these fields as plain SI numbers (checked against a loaded vehicle's SI values): the changes
    are written back as such."""
    if not load_case.masses:
        return {}
    raw = vehicle.raw
    fields = {"masses.m_sp": ("masses", "m_sp"), "geometry.w_f": ("geometry", "w_f"),
              "geometry.h_cog": ("geometry", "h_cog"), "inertias.I_sp": ("inertias", "I_sp")}
    values = {}
    for name, (table, key) in fields.items():
        value = raw.get(table, {}).get(key)
        try:
            values[name] = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            values[name] = None
        # a loaded vehicle's SI values of its file's bare sprung body (without its [[added_masses]])
        bare = getattr(vehicle, "bare_sprung_fields", None)
        si = bare if table != "inertias" and isinstance(bare, dict) else None
        if values[name] is None or not np.all(np.isfinite(values[name])) or (
                si is not None and not np.isclose(float(values[name]), float(si[name]))):
            # the changes are written back as plain numbers: the file must state these in SI numbers
            raise InvalidValueError(vehicle.source, name, value, "a load case needs this field as a plain number in "
                                    "SI units (kg, m, kg m^2) in the base vehicle file")
    m_sp, w_f, h_cog = (float(values[k]) for k in ("masses.m_sp", "geometry.w_f", "geometry.h_cog"))
    inertia = inertia_matrix(values["inertias.I_sp"])
    m, c, inertia_c = combined_body(m_sp, np.array([-w_f, 0.0, h_cog]), inertia, load_case.masses)
    return {"masses.m_sp": m, "geometry.w_f": float(-c[0]), "geometry.h_cog": float(c[2]),
            "inertias.I_sp": [[float(v) for v in row] for row in inertia_c]}
