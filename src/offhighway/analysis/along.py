"""Linearisation of the real-time model along a maneuver run, step limits per method, sensitivities.

The reference run is the real-time model itself (RK4 at a small step): the
state at each chosen time comes from the real-time run object
(:class:`offhighway.realtime.RealtimeRun`) advanced from the start to that time --
the run leaves the inputs it applied last (rack, drive and brake torque,
post displacements) in its parameter array, so the linearisation sees
exactly the inputs of that instant, held (the driver is not part of ``x``).
"""

from __future__ import annotations

import math
import re
import tempfile
from copy import deepcopy
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InvalidValueError
from .jacobian import rt_jacobian
from .modes import Mode, mode_of, modes as compute_modes, suspect_mode
from ..realtime.integrators import RELAXATION_Z_MAX
from .stability import AMPLIFICATION, ALL_METHODS, map_stable_step, max_stable_step

REF_METHOD = "rk4"
REF_STEP = 1e-3


@dataclass
class Linearization:
    """The model linearised at time ``t`` of a run: ``x' ~ J (x - x*)`` with inputs held."""

    t: float
    x: np.ndarray
    p: np.ndarray
    J: np.ndarray
    eigenvalues: np.ndarray
    modes: list[Mode]
    lag_rates: np.ndarray
    speed: float = 0.0


class RunSampler:
    """States of a maneuver run on the real-time model at chosen times (reference: RK4, 1 ms),
    from the real-time run object (:class:`~offhighway.realtime.RealtimeRun`)."""

    def __init__(self, vehicle, maneuver, *, setup=None, method: str = REF_METHOD, step: float = REF_STEP):
        from ..realtime import RealtimeRun

        self.vehicle, self.maneuver = vehicle, maneuver
        self.run = RealtimeRun(vehicle, maneuver, method=method, step=step, setup=setup)
        self.setup = self.run.setup
        self.method, self.step = method, self.run.step_size
        self.n_steps = self.run.n_steps

    def state_at(self, t: float):
        """(t_k, x, p) at the step nearest ``t``: the state and the parameter array with that step's
        inputs (the run leaves the inputs it applied last in its parameter array)."""
        from ..errors import SimulationError

        k = int(min(max(round(t / self.step), 0), self.n_steps))
        run = self.run
        run.reset()
        try:
            run.advance(k, every=max(k, 1))
        except SimulationError as exc:
            raise SimulationError(
                f"stability analysis: the reference run ({self.method}, h = {self.step:g} s) stopped: {exc}"
            ) from exc
        return k * self.step, run.get_state(), run.p.copy()


def lag_rates(t, x, p) -> np.ndarray:
    """The tyre lag decay rates |Vx|/sigma (fl..rr longitudinal, then lateral) the semi-implicit step uses."""
    from ..realtime.model import evaluate
    from ..realtime.outputs import N_OUT

    aux = np.zeros(8)
    evaluate(float(t), np.asarray(x, dtype=float), np.array(p, dtype=float), np.zeros(N_OUT), False, aux)
    return aux


def linearize(t, x, p, jac_method: str = "central") -> Linearization:
    """Linearise the real-time model at ``(t, x, p)``."""
    J = rt_jacobian(t, x, p, jac_method)
    ms = compute_modes(J)
    return Linearization(
        float(t), np.asarray(x).copy(), np.array(p), J, np.linalg.eigvals(J), ms, lag_rates(t, x, p), float(x[6])
    )


def linearize_run(
    vehicle,
    maneuver,
    n: int = 5,
    *,
    times=None,
    setup=None,
    jac_method: str = "central",
    sampler: RunSampler | None = None,
) -> list[Linearization]:
    """Linearisations at ``n`` times evenly spread over the maneuver (or at ``times``)."""
    if times is None:
        if n < 1:
            raise InvalidValueError("<argument>", "linearizations", n, "must be >= 1")
        times = np.linspace(0.0, maneuver.duration, n + 1)[:-1] if n > 1 else [0.0]
        if n > 1:
            times = np.linspace(0.0, maneuver.duration * (1 - 1e-6), n)
    sampler = sampler or RunSampler(vehicle, maneuver, setup=setup)
    return [linearize(*sampler.state_at(float(t)), jac_method=jac_method) for t in times]


@dataclass
class MethodLimit:
    """The largest stable step of one method over a run: the minimum over the linearisations."""

    method: str
    h: float
    t: float | None
    mode: Mode | None
    per_time: list = field(default_factory=list)  # [(t, h, mode name)]

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "h_max_s": self.h if math.isfinite(self.h) else None,
            "time_s": self.t,
            "mode": None if self.mode is None else self.mode.to_dict(),
            "per_time": [
                {"t_s": t, "h_max_s": h if math.isfinite(h) else None, "mode": m} for t, h, m in self.per_time
            ],
        }


def step_limit(lin: Linearization, method: str):
    """(h_max, eigenvalue index) of ``method`` at one linearisation (ray test or one-step-map test)."""
    if method in AMPLIFICATION:
        sl = max_stable_step(lin.eigenvalues, method)
        rates = None if lin.lag_rates is None else np.asarray(lin.lag_rates, dtype=float)
        if rates is None or not math.isfinite(sl.h) or float(rates.max()) * sl.h <= 0.1 * RELAXATION_Z_MAX:
            return sl.h, sl.index
        # at that step the stepper scales a stiff tyre lag (relaxation_rate_factor): the map decides
        ml = map_stable_step(lin.J, method, lin.lag_rates)
        return ml.h, ml.index
    ml = map_stable_step(lin.J, method, lin.lag_rates)
    return ml.h, ml.index


def _mode_for(lin, idx):
    if idx is None:
        return None
    m = mode_of(lin.modes, idx)
    if m is None:  # the conjugate
        j = int(np.argmin(np.abs(lin.eigenvalues - np.conj(lin.eigenvalues[idx]))))
        m = mode_of(lin.modes, j)
    return m


def limits_along(lins: list[Linearization], methods=ALL_METHODS) -> dict[str, MethodLimit]:
    """For each method, the smallest largest-stable-step over the linearisations, its time and mode."""
    out = {}
    for method in methods:
        best = MethodLimit(method, math.inf, None, None)
        for lin in lins:
            h, idx = step_limit(lin, method)
            m = _mode_for(lin, idx)
            best.per_time.append((lin.t, h, None if m is None else m.name))
            if h < best.h:
                best.h, best.t, best.mode = h, lin.t, m
        out[method] = best
    return out


# ------------------------------------------------------------------ parameter sensitivities

#: vehicle-file parameters whose sensitivity is computed: name -> (kind, key...)
PARAMETERS = {
    "front tyre VERTICAL_STIFFNESS": ("tir", "front", "VERTICAL_STIFFNESS"),
    "rear tyre VERTICAL_STIFFNESS": ("tir", "rear", "VERTICAL_STIFFNESS"),
    "front tyre LSGKP (longitudinal relaxation scaling)": ("tir", "front", "LSGKP"),
    "front tyre LSGAL (lateral relaxation scaling)": ("tir", "front", "LSGAL"),
    "rear tyre LSGKP (longitudinal relaxation scaling)": ("tir", "rear", "LSGKP"),
    "rear tyre LSGAL (lateral relaxation scaling)": ("tir", "rear", "LSGAL"),
    "front_suspension.spring.rate": ("toml", "front_suspension", "spring", "rate"),
    "front_suspension.damper.coefficient": ("toml", "front_suspension", "damper", "coefficient"),
    "masses.m_wheel_f (unsprung)": ("toml", "masses", "m_wheel_f"),
    "masses.m_strut_f (unsprung)": ("toml", "masses", "m_strut_f"),
    "inertias.I_wheel_f (incl. spin)": ("toml", "inertias", "I_wheel_f"),
    "inertias.I_wheel_r (incl. spin)": ("toml", "inertias", "I_wheel_r"),
}


def _scale_tir(text: str, key: str, factor: float) -> str:
    pat = re.compile(rf"^(\s*{key}\s*=\s*)([-+0-9.eE]+)", re.MULTILINE)
    m = pat.search(text)
    if m is None:
        raise InvalidValueError("<tyre file>", key, None, "not found in the .tir file")
    return text[: m.start(2)] + repr(float(m.group(2)) * factor) + text[m.end(2) :]


def _scaled(obj, factor):
    if isinstance(obj, list):
        return [_scaled(o, factor) for o in obj]
    return float(obj) * factor


def modified_vehicle(vehicle, spec, factor: float, workdir: Path):
    """``vehicle`` with the parameter ``spec`` (see :data:`PARAMETERS`) multiplied by ``factor``."""
    from ..vehicle.loader import vehicle_from_dict

    data = deepcopy(dict(vehicle.raw))
    base = Path(vehicle.source).parent
    for axle in ("front", "rear"):  # the tyre files; the table's pressures stay
        data["tires"][axle] = str((base / data["tires"][axle]).resolve())
    if spec[0] == "tir":
        axle, key = spec[1], spec[2]
        src = Path(data["tires"][axle])
        dst = Path(workdir) / f"{axle}_{key}_{factor:.6f}.tir"
        dst.write_text(_scale_tir(src.read_text(encoding="utf-8"), key, factor), encoding="utf-8")
        data["tires"][axle] = str(dst)
    else:
        d = data
        for k in spec[1:-1]:
            d = d[k]
        d[spec[-1]] = _scaled(d[spec[-1]], factor)
    return vehicle_from_dict(data, source=f"{vehicle.source} ({'.'.join(spec[1:])} x {factor:g})", base_dir=base)


@dataclass
class Sensitivity:
    parameter: str
    d_lambda: complex  # d lambda / d ln(parameter)  [1/s per 100 %]
    d_h_rel: float  # d ln(h_max) / d ln(parameter)
    lam_minus: complex
    lam_plus: complex

    def to_dict(self):
        return {
            "parameter": self.parameter,
            "dlambda_dlnp_per_s": [self.d_lambda.real, self.d_lambda.imag],
            "dlnh_dlnp": self.d_h_rel,
        }


def _track(lin: Linearization, ref: Mode) -> complex:
    """The eigenvalue of ``lin`` that continues the reference mode (nearest eigenvalue weighted by shape MAC)."""
    best, score = None, math.inf
    for m in lin.modes:
        if abs(m.eigenvalue.imag) > 0 and m.eigenvalue.imag < 0:
            continue
        mac = abs(np.vdot(m.participation, ref.participation)) / (
            np.linalg.norm(m.participation) * np.linalg.norm(ref.participation) + 1e-300
        )
        d = abs(m.eigenvalue - ref.eigenvalue) / max(abs(ref.eigenvalue), 1e-12)
        s = d + (1.0 - mac)
        if s < score:
            best, score = m.eigenvalue, s
    return best


def sensitivities(
    vehicle, maneuver, t: float, ref_mode: Mode, method: str = "rk4", rel: float = 0.05, parameters=None, kc=None
) -> list[Sensitivity]:
    """How each parameter moves the critical eigenvalue at time ``t``: central difference over +-``rel``.

    Each variant is rebuilt from the modified vehicle file (a modified ``.tir`` copy for tyre
    parameters), run to ``t`` and re-linearised; the critical eigenvalue is followed by nearness
    and participation (MAC).  Sorted by |d ln h_max / d ln p| (for ``method``), largest first."""
    from .. import realtime

    params = PARAMETERS if parameters is None else {k: PARAMETERS[k] for k in parameters}
    out = []
    with tempfile.TemporaryDirectory(prefix="oh-sens-") as wd:
        for name, spec in params.items():
            lams, hs = [], []
            for f in (1.0 - rel, 1.0 + rel):
                veh = modified_vehicle(vehicle, spec, f, Path(wd))
                setup = realtime.prepare(veh, maneuver, kc=kc if spec[0] != "geometry" else None)
                lin = linearize(*RunSampler(veh, maneuver, setup=setup).state_at(t))
                lam = _track(lin, ref_mode)
                lams.append(lam)
                hs.append(_ray_h(lam, method))
            dl = (lams[1] - lams[0]) / (math.log(1 + rel) - math.log(1 - rel))
            dh = (
                (math.log(hs[1]) - math.log(hs[0])) / (math.log(1 + rel) - math.log(1 - rel))
                if all(h > 0 and math.isfinite(h) for h in hs)
                else math.nan
            )
            out.append(Sensitivity(name, complex(dl), dh, complex(lams[0]), complex(lams[1])))
    out.sort(key=lambda s: -(abs(s.d_h_rel) if math.isfinite(s.d_h_rel) else abs(s.d_lambda)))
    return out


def _ray_h(lam, method):
    m = method if method in AMPLIFICATION else "rk4"
    return max_stable_step([lam], m).h


@dataclass
class StabilityReport:
    maneuver: str
    method: str
    lins: list[Linearization]
    limits: dict[str, MethodLimit]
    sensitivities: list[Sensitivity] = field(default_factory=list)

    def to_dict(self) -> dict:
        lim = self.limits[self.method]
        return {
            "maneuver": self.maneuver,
            "method": self.method,
            "linearization_times_s": [l.t for l in self.lins],
            "h_max_s": {m: (v.h if math.isfinite(v.h) else None) for m, v in self.limits.items()},
            "limits": {m: v.to_dict() for m, v in self.limits.items()},
            "critical": {"time_s": lim.t, "mode": None if lim.mode is None else lim.mode.to_dict(top=8)},
            "sensitivities": [s.to_dict() for s in self.sensitivities],
            "neutral_or_unstable": [
                {"t_s": l.t, "modes": [m.to_dict(top=3) for m in l.modes if m.kind in ("neutral", "unstable")]}
                for l in self.lins
            ],
            "modes": [
                {"t_s": l.t, "speed_m_s": l.speed, "modes": [m.to_dict(top=3) for m in l.modes]} for l in self.lins
            ],
        }


def analyse(
    vehicle,
    maneuver,
    *,
    method: str = "rk4",
    n: int = 5,
    methods=ALL_METHODS,
    with_sensitivities: bool = True,
    parameters=None,
) -> StabilityReport:
    """Linearise ``maneuver`` at ``n`` times; largest stable step per method; sensitivities for ``method``."""
    if method not in ALL_METHODS:
        raise InvalidValueError("<argument>", "method", method, f"one of {list(ALL_METHODS)}")
    sampler = RunSampler(vehicle, maneuver)
    lins = linearize_run(vehicle, maneuver, n, sampler=sampler)
    lim = limits_along(lins, methods if method in methods else tuple(methods) + (method,))
    rep = StabilityReport(maneuver.name, method, lins, lim)
    crit = lim[method]
    if with_sensitivities and crit.mode is not None:
        rep.sensitivities = sensitivities(
            vehicle, maneuver, crit.t, crit.mode, method, parameters=parameters, kc=sampler.setup.kc
        )
    return rep


def explain_divergence(exc, lins: list[Linearization]) -> str:
    """The suspect mode of a :class:`~offhighway.realtime.StepDivergedError`: the constrained mode in which
    the state it names participates most, at the linearisation nearest the divergence time."""
    lin = min(lins, key=lambda l: abs(l.t - exc.time))
    m = suspect_mode(lin.modes, exc.state)
    if m is None:
        return f"state '{exc.state}' (no constrained mode found)"
    return (
        f"mode '{m.name}' (lambda = {m.eigenvalue.real:.4g}{m.eigenvalue.imag:+.4g}j, "
        f"{m.freq_hz:.2f} Hz, zeta {m.zeta:.3f}) -- the state '{exc.state}' participates most in it"
    )
