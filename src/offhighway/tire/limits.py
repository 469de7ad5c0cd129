"""The validity ranges of a ``.tir`` file as input limits of the Magic Formula, and their counts.

A fitted Magic Formula is only meant to be used inside the ranges its ``.tir`` file states
(``[VERTICAL_FORCE_RANGE]`` FZMIN/FZMAX, ``[LONG_SLIP_RANGE]`` KPUMIN/KPUMAX,
``[SLIP_ANGLE_RANGE]`` ALPMIN/ALPMAX, ``[INCLINATION_ANGLE_RANGE]`` CAMMIN/CAMMAX); beyond them
the fitted polynomials can do anything.  MF-Tyre and MFeval therefore limit the inputs before
they evaluate the equations (MFeval's "limit checks"), and so do
:func:`offhighway.tire.mf52.forces` and :func:`offhighway.tire.kernel.mf_eval`:

* ``Fz <= 0``: lift-off, every output zero (no limit involved);
* ``Fz > FZMAX``: the equations are evaluated at ``FZMAX``;
* ``0 < Fz < FZMIN``: the pneumatic trail (Dt) and the residual torque (Dr) of the aligning
  moment use ``FZMIN``; the forces keep the real load, so they still vanish with it (no jump
  at lift-off);
* ``kappa``, ``alpha``, ``gamma`` are clipped to [KPUMIN, KPUMAX], [ALPMIN, ALPMAX],
  [CAMMIN, CAMMAX] -- ``alpha`` and ``gamma`` after TYRESIDE mirroring, since the ranges belong
  to the fitted side;
* a range the file does not give is no limit.

Each evaluation also reports which inputs were outside their range as a bitmask of the
``LIM_*`` bits below (whether or not limiting is applied: with it switched off the mask says
where the raw fit was extrapolated).  :func:`counts` turns a history of masks into the per-input
counts that the vehicle models put into their results' ``meta["tire_limits"]``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

#: bit of the mask: Fz above FZMAX
LIM_FZ_MAX = 1
#: bit of the mask: 0 < Fz below FZMIN
LIM_FZ_MIN = 2
#: bit of the mask: kappa outside [KPUMIN, KPUMAX]
LIM_KAPPA = 4
#: bit of the mask: alpha outside [ALPMIN, ALPMAX] (fitted side)
LIM_ALPHA = 8
#: bit of the mask: gamma outside [CAMMIN, CAMMAX] (fitted side)
LIM_GAMMA = 16
#: name -> bit, in the order results list them
BITS: dict[str, int] = {
    "fz_max": LIM_FZ_MAX,
    "fz_min": LIM_FZ_MIN,
    "kappa": LIM_KAPPA,
    "alpha": LIM_ALPHA,
    "gamma": LIM_GAMMA,
}


def counts(masks: ArrayLike) -> dict[str, int]:
    """How many of the masks ``masks`` (any shape; floats or ints holding the ``LIM_*`` bits) have
    each bit set, as ``{name: count}`` (plain ints, JSON-ready)."""
    m = np.asarray(masks).astype(np.int64).ravel()
    return {name: int(np.count_nonzero(m & bit)) for name, bit in BITS.items()}


def summary(masks_by_wheel: Mapping[str, ArrayLike], applied: Mapping[str, object] | None = None) -> dict[str, Any]:
    """``meta["tire_limits"]`` of a run: ``{"samples": n, "applied": {wheel: bool},
    "counts": {wheel: {name: count}}}`` from each wheel's mask history (``n`` samples each);
    ``applied`` tells whether each wheel's tyre limited its inputs or only flagged them."""
    out: dict[str, Any] = {"samples": 0}
    if masks_by_wheel:
        out["samples"] = int(min(np.asarray(m).size for m in masks_by_wheel.values()))
    if applied is not None:
        out["applied"] = {w: bool(a) for w, a in applied.items()}
    out["counts"] = {w: counts(m) for w, m in masks_by_wheel.items()}
    return out
