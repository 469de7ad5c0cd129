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
from .contact import Contact, enveloping_contact, point_contact
from .kernel import mf52_batch, mf52_eval, mf52_eval4, mf52_eval_flags, relaxation_rhs
from .model import Tire, load_tire, pack_params
from .tir import TirFile, TirTable, check_mf52_format, check_mf_format, read_tir

__all__ = ["Tire", "load_tire", "pack_params", "mf52_eval", "mf52_eval_flags", "mf52_eval4", "mf52_batch",
           "relaxation_rhs",
           "Contact", "point_contact", "enveloping_contact", "TirFile", "TirTable", "read_tir",
           "check_mf52_format", "check_mf_format"]
