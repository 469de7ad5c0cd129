"""Tyres: TNO/Adams ``.tir`` reader, Magic Formula 5.2 (PAC2002) and 6.1/6.2, vertical, relaxation and contact models.

>>> from offhighway.tire import Tire
>>> tire = Tire.from_tir("front.tir")                       # doctest: +SKIP
>>> Fx, Fy, Mx, My, Mz = tire.steady_state(fz, kappa, alpha, gamma, vx=10.0, mode="combined")  # doctest: +SKIP

MF 6.x files (FITTYP 61/62) carry an inflation pressure: ``tire.with_pressure(p_pa)`` (see :mod:`.mf6`).
Compiled kernel for the real-time model, one for both versions: ``p = pack_params(tire, side)`` then
``mf_eval(p, fz, kappa, alpha, gamma, vx, mu, combined)`` (see :mod:`.kernel`).
Axes and signs: TYDEX/ISO W-axis (see :mod:`.mf52`).  The inputs are limited to the file's
validity ranges unless switched off (:mod:`.limits`).

The names ``mf52_eval``, ``mf52_eval_flags``, ``mf52_eval4``, ``mf52_batch`` (the kernels, which
evaluate MF 6.x too) and ``check_mf52_format`` are deprecated: each use warns
(:class:`DeprecationWarning`) and gives ``mf_eval`` ... or ``check_mf_format(tir)[0]``'s function.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import importlib
import warnings

from .._lazy import lazy_names

#: where each public name lives: imported on first use (:mod:`offhighway._lazy`)
_NAMES = {
    "Contact": ".contact",
    "enveloping_contact": ".contact",
    "point_contact": ".contact",
    "mf_batch": ".kernel",
    "mf_eval": ".kernel",
    "mf_eval4": ".kernel",
    "mf_eval_flags": ".kernel",
    "relaxation_rhs": ".kernel",
    "Tire": ".model",
    "load_tire": ".model",
    "pack_params": ".model",
    "TirFile": ".tir",
    "TirTable": ".tir",
    "check_mf_format": ".tir",
    "read_tir": ".tir",
}
#: deprecated name -> (its module, the name of its value there, what to use instead); never kept in
#: the namespace, so that every use warns
_DEPRECATED = {
    "mf52_eval": (".kernel", "mf_eval", "offhighway.tire.mf_eval"),
    "mf52_eval_flags": (".kernel", "mf_eval_flags", "offhighway.tire.mf_eval_flags"),
    "mf52_eval4": (".kernel", "mf_eval4", "offhighway.tire.mf_eval4"),
    "mf52_batch": (".kernel", "mf_batch", "offhighway.tire.mf_batch"),
    "check_mf52_format": (".tir", "_format_label", "offhighway.tire.check_mf_format(tir)[0]"),
}
_lazy_getattr, __dir__ = lazy_names(__name__, _NAMES, globals())

if TYPE_CHECKING:  # the lazily loaded names as a type checker sees them
    from .contact import Contact as Contact, enveloping_contact as enveloping_contact, point_contact as point_contact
    from .kernel import (
        mf_batch as mf_batch,
        mf_eval as mf_eval,
        mf_eval4 as mf_eval4,
        mf_eval_flags as mf_eval_flags,
        relaxation_rhs as relaxation_rhs,
    )
    from .model import Tire as Tire, load_tire as load_tire, pack_params as pack_params
    from .tir import (
        TirFile as TirFile,
        TirTable as TirTable,
        check_mf_format as check_mf_format,
        read_tir as read_tir,
    )


def __getattr__(name: str) -> object:
    """A public name on first use (:func:`offhighway._lazy.lazy_names`); a deprecated one with a
    :class:`DeprecationWarning` at each use."""
    if name in _DEPRECATED:
        module, value, use = _DEPRECATED[name]
        warnings.warn(f"offhighway.tire.{name} is deprecated: use {use}", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(module, __name__), value)
    return _lazy_getattr(name)


__all__ = [
    "Tire",
    "load_tire",
    "pack_params",
    "mf_eval",
    "mf_eval_flags",
    "mf_eval4",
    "mf_batch",
    "relaxation_rhs",
    "Contact",
    "point_contact",
    "enveloping_contact",
    "TirFile",
    "TirTable",
    "read_tir",
    "check_mf_format",
]
