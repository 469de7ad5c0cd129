"""Load cases: ballast and implements as point masses added to the sprung body.

The vehicle file describes the sprung body by its mass ``masses.m_sp``, its CoG
``(-geometry.w_f, 0, geometry.h_cog)`` (chassis frame, on the centre plane) and its inertia
``inertias.I_sp`` about that CoG.  A load case adds rigid masses ``m_i`` at positions ``p_i``
with own inertias ``J_i`` (principal, chassis axes); the combined body is

    m'   = m_sp + sum m_i
    c'   = (m_sp c_sp + sum m_i p_i) / m'
    I'   = I_sp + m_sp S(c_sp - c') + sum (J_i + m_i S(p_i - c')),   S(d) = |d|^2 E - d d^T

(the parallel-axis theorem about the new CoG).  The result is written back into the same
three vehicle-file fields, so every model and the static equilibrium see the loaded tractor.
"""
from __future__ import annotations

import numpy as np

from ..errors import InvalidValueError


def _steiner(d: np.ndarray) -> np.ndarray:
    return float(d @ d) * np.eye(3) - np.outer(d, d)


def _inertia_matrix(value) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    return np.diag(a) if a.shape == (3,) else a.reshape(3, 3)


def combined_sprung_body(m_sp: float, cog: np.ndarray, inertia: np.ndarray, masses) -> tuple:
    """(mass [kg], CoG [m], inertia about the CoG [kg m^2]) of the sprung body with ``masses``
    (objects with ``mass``, ``position``, ``inertia``) added."""
    cog = np.asarray(cog, dtype=float)
    parts = [(float(m_sp), cog, np.asarray(inertia, dtype=float))]
    parts += [(pm.mass, np.asarray(pm.position, dtype=float), np.diag(np.asarray(pm.inertia, dtype=float)))
              for pm in masses]
    m = sum(pi[0] for pi in parts)
    c = sum(pi[0] * pi[1] for pi in parts) / m
    inertia_c = sum(pi[2] + pi[0] * _steiner(pi[1] - c) for pi in parts)
    return m, c, inertia_c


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
        si = getattr(vehicle, table, None) if table != "inertias" else None     # a loaded vehicle's SI values
        if values[name] is None or not np.all(np.isfinite(values[name])) or (
                si is not None and not np.isclose(float(values[name]), float(si[key]))):
            # the changes are written back as plain numbers: the file must state these in SI numbers
            raise InvalidValueError(vehicle.source, name, value, "a load case needs this field as a plain number in "
                                    "SI units (kg, m, kg m^2) in the base vehicle file")
    m_sp, w_f, h_cog = (float(values[k]) for k in ("masses.m_sp", "geometry.w_f", "geometry.h_cog"))
    inertia = _inertia_matrix(values["inertias.I_sp"])
    m, c, inertia_c = combined_sprung_body(m_sp, np.array([-w_f, 0.0, h_cog]), inertia, load_case.masses)
    return {"masses.m_sp": m, "geometry.w_f": float(-c[0]), "geometry.h_cog": float(c[2]),
            "inertias.I_sp": [[float(v) for v in row] for row in inertia_c]}
