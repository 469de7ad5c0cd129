"""The tilt-table sweep of one model at one heading: static equilibria at rising tilt, the limits
refined by bisection.

The sweep knows nothing of the model: it calls ``solve(beta_deg)`` -> the four wheel loads [N]
(``{"fl": .., "fr": .., "rl": .., "rr": ..}``) of the model's static state on the platform tilted
by ``beta_deg`` (:mod:`.models`), which raises :class:`~offhighway.errors.TippingError` where the
vehicle has no stance (two wheels or more off the ground),
:class:`~offhighway.errors.SlidingError` where the tyres or the brakes cannot hold it, and any
other :class:`~offhighway.errors.SimulationError` where its solver finds no static state.

From the loads over the tilt:

* ``beta_lift`` [deg]: the first wheel's load reaches zero (bisection on "all four wheels carry
  more than :data:`~offhighway.wheel.loads.LIFT_FRACTION` of the mean load", then the wheel's load
  extrapolated linearly to zero from the last two points before it lifts);
* ``beta_tip`` [deg]: the static overturning angle, the last static equilibrium (bisection on "a
  static state exists", then the last wheel still on the uphill side extrapolated to zero load
  likewise).  Where the tyres or the brakes give first, ``limit`` is ``"sliding"`` and ``beta_tip``
  the last angle the vehicle held; where the model finds no static state for another reason (its
  solver: e.g. a tyre's carcass deflected into the Magic Formula's falling branch), ``"unresolved"``
  and the last angle held; where nothing fails up to
  :data:`~offhighway.maneuvers.tilt_table.MAX_TILT_DEG`, ``"none"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from ..errors import NoEquilibriumError, SimulationError, SlidingError, TippingError
from ..maneuvers.tilt_table import MAX_TILT_DEG
from ..wheel.loads import LIFT_FRACTION

WHEELS = ("fl", "fr", "rl", "rr")
#: how many bisection steps at most (2 deg to 0.02 deg takes 7)
MAX_BISECTIONS = 30
#: a static solver that fails with no verdict (neither tipping nor sliding) is tried once more this
#: much [deg] lower (at most a quarter of the resolution) before the failure counts
NUDGE_DEG = 0.01
#: a model that finds no static state, with the least loaded standing wheel's load extrapolating to
#: zero within this many degrees beyond, is going over: tipping at that zero (near the overturning
#: point the equilibrium folds, and a Newton search loses it a little before)
NEAR_TIP_DEG = 2.0


@dataclass
class HeadingSweep:
    """The tilt-table result of one model at one heading ``heading`` [deg].

    ``beta`` [deg] and ``fz`` (per wheel, [N]) every static state solved, in rising tilt;
    ``beta_lift`` [deg] and ``lift_wheel``: the first wheel to lift (None if none did);
    ``beta_tip`` [deg]: the static overturning angle (or the last angle held, see ``limit``);
    ``tip_wheels``: the wheels off the ground beyond it; ``limit``: ``"tipping"``, ``"sliding"``,
    ``"unresolved"`` or ``"none"``; ``message``: the model's reason at the first angle past the limit."""

    heading: float
    beta: list = field(default_factory=list)
    fz: dict = field(default_factory=lambda: {w: [] for w in WHEELS})
    beta_lift: float | None = None
    lift_wheel: str | None = None
    beta_tip: float | None = None
    tip_wheels: tuple = ()
    limit: str = "none"
    message: str = ""
    solves: int = 0

    def add(self, beta: float, fz: dict) -> None:
        self.beta.append(float(beta))
        for w in WHEELS:
            self.fz[w].append(float(fz[w]))

    def ordered(self) -> "HeadingSweep":
        """The same sweep with its samples sorted by tilt (bisection adds them out of order)."""
        order = sorted(range(len(self.beta)), key=self.beta.__getitem__)
        self.beta = [self.beta[i] for i in order]
        self.fz = {w: [v[i] for i in order] for w, v in self.fz.items()}
        return self

    def to_dict(self) -> dict:
        return {
            "heading_deg": self.heading,
            "beta_lift_deg": self.beta_lift,
            "lift_wheel": self.lift_wheel,
            "beta_tip_deg": self.beta_tip,
            "tip_wheels": list(self.tip_wheels),
            "limit": self.limit,
            "message": self.message,
            "solves": self.solves,
            "beta_deg": self.beta,
            "fz_n": self.fz,
        }


def _lifted(fz: dict) -> list[str]:
    mean = sum(fz.values()) / 4.0
    return [w for w in WHEELS if fz[w] < LIFT_FRACTION * mean]


def _zero_crossing(samples: list[tuple[float, dict]], wheel: str, lo: float, hi: float) -> float:
    """The tilt [deg] in [lo, hi] where ``wheel``'s load, extrapolated linearly from the last two
    samples (tilt, loads) at or below ``lo``, reaches zero; ``lo`` with fewer than two samples."""
    pts = sorted((b, f[wheel]) for b, f in samples if b <= lo + NUDGE_DEG)
    if len(pts) < 2:
        return lo
    (b0, f0), (b1, f1) = pts[-2], pts[-1]
    if b1 - b0 <= 0 or f1 >= f0:
        return lo
    b = b1 + f1 * (b1 - b0) / (f0 - f1)
    return min(max(b, lo), hi)


def sweep(
    solve: Callable[[float], dict],
    heading: float,
    step: float,
    resolution: float,
    start: float = 0.0,
    stop: float = MAX_TILT_DEG,
) -> HeadingSweep:
    """The tilt-table sweep at ``heading`` [deg]: ``solve`` at 0, ``step``, ``2 step`` ... up to
    ``stop`` [deg] until it fails, then the limits refined to ``resolution`` [deg] (see the module
    doc).  Below ``start`` [deg] (angles a cheaper model has shown to be far from both limits) only
    every other step is solved: the loads there are for the plots."""
    res = HeadingSweep(heading=float(heading))
    ok: list[tuple[float, dict]] = []

    nudge = min(NUDGE_DEG, resolution / 4.0)

    def attempt(beta):
        res.solves += 1
        try:
            fz = solve(beta)
        except (TippingError, SlidingError) as exc:
            return exc
        except SimulationError as exc:
            # a solver that fails at one angle may be caught on a singular start there: a nudge
            # tells that from a real end of the stance
            res.solves += 1
            try:
                fz = solve(beta - nudge)
            except SimulationError:
                return exc  # no stance found, whatever the cause: past the limit
            beta -= nudge
        res.add(beta, fz)
        ok.append((beta, fz))
        return fz

    # coarse: every step from 0 (the plot's samples) to the first failure
    betas = [0.0]
    while betas[-1] + step < stop - 1e-9:
        betas.append(betas[-1] + step)
    betas.append(stop)
    fail_beta, fail_exc = None, None
    for beta in betas:
        if beta < start and beta != 0.0 and (beta / step) % 2 > 1e-9:
            continue  # below the hint: every other sample is enough
        out = attempt(beta)
        if isinstance(out, Exception):
            fail_beta, fail_exc = beta, out
            break
    if not ok:
        raise NoEquilibriumError(
            f"tilt table, heading {heading:g} deg: the vehicle does not stand on the level platform ({fail_exc})"
        )
    # first lift: between the last sample with four wheels on the ground and the next one
    four = [b for b, f in ok if not _lifted(f)]
    later = [(b, f) for b, f in ok if _lifted(f)]
    tipped = isinstance(fail_exc, TippingError)
    if later or tipped:
        lo = max(four) if four else 0.0
        hi = min([b for b, _ in later] + ([fail_beta] if tipped else []))
        for _ in range(MAX_BISECTIONS):
            if hi - lo <= resolution:
                break
            mid = 0.5 * (lo + hi)
            out = attempt(mid)
            if isinstance(out, TippingError) or (not isinstance(out, Exception) and _lifted(out)):
                hi = mid
            elif isinstance(out, Exception):  # slid, or no stance found, before a wheel lifted
                break
            else:
                lo = mid
        first = _lifted_first(ok, lo, hi)
        if first is not None:
            res.lift_wheel = first
            res.beta_lift = _zero_crossing(ok, first, lo, hi)
    # overturning: between the last equilibrium and the first failure
    if fail_beta is None:
        res.limit, res.beta_tip = "none", max(b for b, _ in ok)
        return res.ordered()
    lo = max(b for b, _ in ok if b < fail_beta)
    hi = fail_beta
    for _ in range(MAX_BISECTIONS):
        if hi - lo <= resolution:
            break
        mid = 0.5 * (lo + hi)
        out = attempt(mid)
        if isinstance(out, Exception):
            hi, fail_exc = mid, out
        else:
            lo = mid
    res.message = str(fail_exc)
    if isinstance(fail_exc, SlidingError):
        res.limit, res.beta_tip = "sliding", lo
    elif not isinstance(fail_exc, TippingError) and not _heading_over(ok, lo, hi + NEAR_TIP_DEG):
        res.limit, res.beta_tip = "unresolved", lo
    else:
        res.limit = "tipping"
        last = dict(_at(ok, lo))
        on = [w for w in WHEELS if w not in _lifted(last)]
        # the wheel about to lift is the least loaded one still on the ground
        w = min(on, key=last.__getitem__)
        res.beta_tip = _zero_crossing(ok, w, lo, hi)
        res.tip_wheels = tuple(sorted(set(_lifted(last)) | {w}, key=WHEELS.index))
    if res.limit == "tipping" and (res.beta_lift is None or res.beta_lift > res.beta_tip):
        res.beta_lift = res.beta_tip  # both uphill wheels at once (a longitudinal tilt)
    if res.beta_lift is not None and res.beta_lift > res.beta_tip:
        res.beta_lift, res.lift_wheel = None, None
    return res.ordered()


def _at(ok, beta: float) -> dict:
    """The loads of the sample nearest ``beta`` (a nudged solve sits a little below its angle)."""
    return min(ok, key=lambda bf: abs(bf[0] - beta))[1]


def _heading_over(ok, lo: float, limit: float) -> bool:
    """Whether the least loaded wheel still on the ground at ``lo`` extrapolates to zero load by
    ``limit`` [deg] (see :data:`NEAR_TIP_DEG`)."""
    last = dict(_at(ok, lo))
    on = [w for w in WHEELS if w not in _lifted(last)]
    w = min(on, key=last.__getitem__)
    return _zero_crossing(ok, w, lo, math.inf) <= limit


def _lifted_first(ok, lo: float, hi: float) -> str | None:
    """The wheel that lifts first between ``lo`` and ``hi``: lifted at the first sample above ``lo``,
    else the least loaded wheel at ``lo``."""
    above = sorted((b, f) for b, f in ok if b > lo)
    if above and _lifted(above[0][1]):
        return _lifted(above[0][1])[0]
    at = _at(ok, lo)
    return min(WHEELS, key=at.__getitem__)
