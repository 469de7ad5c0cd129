"""A strut test rig, like a damper dyno: the hydro-pneumatic strut alone.

* :func:`sine_test` -- displacement-driven sine ``x = A sin(2 pi f t)`` about the design
  position at each frequency; after the start-up cycles, the first harmonic of the force gives
  the dynamic stiffness ``|K*|`` [N/m], the loss angle [rad] and the equivalent viscous damping
  ``Im K* / omega`` [N s/m]; the last cycle's force-displacement and force-velocity loops, the
  peak pressures and gas temperatures come with it;
* :func:`load_step_test` -- a mass on the strut (vertical, motion ratio 1, gravity), the mass
  stepped while standing: the ride-height controller (sampled every 10 ms, as the driver is)
  restores the design height; reports when.

The strut's states are integrated with classical RK4 at a step well below the thermal and
mechanical time scales (the kernels are compiled; a frequency sweep takes milliseconds).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._numba import njit
from ..errors import InvalidValueError
from .hydropneumatic import N_OUT, N_STATES, HydroStrut, levelling_params, levelling_step, strut_eval

#: the levelling controller's sample period [s] (the driver's, both models)
CONTROL_PERIOD = 0.01


@njit(cache=True)
def rk4_states(
    sp: NDArray[np.float64],
    xm: float,
    vm: float,
    x1: float,
    v1: float,
    q_level: float,
    h: float,
    state: NDArray[np.float64],
    k1: NDArray[np.float64],
    k2: NDArray[np.float64],
    k3: NDArray[np.float64],
    k4: NDArray[np.float64],
    xs: NDArray[np.float64],
    out: NDArray[np.float64],
) -> None:
    """Advance the strut's states ``state`` (in place) by one classical Runge-Kutta step of ``h``
    [s] with the levelling flow ``q_level`` [m^3/s] held: ``k1`` is their derivative at the step's
    start (from the :func:`strut_eval` there), ``(xm, vm)`` the compression [m] and its rate [m/s]
    at the step's middle, ``(x1, v1)`` at its end; ``k2..k4``, ``xs``, ``out``: work arrays."""
    for j in range(N_STATES):
        xs[j] = state[j] + 0.5 * h * k1[j]
    strut_eval(sp, xm, vm, xs, q_level, k2, out)
    for j in range(N_STATES):
        xs[j] = state[j] + 0.5 * h * k2[j]
    strut_eval(sp, xm, vm, xs, q_level, k3, out)
    for j in range(N_STATES):
        xs[j] = state[j] + h * k3[j]
    strut_eval(sp, x1, v1, xs, q_level, k4, out)
    for j in range(N_STATES):
        state[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])


@njit(cache=True)
def rk4_work() -> tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
]:
    """Zeroed work arrays of :func:`rk4_states`: ``(k1, k2, k3, k4, xs, out)``."""
    return (
        np.zeros(N_STATES),
        np.zeros(N_STATES),
        np.zeros(N_STATES),
        np.zeros(N_STATES),
        np.zeros(N_STATES),
        np.zeros(N_OUT),
    )


@njit(cache=True)
def _sine_run(
    sp: NDArray[np.float64],
    amp: float,
    omega: float,
    h: float,
    n: int,
    state: NDArray[np.float64],
    F: NDArray[np.float64],
    X: NDArray[np.float64],
    V: NDArray[np.float64],
    PC: NDArray[np.float64],
    PA: NDArray[np.float64],
    TP: NDArray[np.float64],
    TA: NDArray[np.float64],
) -> None:
    """RK4 over ``n`` steps of ``h`` of the strut driven by x = amp sin(omega t); records force,
    displacement, velocity, cylinder and annulus pressure, both gas temperatures per step."""
    k1, k2, k3, k4, xs, out = rk4_work()
    for i in range(n):
        t = i * h
        x, v = amp * math.sin(omega * t), amp * omega * math.cos(omega * t)
        F[i] = strut_eval(sp, x, v, state, 0.0, k1, out)
        X[i], V[i], PC[i], PA[i], TP[i], TA[i] = x, v, out[0], out[3], state[0], state[1]
        th, t1 = t + 0.5 * h, t + h
        rk4_states(
            sp,
            amp * math.sin(omega * th),
            amp * omega * math.cos(omega * th),
            amp * math.sin(omega * t1),
            amp * omega * math.cos(omega * t1),
            0.0,
            h,
            state,
            k1,
            k2,
            k3,
            k4,
            xs,
            out,
        )


@dataclass
class SineResult:
    """One frequency of :func:`sine_test` (SI)."""

    frequency: float
    amplitude: float
    dynamic_stiffness: float
    loss_angle: float
    equivalent_damping: float
    peak_cylinder_pressure: float
    peak_annulus_pressure: float
    gas_temperature_range: tuple[float, float]
    loop_x: NDArray[np.float64]
    loop_v: NDArray[np.float64]
    loop_force: NDArray[np.float64]

    def to_dict(self) -> dict[str, Any]:
        return {
            "frequency_hz": self.frequency,
            "amplitude_m": self.amplitude,
            "dynamic_stiffness_n_per_m": self.dynamic_stiffness,
            "loss_angle_rad": self.loss_angle,
            "equivalent_damping_ns_per_m": self.equivalent_damping,
            "peak_cylinder_pressure_pa": self.peak_cylinder_pressure,
            "peak_annulus_pressure_pa": self.peak_annulus_pressure,
            "gas_temperature_range_k": list(self.gas_temperature_range),
        }


def sine_test(
    strut: HydroStrut, amplitude: float, frequencies: ArrayLike, *, cycles: int = 8, steps_per_cycle: int = 400
) -> list[SineResult]:
    """The strut driven by ``x = amplitude sin(2 pi f t)`` [m] about its design position at each
    frequency [Hz]; at least ``cycles - 2`` cycles and five thermal time constants (at most 400
    cycles) settle the gas
    temperature's cycle, the last two cycles are analysed (less their linear trend) -- see the
    module docstring."""
    if not (amplitude > 0 and math.isfinite(amplitude)):
        raise InvalidValueError("<argument>", "stroke-amplitude", amplitude, "a positive amplitude [m]")
    if amplitude >= min(strut.bump_stroke, strut.rebound_stroke):
        raise InvalidValueError(
            "<argument>",
            "stroke-amplitude",
            amplitude,
            f"must stay inside the strut's stroke (bump {strut.bump_stroke} m, rebound {strut.rebound_stroke} m)",
        )
    freqs = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if freqs.size == 0 or not np.all(np.isfinite(freqs) & (freqs > 0)):
        raise InvalidValueError("<argument>", "frequencies", frequencies, "positive frequencies [Hz]")
    sp = strut.packed()
    out: list[SineResult] = []
    for f in freqs:
        omega = 2.0 * math.pi * f
        period = 1.0 / f
        # the step resolves both the cycle and the thermal time constant
        h = min(period / steps_per_cycle, strut.thermal_time_constant / 50.0)
        per_cycle = int(math.ceil(period / h))
        h = period / per_cycle
        # five thermal time constants, at most 400 cycles (beyond, the trend fit absorbs the drift)
        settle = max(cycles - 2, min(int(math.ceil(5.0 * strut.thermal_time_constant * f)), 400))
        n = per_cycle * (settle + 2)
        arrays = [np.zeros(n) for _ in range(7)]
        _sine_run(sp, amplitude, omega, h, n, strut.initial_state(), *arrays)
        F, X, V, PC, PA, TP, TA = arrays
        last = slice(n - 2 * per_cycle, n)
        t = np.arange(n)[last] * h
        # first harmonic over two whole cycles by least squares together with a linear trend
        # (what is left of the gas temperature's settling): F ~ a + b t + Fs sin(wt) + Fc cos(wt);
        # with x = A sin(wt) = Re(-i A e^{iwt}), K* = F1 / (-i A) = (Fs + i Fc) / A
        tt = t - t[0]
        basis = np.column_stack([np.ones_like(tt), tt, np.sin(omega * t), np.cos(omega * t)])
        coef = np.linalg.lstsq(basis, F[last], rcond=None)[0]
        F1 = coef[3] - 1j * coef[2]  # complex amplitude of F = Re(F1 e^{iwt})
        K = F1 / (-1j * amplitude)
        one = slice(n - per_cycle, n)
        out.append(
            SineResult(
                float(f),
                float(amplitude),
                float(abs(K)),
                float(np.angle(K)),
                float(K.imag / omega),
                float(PC[last].max()),
                float(PA[last].max()),
                (
                    float(min(TP[last].min(), TA[last].min() if strut.double_acting else np.inf)),
                    float(max(TP[last].max(), TA[last].max() if strut.double_acting else -np.inf)),
                ),
                X[one].copy(),
                V[one].copy(),
                F[one].copy(),
            )
        )
    return out


@njit(cache=True)
def _load_step_run(
    sp: NDArray[np.float64],
    lv: NDArray[np.float64],
    mass_of_t: NDArray[np.float64],
    g: float,
    h: float,
    n: int,
    ctrl_every: int,
    z: NDArray[np.float64],
    state: NDArray[np.float64],
    mem: NDArray[np.float64],
    X: NDArray[np.float64],
    QL: NDArray[np.float64],
    MODE: NDArray[np.float64],
) -> None:
    """A mass (``mass_of_t[i]`` at step i) on the vertical strut: compression x = z[0], rate z[1];
    RK4 at ``h``, the levelling controller sampled every ``ctrl_every`` steps."""
    k = np.zeros((4, 2 + N_STATES))
    ys = np.zeros(2 + N_STATES)
    y = np.zeros(2 + N_STATES)
    y[0], y[1] = z[0], z[1]
    for j in range(N_STATES):
        y[2 + j] = state[j]
    out = np.zeros(N_OUT)
    ds = np.zeros(N_STATES)
    q = 0.0
    for i in range(n):
        m = mass_of_t[i]
        if i % ctrl_every == 0:
            q = levelling_step(lv, mem, y[0], ctrl_every * h)
        X[i], QL[i], MODE[i] = y[0], q, mem[0]
        for st in range(4):
            if st == 0:
                for j in range(2 + N_STATES):
                    ys[j] = y[j]
            else:
                a = 0.5 * h if st < 3 else h
                for j in range(2 + N_STATES):
                    ys[j] = y[j] + a * k[st - 1, j]
            F = strut_eval(sp, ys[0], ys[1], ys[2:], q, ds, out)
            k[st, 0] = ys[1]
            k[st, 1] = g - F / m  # compression is down: gravity compresses, F pushes up
            for j in range(N_STATES):
                k[st, 2 + j] = ds[j]
        for j in range(2 + N_STATES):
            y[j] += h / 6.0 * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
    z[0], z[1] = y[0], y[1]
    for j in range(N_STATES):
        state[j] = y[2 + j]


def recovery_times(t: ArrayLike, x: ArrayLike, step_times: Sequence[float], band: float) -> list[float | None]:
    """Per load change at ``step_times`` [s]: how long [s] after it the compression ``x`` [m] (at
    times ``t``) is back inside the dead band ``band`` [m] and stays there until the next change
    (0.0: never left it; None: still outside when the next change comes or the record ends)."""
    ta, xa = np.asarray(t, dtype=float), np.asarray(x, dtype=float)
    step = float(ta[1] - ta[0]) if ta.size > 1 else 0.0
    out: list[float | None] = []
    for k, ts in enumerate(step_times):
        end = step_times[k + 1] if k + 1 < len(step_times) else ta[-1] + step
        window = np.flatnonzero((ta >= ts) & (ta < end))
        outside = window[np.abs(xa[window]) > band]
        if outside.size == 0:
            out.append(0.0)
        elif outside[-1] == window[-1]:
            out.append(None)  # still outside the band when the window ends
        else:
            out.append(float(ta[outside[-1] + 1] - ts))
    return out


@dataclass
class LoadStepResult:
    """:func:`load_step_test`: time [s], compression [m], levelling flow [m^3/s], valve mode, and
    per step, the time after it at which the height is back inside the dead band and stays (None:
    never)."""

    t: NDArray[np.floating[Any]]
    compression: NDArray[np.float64]
    levelling_flow: NDArray[np.float64]
    mode: NDArray[np.float64]
    recovery_times: list[float | None]


def load_step_test(
    strut: HydroStrut,
    *,
    g: float = 9.81,
    steps: Sequence[tuple[float, float]] = ((2.0, 0.3), (40.0, -0.3)),
    duration: float = 80.0,
    step: float = 1e-3,
) -> LoadStepResult:
    """A mass ``static_force / g`` standing on the strut, changed by the fractions ``steps`` =
    ((time [s], fraction of the mass), ...) -- a ballast or implement added and removed; the
    levelling restores the design height (see the module docstring)."""
    m0 = strut.static_force / g
    n = int(round(duration / step))
    t = np.arange(n) * step
    mass = np.full(n, m0)
    for ts, frac in steps:
        mass[t >= ts] += frac * m0
    if np.any(mass <= 0):
        raise InvalidValueError("<argument>", "steps", steps, "the mass on the strut must stay positive")
    X, QL, MODE = np.zeros(n), np.zeros(n), np.zeros(n)
    ctrl_every = max(1, int(round(CONTROL_PERIOD / step)))
    _load_step_run(
        strut.packed(),
        levelling_params(strut),
        mass,
        g,
        step,
        n,
        ctrl_every,
        np.zeros(2),
        strut.initial_state(),
        np.zeros(2),
        X,
        QL,
        MODE,
    )
    rec = recovery_times(t, X, [ts for ts, _frac in steps], strut.levelling_dead_band)
    return LoadStepResult(t, X, QL, MODE, rec)
