"""Plausibility checks of a ``.tir`` file's values and of the tyre model they make.

:func:`check_file_values` checks every value the file gives against the limits of
:data:`offhighway.tire.coefficients.VALIDITY` (SI, after the ``[UNITS]`` conversion) and the
rules between values; :func:`check_model` evaluates the constructed :class:`~offhighway.tire.Tire`
at a few points inside the file's ranges and rejects a file whose coefficients make the Magic
Formula, the relaxation lengths, the rolling radius or the static deflection non-finite or
absurd.  Both raise :class:`~offhighway.errors.InvalidValueError` naming the file, the field
(``"line N: NAME"`` or the coefficient group) and the value.  The table and the rules are listed
in ``docs/tire.md`` ("Validity of file values").
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InvalidValueError
from ._types import FloatArray
from .coefficients import VALIDITY, VALIDITY_ROWS
from .tir import TirFile

if TYPE_CHECKING:  # pragma: no cover
    from .model import Tire

#: name -> why its limits are what they are (the last column of the table)
_WHY = {n: why for _label, names, _lo, _hi, _unit, why in VALIDITY_ROWS for n in names}


def why_limited(name: str) -> str:
    """Why ``name``'s plausibility limits are what they are (:data:`VALIDITY_ROWS`)."""
    return _WHY.get(name, "")


#: (min, max) pairs that must be ordered
_ORDERED = (
    ("FZMIN", "FZMAX"),
    ("KPUMIN", "KPUMAX"),
    ("ALPMIN", "ALPMAX"),
    ("CAMMIN", "CAMMAX"),
    ("PRESMIN", "PRESMAX"),
)
#: (divisor, its factor): the divisor must be > 0 where the factor is not zero
_DIVISORS = (
    ("PKY2", "PKY1", "the load (in FNOMIN) at which the cornering stiffness peaks"),
    ("PTY2", "PTY1", "the load (in FNOMIN) at which the lateral relaxation length peaks"),
)
#: output of the Magic Formula -> the coefficient group most likely to blame for a non-finite one
_GROUPS = {
    "Fx": "[LONGITUDINAL_COEFFICIENTS]",
    "Fy": "[LATERAL_COEFFICIENTS]",
    "Mx": "[OVERTURNING_COEFFICIENTS]",
    "My": "[ROLLING_COEFFICIENTS]",
    "Mz": "[ALIGNING_COEFFICIENTS]",
}
#: slips [-] and slip angles [rad] of the check points
_KAPPAS = (-0.1, 0.0, 0.1)
_ALPHAS = (-0.1, 0.0, 0.1)


def check_file_values(tir: TirFile) -> None:
    """Check the values ``tir`` gives (defaults are not checked): each within its limits of
    :data:`~offhighway.tire.coefficients.VALIDITY` after conversion to SI, and the rules between
    them (ranges ordered, RIM_RADIUS below UNLOADED_RADIUS, PKY2/PTY2 > 0 where PKY1/PTY1 != 0).
    A value that is no number raises :class:`~offhighway.errors.FileFormatError`, one outside
    its limits :class:`~offhighway.errors.InvalidValueError`."""
    si: dict[str, float] = {}
    for name, (lo, hi, unit) in VALIDITY.items():
        if not tir.has(name):
            continue
        v = tir.get_si(name)  # typed errors for a string or an overflow
        si[name] = v
        if not lo <= v <= hi:
            raw = tir.get(name)
            conv = "" if v == raw else f" ({v:g} {unit} in SI)"
            raise InvalidValueError(
                tir.path,
                tir.where(name),
                raw,
                f"outside the plausible range {lo:g} .. {hi:g} {unit}{conv}: {_WHY[name]}",
            )
    for lo_name, hi_name in _ORDERED:
        if lo_name in si and hi_name in si and si[lo_name] > si[hi_name]:
            raise InvalidValueError(
                tir.path,
                tir.where(lo_name),
                tir.get(lo_name),
                f"{lo_name} must not exceed {hi_name} = {tir.get(hi_name)!r} ({tir.where(hi_name)})",
            )
    rim, r0 = si.get("RIM_RADIUS"), si.get("UNLOADED_RADIUS")
    if rim is not None and r0 is not None and rim >= r0:
        raise InvalidValueError(
            tir.path,
            tir.where("RIM_RADIUS"),
            tir.get("RIM_RADIUS"),
            f"the rim radius must be below UNLOADED_RADIUS = {r0:g} m",
        )
    for divisor, factor, what in _DIVISORS:
        if si.get(factor, 0.0) != 0.0 and not si.get(divisor, 0.0) > 0.0:
            raise InvalidValueError(
                tir.path,
                tir.where(divisor),
                tir.get(divisor, 0.0),
                f"must be > 0 where {factor} = {tir.get(factor)!r} is not zero: {what}",
            )


def _first_bad(arr: FloatArray) -> tuple[int, ...] | None:
    bad = ~np.isfinite(arr)
    return tuple(int(i) for i in np.argwhere(bad)[0]) if bad.any() else None


def check_model(tire: "Tire") -> None:
    """Evaluate ``tire`` where its file says it is valid and raise
    :class:`~offhighway.errors.InvalidValueError` when a result is not finite or absurd:

    * the static deflection at FNOMIN [m] must be below half the free radius and below the
      section height ``UNLOADED_RADIUS - RIM_RADIUS`` (else a stiffness or a load is off by
      orders of magnitude, e.g. a wrong ``[UNITS]`` entry);
    * :meth:`~offhighway.tire.Tire.steady_state` finite, pure and combined slip, at
      Fz = FNOMIN (and FZMIN, FZMAX where given) [N], kappa 0, +-0.1, alpha 0, +-0.1 [rad],
      gamma 0 (and CAMMIN, CAMMAX) [rad], vx = LONGVL -- the message names the coefficient group
      of the first non-finite output (Fx: longitudinal, Fy: lateral, Mx: overturning, My:
      rolling, Mz: aligning);
    * relaxation lengths and the effective rolling radius finite at those loads / at FNOMIN.
    """
    c = tire.params
    path = tire.path
    r0, fnom = tire.unloaded_radius, tire.fnomin
    vert = tire.vertical
    where_cz = "[DEFLECTION_LOAD_CURVE]" if vert.curve is not None else tire.tir.where("VERTICAL_STIFFNESS")
    rho = float(tire.static_deflection(fnom))
    limit, what = 0.5 * r0, "half the free radius"
    rim = c.get("RIM_RADIUS")
    if rim and 0.0 < r0 - rim < limit:
        limit, what = r0 - rim, "the section height UNLOADED_RADIUS - RIM_RADIUS"
    if not (math.isfinite(rho) and rho < limit):
        raise InvalidValueError(
            path,
            where_cz,
            rho,
            f"static deflection [m] at FNOMIN = {fnom:g} N is not below {what} "
            f"({limit:g} m): the vertical stiffness or FNOMIN is implausible "
            f"(a wrong [UNITS] entry?)",
        )

    fzs = [fnom] + [c[k] for k in ("FZMIN", "FZMAX") if c.get(k) is not None and c[k] > 0.0]
    gammas = [0.0] + [c[k] for k in ("CAMMIN", "CAMMAX") if c.get(k) is not None]
    F = np.array(fzs, dtype=float)[:, None, None, None]
    K = np.array(_KAPPAS)[None, :, None, None]
    A = np.array(_ALPHAS)[None, None, :, None]
    G = np.array(gammas, dtype=float)[None, None, None, :]
    with np.errstate(all="ignore"):
        for mode in ("pure", "combined"):
            out = tire.steady_state(F, K, A, G, mode=mode)
            for name, o in zip(("Fx", "Fy", "Mx", "My", "Mz"), out):
                o = np.broadcast_to(np.asarray(o, dtype=float), np.broadcast_shapes(F.shape, K.shape, A.shape, G.shape))
                i = _first_bad(o)
                if i is not None:
                    raise InvalidValueError(
                        path,
                        _GROUPS[name],
                        float(o[i]),
                        f"the Magic Formula gives a non-finite {name} at Fz = {fzs[i[0]]:g} N, "
                        f"kappa = {_KAPPAS[i[1]]:g}, alpha = {_ALPHAS[i[2]]:g} rad, gamma = {gammas[i[3]]:g} rad "
                        f"({mode} slip): check the coefficients of {_GROUPS[name]}, their scaling factors "
                        f"and FNOMIN/LFZO",
                    )
        sk, sa = tire.relaxation_lengths(np.array(fzs, dtype=float))
        for arr, group in ((sk, "[LONGITUDINAL_COEFFICIENTS] PTX1-PTX3"), (sa, "[LATERAL_COEFFICIENTS] PTY1, PTY2")):
            i = _first_bad(np.asarray(arr, dtype=float))
            if i is not None:
                raise InvalidValueError(
                    path,
                    group,
                    float(np.asarray(arr)[i]),
                    f"the relaxation length [m] at Fz = {fzs[i[0]]:g} N is not finite",
                )
        re_ = float(tire.effective_rolling_radius(deflection=rho))
        if not math.isfinite(re_):
            raise InvalidValueError(
                path,
                "[VERTICAL] BREFF, DREFF, FREFF",
                re_,
                f"the effective rolling radius [m] at FNOMIN = {fnom:g} N is not finite",
            )
