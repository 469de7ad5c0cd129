"""Comparison metrics of a candidate result (real-time model) against a reference (multibody model).

Both results are put on a **common time base** (their overlap, uniform step = the coarser of
the two output steps), then per channel, with ``e = rt - mb``.  A result sampled finer than the
common base is **low-pass filtered before it is resampled** (:func:`resample`: zero-phase
Butterworth, order :data:`AA_ORDER`, cut-off :data:`AA_FRACTION` of the common base's Nyquist
frequency), so that its content above that Nyquist frequency -- which the coarser result cannot
hold -- does not alias into the comparison band; a result at the common step is interpolated
linearly (at its own samples: unchanged).  Metrics:

* ``nrmse_pct``    = 100 * RMS(e) / (max(mb) - min(mb))
* ``peak_err_pct`` = 100 * |peak(rt) - peak(mb)| / |peak(mb)|, ``peak(x)`` = max |x|
  (the difference of the two peaks, relative to the reference's peak);
* ``max_abs_err``  = max |e|, in the channel's unit (``unit``), at ``t_max_err``;
* ``pass``         = ``nrmse_pct <= threshold`` (``gate="nrmse"``, default) or, with
  ``gate="nrmse+peak"``, also ``peak_err_pct <= threshold``.

**Channels the maneuver does not excite.**  Every time history is classed by its reference's
range (``excitation``):

* ``"noise"`` -- the range is below the noise floor of its unit (:data:`NOISE_FLOORS`, e.g. yaw on
  a straight bump run: a few micro-radians): an NRMSE would divide numerical noise by numerical
  noise.  ``pass`` is decided by ``max_abs_err <= floor`` (both models agree to within the floor);
* ``"level"`` -- a force or pressure (:data:`LEVEL_UNITS`) whose range is below
  :data:`LEVEL_FRACTION` of its mean level (a strut pressure wandering by 80 kPa about its
  4.4 MPa while the tractor rolls on flat ground): a static difference of 0.1 % of the level would
  be 5 % of such a range, so the NRMSE would measure the static state, not the response.  The error
  is split into its mean, the **offset** (``offset`` in the channel's unit, ``offset_pct`` of the
  level), judged against the level (``|offset| <= threshold % of |level|``), and the rest, judged
  against the range (``nrmse_dyn_pct`` = 100 * RMS(e - offset) / range ``<= threshold``);
* ``"dynamic"`` -- otherwise: ``pass`` as above.

``excited`` is ``excitation == "dynamic"``.  Every channel reports its ``offset`` (the mean error)
and ``level`` (the reference's mean).  The floors are listed in the report and can be changed
(``floors=``).

Scalar quantities (ISO 2631 weighted r.m.s. values) are compared by :func:`scalar_metrics`:
their ``nrmse_pct`` and ``peak_err_pct`` are both the relative error 100 * |rt - mb| / |mb|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidValueError

#: range of the reference below which a channel counts as not excited by the maneuver, per unit
NOISE_FLOORS: dict[str, float] = {
    "m": 1e-3,
    "rad": 1e-3,
    "m/s": 1e-3,
    "rad/s": 1e-3,
    "m/s^2": 2e-2,
    "N": 50.0,
    "N*m": 5.0,
    "-": 1e-3,
    "Pa": 1e4,
    "K": 0.1,
    "m^3": 1e-5,
}

GATES = ("nrmse", "nrmse+peak")
#: units whose mean is a physical static level (the load a tyre or strut carries, a gas pressure):
#: their excitation is also their range against that level
LEVEL_UNITS = ("N", "Pa")
#: a channel of :data:`LEVEL_UNITS` whose reference range is below this share of |its mean| is not
#: excited (a static difference of 0.5 % of the level would otherwise be 5 % of the range); the
#: standard maneuvers that move the struts reach 16-75 % of the level, a run on flat ground 2-3 %
LEVEL_FRACTION = 0.1


def rms(x) -> float:
    x = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


def nrmse_pct(candidate, reference) -> float:
    """100 * RMS(candidate - reference) / (max(reference) - min(reference)); inf for a constant
    reference with a non-zero error, 0 when both are identical."""
    c, r = np.asarray(candidate, dtype=float), np.asarray(reference, dtype=float)
    if c.shape != r.shape or c.size == 0:
        raise InvalidValueError("<argument>", "signals", (c.shape, r.shape), "need two equal-length, non-empty arrays")
    e = rms(c - r)
    span = float(r.max() - r.min())
    if span > 0:
        return 100.0 * e / span
    return 0.0 if e == 0 else math.inf


def peak(x) -> float:
    """max |x|."""
    return float(np.max(np.abs(np.asarray(x, dtype=float))))


def peak_err_pct(candidate, reference) -> float:
    """100 * |peak(candidate) - peak(reference)| / peak(reference), peak = max |x|."""
    pc, pr = peak(candidate), peak(reference)
    if pr > 0:
        return 100.0 * abs(pc - pr) / pr
    return 0.0 if pc == 0 else math.inf


def common_time_base(t_a, t_b, dt: float | None = None) -> np.ndarray:
    """Uniform time base over the overlap of ``t_a`` and ``t_b`` with step ``dt`` (default: the
    coarser of the two median steps)."""
    t_a, t_b = np.asarray(t_a, dtype=float), np.asarray(t_b, dtype=float)
    if t_a.size < 2 or t_b.size < 2:
        raise InvalidValueError("<argument>", "time base", (t_a.size, t_b.size), "each result needs >= 2 samples")
    lo, hi = max(t_a[0], t_b[0]), min(t_a[-1], t_b[-1])
    if not hi > lo:
        raise InvalidValueError("<argument>", "time base", (lo, hi), "the two results do not overlap in time")
    if dt is None:
        dt = max(float(np.median(np.diff(t_a))), float(np.median(np.diff(t_b))))
    n = int(math.floor((hi - lo) / dt + 1e-9)) + 1
    return lo + dt * np.arange(n)


#: anti-aliasing filter of :func:`resample`: Butterworth order (applied forward and backward, so the
#: magnitude is squared and the phase zero) and cut-off as a fraction of the target's Nyquist frequency
AA_ORDER = 6
AA_FRACTION = 0.8


def resample(t_src, y_src, t) -> np.ndarray:
    """``y_src`` (sampled at ``t_src``) at the uniform times ``t``.

    Where the source is sampled finer than ``t`` (median step below 0.99 of ``t``'s), it is first
    low-pass filtered at ``AA_FRACTION`` of ``t``'s Nyquist frequency (zero-phase Butterworth of
    order :data:`AA_ORDER`, :func:`scipy.signal.sosfiltfilt`, applied to the signal less its chord
    between the end points, so a level or a ramp passes unchanged): the anti-aliasing of any
    decimation.  Then linear
    interpolation.  A source too short for the filter is interpolated as it is."""
    t_src = np.asarray(t_src, dtype=float)
    y = np.asarray(y_src, dtype=float)
    t = np.asarray(t, dtype=float)
    if t.size >= 2 and t_src.size >= 2:
        dt_src = float(np.median(np.diff(t_src)))
        dt = float(np.median(np.diff(t)))
        if dt_src > 0 and dt_src < 0.99 * dt:
            from scipy.signal import butter, sosfiltfilt

            sos = butter(AA_ORDER, AA_FRACTION * (0.5 / dt), fs=1.0 / dt_src, output="sos")
            if y.size > 3 * (2 * sos.shape[0] + 1):
                # the chord through the end points is taken out and put back: a level or a ramp
                # passes exactly, and the ends start the filter from zero
                chord = y[0] + (y[-1] - y[0]) * (t_src - t_src[0]) / (t_src[-1] - t_src[0])
                y = sosfiltfilt(sos, y - chord) + chord
    return np.interp(t, t_src, y)


def align(candidate, reference, channels, dt: float | None = None):
    """(t, {name: (rt, mb)}) of ``channels`` on the common time base of two :class:`Result`
    (each resampled by :func:`resample`: the finer one anti-aliased)."""
    t = common_time_base(candidate.t, reference.t, dt)
    out = {}
    for name in channels:
        out[name] = (resample(candidate.t, candidate[name], t), resample(reference.t, reference[name], t))
    return t, out


@dataclass
class ChannelMetrics:
    name: str
    unit: str
    nrmse_pct: float
    peak_err_pct: float
    max_abs_err: float
    t_max_err: float | None
    passed: bool
    excited: bool = True
    ref_range: float | None = None
    floor: float | None = None
    kind: str = "time-history"
    values: dict = field(default_factory=dict)  # scalars: {"rt": .., "mb": ..}
    cause: str | None = None
    excitation: str = "dynamic"  # "dynamic" | "level" | "noise" (module doc)
    offset: float | None = None  # mean(rt - mb), the channel's unit
    level: float | None = None  # mean(mb), the channel's unit
    nrmse_dyn_pct: float | None = None  # 100 RMS(e - offset) / range

    @property
    def offset_pct(self) -> float | None:
        """100 |offset| / |level| (None without a level)."""
        if self.offset is None or not self.level:
            return None
        return 100.0 * abs(self.offset) / abs(self.level)

    def to_dict(self) -> dict:
        def num(v):
            return None if v is None or not math.isfinite(v) else float(v)

        d = {
            "nrmse_pct": num(self.nrmse_pct),
            "peak_err_pct": num(self.peak_err_pct),
            "max_abs_err": num(self.max_abs_err),
            "unit": self.unit,
            "pass": bool(self.passed),
            "kind": self.kind,
        }
        if self.kind == "time-history":
            d.update(
                {
                    "t_max_err_s": num(self.t_max_err),
                    "excited": bool(self.excited),
                    "excitation": self.excitation,
                    "ref_range": num(self.ref_range),
                    "offset": num(self.offset),
                    "level": num(self.level),
                    "offset_pct": num(self.offset_pct),
                    "nrmse_dyn_pct": num(self.nrmse_dyn_pct),
                }
            )
        else:
            d.update({k: num(v) for k, v in self.values.items()})
            d["excited"] = bool(self.excited)
        if self.cause:
            d["likely_cause"] = self.cause
        return d


def channel_metrics(
    t, rt, mb, name: str = "", unit: str = "", threshold: float = 5.0, gate: str = "nrmse", floors: dict | None = None
) -> ChannelMetrics:
    """The metrics of one channel already on a common time base ``t``."""
    if gate not in GATES:
        raise InvalidValueError("<argument>", "gate", gate, f"one of {GATES}")
    rt, mb = np.asarray(rt, dtype=float), np.asarray(mb, dtype=float)
    e = rt - mb
    n = nrmse_pct(rt, mb)
    p = peak_err_pct(rt, mb)
    k = int(np.argmax(np.abs(e)))
    mae = float(abs(e[k]))
    span = float(mb.max() - mb.min())
    offset, level = float(np.mean(e)), float(np.mean(mb))
    dyn = nrmse_pct(rt - offset, mb)
    floor = (floors if floors is not None else NOISE_FLOORS).get(unit)
    if floor is not None and span < floor:
        excitation = "noise"
    elif unit in LEVEL_UNITS and span < LEVEL_FRACTION * abs(level):
        excitation = "level"
    else:
        excitation = "dynamic"
    peak_ok = gate == "nrmse" or p <= threshold
    if not (np.all(np.isfinite(rt)) and np.all(np.isfinite(mb))):
        ok = False
    elif excitation == "dynamic":
        ok = n <= threshold and peak_ok
    elif excitation == "level":
        ok = abs(offset) <= 0.01 * threshold * abs(level) and dyn <= threshold and peak_ok
    else:
        ok = mae <= floor
    return ChannelMetrics(
        name,
        unit,
        n,
        p,
        mae,
        float(np.asarray(t)[k]),
        bool(ok),
        excitation == "dynamic",
        span,
        floor,
        excitation=excitation,
        offset=offset,
        level=level,
        nrmse_dyn_pct=dyn,
    )


def scalar_metrics(
    rt: float, mb: float, name: str = "", unit: str = "", threshold: float = 5.0, floors: dict | None = None
) -> ChannelMetrics:
    """Relative error of a derived scalar (e.g. an ISO 2631 weighted r.m.s. value).  A reference value
    below the unit's noise floor counts as not excited: it passes when |rt - mb| <= the floor."""
    rt, mb = float(rt), float(mb)
    err = abs(rt - mb)
    rel = 100.0 * err / abs(mb) if mb != 0 else (0.0 if err == 0 else math.inf)
    floor = (floors if floors is not None else NOISE_FLOORS).get(unit)
    excited = floor is None or abs(mb) >= floor
    if not (math.isfinite(rt) and math.isfinite(mb)):
        ok = False
    elif excited:
        ok = rel <= threshold
    else:
        ok = err <= floor
    return ChannelMetrics(
        name, unit, rel, rel, err, None, bool(ok), excited, abs(mb), floor, kind="scalar", values={"rt": rt, "mb": mb}
    )


# ----------------------------------------------------------------------------- likely causes


def diagnose(t, rt, mb, events=None, *, share: float = 0.6) -> str | None:
    """A likely cause of a large error, only where the error's shape shows it; else None.

    * **constant offset** -- the mean of the error carries >= ``share`` of its mean square
      (``mean(e)^2 / mean(e^2)``) and it is not a drift (below): a static difference (lumping of
      masses, equilibrium, ride height);
    * **time lag** -- shifting RT by a lag tau (|tau| <= 0.2 s, from the cross-correlation) removes
      >= ``share`` of the mean square: phase (tyre relaxation, driver sampling, integration step);
    * **concentrated at events** -- ``events`` (boolean mask over ``t``, e.g. a tyre of the
      reference off the ground, or the instants of a bump impact) covers < 25 % of the time but
      >= ``share`` of the squared error: the contact model (lift-off / re-contact / impact);
    * **drift** -- a straight line in time fits the error (carries >= ``share`` of its mean square and
      > 15 points more than the constant alone): an integrated (neutral) state drifting, e.g. heading.
    """
    t, rt, mb = (np.asarray(a, dtype=float) for a in (t, rt, mb))
    e = rt - mb
    ms = float(np.mean(e * e))
    if not ms > 0 or t.size < 8:
        return None
    causes = []
    m = float(np.mean(e))
    const = m * m / ms
    A = np.column_stack([np.ones_like(t), t - t[0]])
    coef, *_ = np.linalg.lstsq(A, e, rcond=None)
    resid = e - A @ coef
    line = 1 - float(np.mean(resid * resid)) / ms
    if line >= share and line - const > 0.15:
        causes.append(
            f"drift: a linear trend of {coef[1]:.3g} per s carries {100 * line:.0f} % of the "
            "mean-square error (an integrated state drifting: heading, position)"
        )
    elif const >= share:
        causes.append(
            f"constant offset: the mean error {m:.4g} carries {100 * const:.0f} % of the "
            "mean-square error (static lumping / equilibrium / ride height)"
        )
    dt = float(np.median(np.diff(t)))
    kmax = int(min(0.2 / dt, t.size // 4))
    if kmax >= 1:
        best_k, best = 0, ms
        for kk in range(-kmax, kmax + 1):
            if kk == 0:
                continue
            d = rt[kk:] - mb[:-kk] if kk > 0 else rt[:kk] - mb[-kk:]
            v = float(np.mean(d * d))
            if v < best:
                best_k, best = kk, v
        if best_k and 1 - best / ms >= share:
            causes.append(
                f"time lag: RT {'lags' if best_k > 0 else 'leads'} by {abs(best_k) * dt * 1e3:.0f} ms; "
                f"shifting removes {100 * (1 - best / ms):.0f} % of the mean-square error "
                "(phase: tyre relaxation, driver sampling, integration step)"
            )
    if events is not None:
        ev = np.asarray(events, dtype=bool)
        if ev.shape == e.shape and 0 < ev.mean() < 0.25:
            frac = float(np.sum(e[ev] ** 2) / np.sum(e * e))
            if frac >= share:
                causes.append(
                    f"concentrated at contact events: {100 * frac:.0f} % of the squared error in "
                    f"{100 * ev.mean():.0f} % of the time (tyre lift-off / impact -> contact model)"
                )
    return "; ".join(causes) or None


def contact_events(t, reference, window: float = 0.1, fraction: float = 0.05) -> np.ndarray | None:
    """Mask over ``t`` of the instants (+- ``window`` s) where a tyre of ``reference`` carries less than
    ``fraction`` of its initial load (lift-off and re-contact), or where a tyre load changes fastest
    (top 2 % of |dFz/dt|, the impacts).  None when no tyre load channel is present."""
    names = [f"tire_{w}.fz" for w in ("fl", "fr", "rl", "rr") if f"tire_{w}.fz" in reference]
    if not names:
        return None
    t = np.asarray(t, dtype=float)
    core = np.zeros(t.shape, dtype=bool)
    for n in names:
        fz = np.interp(t, reference.t, reference[n])
        f0 = abs(fz[0]) if fz[0] != 0 else max(abs(fz).max(), 1.0)
        core |= fz < fraction * f0
        rate = np.abs(np.gradient(fz, t))
        if rate.max() > 0:
            thr = np.quantile(rate, 0.98)
            if thr > 0:
                core |= rate >= max(thr, 5 * np.median(rate) + 1e-12)
    if not core.any():
        return core
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(window / dt)))
    kernel = np.ones(2 * k + 1)
    return np.convolve(core.astype(float), kernel, mode="same") > 0
