"""Tyres: TNO/Adams ``.tir`` reader, Magic Formula 5.2 (PAC2002) and 6.1/6.2, vertical, relaxation and contact models.

>>> from offhighway.tire import Tire
>>> tire = Tire.from_tir("front.tir")                       # doctest: +SKIP
>>> Fx, Fy, Mx, My, Mz = tire.steady_state(fz, kappa, alpha, gamma, vx=10.0, mode="combined")  # doctest: +SKIP

MF 6.x files (FITTYP 61/62) carry an inflation pressure: ``tire.with_pressure(p_pa)`` (see :mod:`.mf6`).
Compiled kernel for the real-time model: ``p = pack_params(tire, side)`` then
``mf52_eval(p, fz, kappa, alpha, gamma, vx, mu, combined)`` (see :mod:`.kernel`).
Axes and signs: TYDEX/ISO W-axis (see :mod:`.mf52`).  The inputs are limited to the file's
validity ranges unless switched off (:mod:`.limits`).
"""
from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "Contact": ".contact", "enveloping_contact": ".contact", "point_contact": ".contact",
    "mf52_batch": ".kernel", "mf52_eval": ".kernel", "mf52_eval4": ".kernel", "mf52_eval_flags": ".kernel",
    "relaxation_rhs": ".kernel",
    "Tire": ".model", "load_tire": ".model", "pack_params": ".model",
    "TirFile": ".tir", "TirTable": ".tir", "check_mf52_format": ".tir", "check_mf_format": ".tir",
    "read_tir": ".tir",
}
__getattr__, __dir__ = lazy_names(__name__, _NAMES, globals())

__all__ = ["Tire", "load_tire", "pack_params", "mf52_eval", "mf52_eval_flags", "mf52_eval4", "mf52_batch",
           "relaxation_rhs",
           "Contact", "point_contact", "enveloping_contact", "TirFile", "TirTable", "read_tir",
           "check_mf52_format", "check_mf_format"]
