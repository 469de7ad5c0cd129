"""Training data for a strut surrogate: the physics strut's inputs and outputs, sampled.

A data set holds rows of the ``state-mlp`` inputs ``U`` (compression [m, bump +], rate [m/s],
gas temperatures piston / annulus side [K], oil added [m^3], levelling flow into the cylinder
[m^3/s]) and outputs ``Y`` (hydraulic push-apart force without the seal friction and the end
stops, which stay closed-form [N], piston-side
cylinder pressure [Pa], both gas temperatures' rates [K/s]), each row tagged with its
**segment** (one contiguous record at the fixed sample step ``dt``, for the lagged
formulations) and the segment's **source**:

* ``rig:*`` -- the strut test rig (:mod:`offhighway.suspension.strut_rig`'s physics, RK4 at
  1 ms, recorded every :data:`SAMPLE_STEP`): logarithmic sine sweeps 0.2-15 Hz at several
  amplitudes, the rate capped at 0.25 m/s (the maneuvers' rates, densely) or at 1.0 m/s (what a
  bump or a rough track can give; :data:`SWEEPS`), random road-like displacement (band-limited
  noise, :data:`RANDOM`; rates to ~1 m/s), each about a levelled state for a static load of
  0.6-1.6 times the design load, load steps with the levelling flow (a compression step and its
  recovery), the levelling flow switching at random between drain, off and
  fill (the oil kept within the levelled range of those loads);
* ``maneuver:NAME`` -- the strut's histories on the real-time model of the vehicle (both
  sides): compression, rate, states and levelling flow from the result, the outputs re-evaluated
  by the physics kernel at those inputs;
* ``measured:FILE`` -- a measured strut record (CSV with a ``name [unit]`` header, or MDF4
  channels: ``t [s]``, ``compression [m]``, ``rate [m/s]``, ``force [N]``, optionally ``pressure [Pa]``).  A
  measurement has no gas temperatures: the states are reconstructed by the physics strut's
  state equations along the measured motion and the measured force (less the end stop and the
  table's seal friction) and
  pressure replace the physics' targets.

The file (:func:`save_dataset`) is a plain ``.npz``: ``U``, ``Y``, ``segment`` (int), ``split``
(0 train, 1 held out), a JSON ``header`` (input / output names, units, sources, the sample step,
the vehicle, the held-out maneuvers).
"""

from __future__ import annotations

import io
import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._numba import njit
from ..errors import FileFormatError, InvalidValueError
from ..suspension.hydropneumatic import N_OUT, N_STATES, HydroStrut, end_stop_force, friction_force, strut_eval
from ..suspension.strut_rig import rk4_states, rk4_work
from ..suspension.surrogate_kernel import STATE_MLP_INPUTS

#: largest data file read, and largest array it may declare [bytes]
MAX_DATA_BYTES = 1024**3
#: the outputs of a data set (the physics' own: the temperature rates whole)
DATA_OUTPUTS = ("force_hydraulic", "p_cyl", "dT_gp", "dT_ga")
INPUT_UNITS = ("m", "m/s", "K", "K", "m^3", "m^3/s")
OUTPUT_UNITS = ("N", "Pa", "K/s", "K/s")
#: the recorded sample step [s] (the real-time model's output step)
SAMPLE_STEP = 0.01
#: the rig's integration step [s]
RIG_STEP = 1e-3
#: maneuvers of the real-time model in the training set, and those held out for the checks
TRAIN_MANEUVERS = ("iso5008-smooth", "comfort-bench", "load-step", "moose", "step-steer")
HELD_OUT_MANEUVERS = ("bump", "iso5008-rough", "dlc", "sine-steer", "ramp-steer")
#: measured record columns: name -> unit
MEASURED_COLUMNS = {"compression": "m", "rate": "m/s", "force": "N"}
MEASURED_OPTIONAL = {"pressure": "Pa"}
#: the rig's sine sweeps per static load: (amplitude [m], rate cap [m/s]).  With the random
#: segments below, seven segments per load: not a multiple of the held-out period (every fourth
#: segment), so each kind is trained on at some loads and held out at others
SWEEPS = ((0.005, 0.25), (0.015, 0.25), (0.035, 0.25), (0.035, 1.0))
#: the rig's random displacement per static load: (r.m.s. [m], band [Hz] low, high); the last
#: reaches ~1.0 m/s (rate r.m.s. ~0.27 m/s)
RANDOM = ((0.004, 0.3, 12.0), (0.012, 0.3, 12.0), (0.012, 0.5, 20.0))
FORMAT = "offhighway-strut-data"


@dataclass
class Dataset:
    """Rows of (inputs ``U``, outputs ``Y``) with their segment, split and the segments' sources."""

    U: NDArray[np.float64]
    Y: NDArray[np.float64]
    segment: NDArray[np.int_]
    split: NDArray[np.int_]
    sources: list[str] = field(default_factory=list)  # per segment
    header: dict[str, Any] = field(default_factory=dict)

    def select(self, mask: NDArray[np.bool_]) -> "Dataset":
        return Dataset(self.U[mask], self.Y[mask], self.segment[mask], self.split[mask], self.sources, self.header)

    def of_source(self, prefix: str) -> NDArray[np.bool_]:
        """Row mask of the segments whose source starts with ``prefix``."""
        seg = np.array([s.startswith(prefix) for s in self.sources], dtype=bool)
        return seg[self.segment] if len(seg) else np.zeros(0, bool)


# ---------------------------------------------------------------------- the rig, recorded
@njit(cache=True)
def _drive(
    sp: NDArray[np.float64],
    X: NDArray[np.float64],
    V: NDArray[np.float64],
    Q: NDArray[np.float64],
    h: float,
    every: int,
    state: NDArray[np.float64],
    U: NDArray[np.float64],
    Y: NDArray[np.float64],
) -> int:
    """The physics strut driven along compression ``X`` [m], rate ``V`` [m/s] and levelling flow
    ``Q`` [m^3/s] (per step of ``h``; RK4 for the states, the motion linear over a step); every
    ``every`` steps a row of inputs ``U`` and outputs ``Y`` (see the module docstring)."""
    k1, k2, k3, k4, xs, out = rk4_work()
    r = 0
    for i in range(X.shape[0] - 1):
        F = strut_eval(sp, X[i], V[i], state, Q[i], k1, out)
        if i % every == 0 and r < U.shape[0]:
            U[r, 0], U[r, 1], U[r, 2], U[r, 3], U[r, 4], U[r, 5] = X[i], V[i], state[0], state[1], state[2], Q[i]
            Y[r, 0], Y[r, 1], Y[r, 2], Y[r, 3] = F - out[9] - out[6], out[0], k1[0], k1[1]
            r += 1
        rk4_states(
            sp,
            0.5 * (X[i] + X[i + 1]),
            0.5 * (V[i] + V[i + 1]),
            X[i + 1],
            V[i + 1],
            Q[i],
            h,
            state,
            k1,
            k2,
            k3,
            k4,
            xs,
            out,
        )
    return r


@njit(cache=True)
def _evaluate_rows(sp: NDArray[np.float64], U: NDArray[np.float64], Y: NDArray[np.float64]) -> None:
    """The physics outputs ``Y`` at the input rows ``U`` (see the module docstring)."""
    ds = np.zeros(N_STATES)
    out = np.zeros(N_OUT)
    st = np.zeros(N_STATES)
    for r in range(U.shape[0]):
        st[0], st[1], st[2] = U[r, 2], U[r, 3], U[r, 4]
        F = strut_eval(sp, U[r, 0], U[r, 1], st, U[r, 5], ds, out)
        Y[r, 0], Y[r, 1], Y[r, 2], Y[r, 3] = F - out[9] - out[6], out[0], ds[0], ds[1]


def drive(
    strut: HydroStrut,
    x: ArrayLike,
    v: ArrayLike,
    q: ArrayLike,
    state0: ArrayLike | None = None,
    h: float = RIG_STEP,
    sample: float = SAMPLE_STEP,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rows (U, Y) of the physics ``strut`` driven along ``x``, ``v``, ``q`` (per rig step ``h``
    [s]) from ``state0`` (default the levelled design state), sampled every ``sample`` [s]."""
    xc, vc, qc = (np.ascontiguousarray(a, dtype=float) for a in (x, v, q))
    every = max(1, int(round(sample / h)))
    n = (xc.size - 2) // every + 1
    U, Y = np.zeros((n, 6)), np.zeros((n, 4))
    st = strut.initial_state() if state0 is None else np.array(state0, dtype=float)
    r = _drive(_physics_packed(strut), xc, vc, qc, h, every, st, U, Y)
    return U[:r], Y[:r]


def _physics_packed(strut: HydroStrut) -> NDArray[np.float64]:
    """The physics slots of ``strut`` (a surrogate strut's network left off)."""
    from ..suspension.hydropneumatic import N_PARAMS

    return strut.packed()[:N_PARAMS]


def _band_noise(
    rng: np.random.Generator, n: int, h: float, f_lo: float, f_hi: float, rms: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Zero-mean band-limited noise [m] (``n`` samples at ``h``), band ``f_lo .. f_hi`` [Hz],
    scaled to ``rms``, and its derivative."""
    spec = np.zeros(n // 2 + 1, complex)
    f = np.fft.rfftfreq(n, h)
    band = (f >= f_lo) & (f <= f_hi)
    spec[band] = (rng.normal(size=band.sum()) + 1j * rng.normal(size=band.sum())) / np.maximum(f[band], f_lo)
    x = np.fft.irfft(spec, n)
    x *= rms / max(float(np.std(x)), 1e-300)
    return x, np.gradient(x, h)


def rig_segments(
    strut: HydroStrut, seed: int = 0, scale: float = 1.0
) -> list[tuple[str, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
    """The rig's segments (see the module docstring): a list of (name, x, v, q, state0) at the
    rig step.  ``scale`` shortens every segment (tests)."""
    rng = np.random.default_rng(seed)
    h = RIG_STEP
    stroke = 0.9 * min(strut.bump_stroke, strut.rebound_stroke)
    segs: list[tuple[str, NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]] = []

    def levelled(frac: float) -> NDArray[np.float64]:
        st = strut.initial_state()
        st[2] = strut.levelled_oil(frac * strut.static_force)
        return st

    oil_lo, oil_hi = strut.levelled_oil(0.6 * strut.static_force), strut.levelled_oil(1.6 * strut.static_force)

    def telegraph(n: int, st0: NDArray[np.float64]) -> NDArray[np.float64]:
        """A levelling flow switching between drain, off and fill after 0.3-3 s each, its sign
        chosen to keep the oil (its integral) within the levelled range of the loads below."""
        q = np.zeros(n)
        oil, i = st0[2], 0
        while i < n:
            m = min(n - i, int(rng.uniform(0.3, 3.0) / h))
            mode = rng.choice((-1, 0, 1))
            flow = strut.pump_flow if mode > 0 else -strut.drain_flow if mode < 0 else 0.0
            if not oil_lo <= oil + flow * m * h <= oil_hi:
                flow = 0.0
            q[i : i + m] = flow
            oil += flow * m * h
            i += m
        return q

    loads = (0.6, 0.8, 1.0, 1.25, 1.6)
    for frac in loads:
        # sine sweeps, logarithmic 0.2 -> 15 Hz, the amplitude cut back at high frequency to keep
        # the rate below a cap: three amplitudes below 0.25 m/s (the maneuvers' rates, densely)
        # and one reaching the rate a bump or a rough track can give (1.0 m/s)
        for amp, v_cap in SWEEPS:
            T = 30.0 * scale
            t = np.arange(int(T / h)) * h
            f0, f1 = 0.2, 15.0
            k = math.log(f1 / f0) / T
            phase = 2 * math.pi * f0 * (np.exp(k * t) - 1) / k
            fi = f0 * np.exp(k * t)
            a = np.minimum(amp, v_cap / (2 * math.pi * fi))
            a = np.minimum(a, stroke)
            x = a * np.sin(phase)
            st0 = levelled(frac)
            segs.append(
                (
                    f"rig:sweep {amp * 1e3:g} mm, {v_cap:g} m/s, load {frac:g}",
                    x,
                    np.gradient(x, h),
                    telegraph(x.size, st0),
                    st0,
                )
            )
        # random road-like displacement, with a slow offset
        for rms, f_lo, f_hi in RANDOM:
            n = int(40.0 * scale / h)
            x, v = _band_noise(rng, n, h, f_lo, f_hi, rms)
            off, dv = _band_noise(rng, n, h, 0.02, 0.3, 0.3 * rms)
            x, v = np.clip(x + off, -stroke, stroke), v + dv
            st0 = levelled(frac)
            segs.append(
                (
                    f"rig:random {rms * 1e3:g} mm rms, {f_lo:g}-{f_hi:g} Hz, load {frac:g}",
                    x,
                    v,
                    telegraph(x.size, st0),
                    st0,
                )
            )
    # load steps: the compression jumps (ballast on / off), the levelling flow brings it back
    for sign in (1.0, -1.0):
        T = 20.0 * scale
        t = np.arange(int(T / h)) * h
        x = sign * 0.025 * (1 - np.exp(-t / 0.15)) * np.where(t < 2.0, 1.0, np.exp(-(t - 2.0) / 4.0))
        q = np.where((t > 1.0) & (t < 14.0), sign * (strut.pump_flow if sign > 0 else strut.drain_flow), 0.0)
        x = x + 0.003 * np.sin(2 * math.pi * 1.7 * t)
        segs.append((f"rig:load step {'on' if sign > 0 else 'off'}", x, np.gradient(x, h), q, levelled(1.0)))
    return segs


def rig_dataset(strut: HydroStrut, seed: int = 0, scale: float = 1.0, held_out_every: int = 4) -> Dataset:
    """:func:`rig_segments` recorded; every ``held_out_every``-th segment is held out."""
    parts: list[tuple[str, NDArray[np.float64], NDArray[np.float64], int]] = []
    for k, (name, x, v, q, st0) in enumerate(rig_segments(strut, seed, scale)):
        U, Y = drive(strut, x, v, q, st0)
        parts.append((name, U, Y, int(k % held_out_every == held_out_every - 1)))
    return _assemble(parts)


# ---------------------------------------------------------------------- maneuvers, recorded
def maneuver_rows(vehicle: Any, result: Any, tag: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rows (U, Y) of front strut ``tag`` along a real-time result of ``vehicle`` (physics strut):
    the inputs from its channels and states, the levelling flow from the oil volume's steps
    (held over the sample), the outputs re-evaluated by the physics kernel."""
    from ..realtime.layout import X_STRUT
    from ..suspension.surrogate_strut import strut_inputs_of

    strut = vehicle.front_suspension.strut
    inp = strut_inputs_of(result, vehicle, tag, np.asarray(result.states)[:, X_STRUT : X_STRUT + 6])
    t = np.asarray(result.t, dtype=float)
    oil = inp["V_oil"]
    q = np.zeros_like(oil)
    q[:-1] = np.diff(oil) / np.diff(t)
    levels = np.array([-strut.drain_flow, 0.0, strut.pump_flow])
    q = levels[np.argmin(np.abs(q[:, None] - levels[None, :]), axis=1)]  # the held flows
    U = np.column_stack([inp["compression"], inp["rate"], inp["T_gp"], inp["T_ga"], oil, q])
    Y = np.zeros((U.shape[0], 4))
    _evaluate_rows(_physics_packed(strut), np.ascontiguousarray(U), Y)
    return U, Y


def maneuver_dataset(
    vehicle: Any, names: Sequence[str], held_out: Sequence[str] = (), duration: float | None = None
) -> Dataset:
    """Both front struts on the real-time model of ``vehicle`` (its physics strut) on each
    maneuver of ``names`` (``duration`` [s]: each cut short); those in ``held_out`` are held out."""
    from ..simulate import simulate

    if vehicle.front_suspension.strut is None:
        raise InvalidValueError(vehicle.source, "front_suspension.strut", None, "the vehicle has no strut")
    phys = physics_vehicle(vehicle)
    parts: list[tuple[str, NDArray[np.float64], NDArray[np.float64], int]] = []
    for name in names:
        res = simulate(phys, name, model="rt", output_period=SAMPLE_STEP, duration=duration)
        for tag in ("fl", "fr"):
            U, Y = maneuver_rows(phys, res, tag)
            parts.append((f"maneuver:{name} {tag}", U, Y, int(name in held_out)))
    return _assemble(parts)


def physics_vehicle(vehicle: Any) -> Any:
    """``vehicle`` with the physics strut (a surrogate strut's network dropped)."""
    import copy

    strut = vehicle.front_suspension.strut
    if not hasattr(strut, "physics"):
        return vehicle
    veh = copy.copy(vehicle)
    veh.front_suspension = copy.copy(vehicle.front_suspension)
    object.__setattr__(veh.front_suspension, "strut", strut.physics())
    return veh


# ---------------------------------------------------------------------- measured records
def measured_rows(strut: HydroStrut, path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rows (U, Y) from a measured strut record (CSV with ``name [unit]`` headers, or ASAM MDF4
    with the columns as channels of one group; see the module docstring); typed errors name the
    file, the column and the value."""
    from ..result import Result

    res = Result.read(path)
    src = str(path)
    for name, unit in {**MEASURED_COLUMNS, **MEASURED_OPTIONAL}.items():
        if name not in res.channels:
            if name in MEASURED_COLUMNS:
                raise InvalidValueError(
                    src, name, None, f"column '{name} [{unit}]' required (has {sorted(res.channels)})"
                )
            continue
        if res.units.get(name) != unit:
            raise InvalidValueError(src, f"{name} unit", res.units.get(name), f"must be [{unit}] (SI)")
        a = np.asarray(res[name], dtype=float)
        if not np.all(np.isfinite(a)):
            raise InvalidValueError(src, name, float(a[~np.isfinite(a)][0]), "every sample must be finite")
    t = np.asarray(res.t, dtype=float)
    if t.size < 3 or not np.all(np.diff(t) > 0):
        raise InvalidValueError(src, "t", t[:3].tolist(), "at least 3 strictly increasing times [s]")
    # the states along the measured motion at the rig step; the rows at the measured samples
    ti = np.arange(t[0], t[-1], RIG_STEP)
    x = np.interp(ti, t, res["compression"])
    v = np.interp(ti, t, res["rate"])
    U, _Y = drive(strut, x, v, np.zeros_like(x), sample=RIG_STEP)
    Us = np.column_stack([np.interp(t, ti[: len(U)], U[:, j]) for j in range(6)])
    Y = np.zeros((t.size, 4))
    _evaluate_rows(_physics_packed(strut), np.ascontiguousarray(Us), Y)
    sp = _physics_packed(strut)
    stop = np.array(
        [
            end_stop_force(sp, float(xx)) + friction_force(sp, float(vv))
            for xx, vv in zip(res["compression"], res["rate"])
        ]
    )
    Y[:, 0] = np.asarray(res["force"]) - stop
    if "pressure" in res.channels:
        Y[:, 1] = np.asarray(res["pressure"])
    return Us, Y


# ---------------------------------------------------------------------- the whole set
#: ``quick=True``: the rig's segments shortened by this factor, these maneuvers cut to QUICK_S
QUICK_SCALE = 0.05
QUICK_TRAIN, QUICK_HELD_OUT, QUICK_S = ("bump",), ("iso5008-smooth",), 3.0


def build_dataset(
    vehicle: Any, *, measured: Sequence[str | Path] = (), seed: int = 0, quick: bool = False, progress: bool = False
) -> Dataset:
    """The training data of ``vehicle``'s strut (module docstring): the rig, the real-time
    maneuvers (:data:`TRAIN_MANEUVERS`, :data:`HELD_OUT_MANEUVERS` held out) and the measured
    files ``measured``; ``quick``: a small set for examples and tests."""
    strut = physics_vehicle(vehicle).front_suspension.strut
    if strut is None:
        raise InvalidValueError(
            vehicle.source,
            "front_suspension.strut",
            None,
            "the vehicle has no [front_suspension.strut] (try --vehicle hydro)",
        )
    steps = ["rig", "maneuvers"] + [f"measured {m}" for m in measured]
    bar: Any = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(steps), unit="part", desc="strut data", dynamic_ncols=True)
    sets: list[Dataset] = []
    try:
        sets.append(rig_dataset(strut, seed, QUICK_SCALE if quick else 1.0))
        if bar is not None:
            bar.update(1)
        if quick:
            sets.append(maneuver_dataset(vehicle, QUICK_TRAIN + QUICK_HELD_OUT, QUICK_HELD_OUT, QUICK_S))
        else:
            sets.append(maneuver_dataset(vehicle, TRAIN_MANEUVERS + HELD_OUT_MANEUVERS, HELD_OUT_MANEUVERS))
        if bar is not None:
            bar.update(1)
        for path in measured:
            U, Y = measured_rows(strut, path)
            cut = int(0.75 * len(U))  # the last quarter of a record held out
            sets.append(
                _assemble(
                    [(f"measured:{path}", U[:cut], Y[:cut], 0), (f"measured:{path} (held out)", U[cut:], Y[cut:], 1)]
                )
            )
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    ds = merge(*sets)
    ds.header = {
        "vehicle": vehicle.source,
        "seed": int(seed),
        "quick": bool(quick),
        "held_out_maneuvers": list(QUICK_HELD_OUT if quick else HELD_OUT_MANEUVERS),
        "strut": {
            "thermal_time_constant": strut.thermal_time_constant,
            "wall_temperature": strut.wall_temperature,
            "static_force": strut.static_force,
        },
    }
    return ds


# ---------------------------------------------------------------------- the file
def _assemble(parts: Sequence[tuple[str, NDArray[np.float64], NDArray[np.float64], int]]) -> Dataset:
    if not parts:
        return Dataset(np.zeros((0, 6)), np.zeros((0, 4)), np.zeros(0, int), np.zeros(0, int), [])
    U = np.concatenate([p[1] for p in parts])
    Y = np.concatenate([p[2] for p in parts])
    seg = np.concatenate([np.full(len(p[1]), k) for k, p in enumerate(parts)])
    split = np.concatenate([np.full(len(p[1]), p[3]) for p in parts])
    return Dataset(U, Y, seg, split, [p[0] for p in parts])


def merge(*sets: Dataset) -> Dataset:
    """One data set of several (segments renumbered)."""
    parts: list[tuple[str, NDArray[np.float64], NDArray[np.float64], int]] = []
    for d in sets:
        for k, name in enumerate(d.sources):
            m = d.segment == k
            parts.append((name, d.U[m], d.Y[m], int(d.split[m][0]) if m.any() else 0))
    return _assemble(parts)


def save_dataset(ds: Dataset, path: str | os.PathLike[str]) -> str:
    """Write ``ds`` atomically (see the module docstring; ``ds.header`` joins the file's header);
    returns the file's SHA-256."""
    from ..fileio import atomic_write_bytes, sha256_hex

    head = {
        "format": FORMAT,
        "inputs": list(STATE_MLP_INPUTS),
        "input_units": list(INPUT_UNITS),
        "outputs": list(DATA_OUTPUTS),
        "output_units": list(OUTPUT_UNITS),
        "sample_step_s": SAMPLE_STEP,
        "sources": list(ds.sources),
        **ds.header,
    }
    buf = io.BytesIO()
    np.savez(buf, U=ds.U, Y=ds.Y, segment=ds.segment, split=ds.split, header=np.array(json.dumps(head)))
    data = buf.getvalue()
    atomic_write_bytes(path, data)
    return sha256_hex(data)


def load_dataset(path: str | os.PathLike[str]) -> tuple[Dataset, str]:
    """(data set, the file's SHA-256) of a file written by :func:`save_dataset`; typed errors name
    the file, the array and the value."""
    from ..fileio import parse_json, read_input_bytes, read_npz, sha256_hex

    src = str(path)
    data = read_input_bytes(path, "strut surrogate data file", MAX_DATA_BYTES)
    npz = read_npz(
        data,
        src,
        "strut surrogate data file",
        max_array_bytes=MAX_DATA_BYTES,
        max_total_bytes=MAX_DATA_BYTES,
        max_members=8,
    )
    for name in ("U", "Y", "segment", "split", "header"):
        if name not in npz:
            raise FileFormatError(src, name, None, f"array missing from the data file (has {sorted(npz)})")
    try:
        head = parse_json(str(npz["header"][()]), src, "header")
    except json.JSONDecodeError as exc:
        raise FileFormatError(src, "header", None, f"not JSON ({exc})") from None
    if not isinstance(head, dict):
        raise FileFormatError(src, "header", type(head).__name__, "must be a JSON object")
    if head.get("format") != FORMAT:
        raise FileFormatError(src, "header.format", head.get("format"), f"must be {FORMAT!r}")
    U, Y = npz["U"].astype(float), npz["Y"].astype(float)
    seg, split = npz["segment"].astype(int), npz["split"].astype(int)
    n = U.shape[0]
    for name, a, shape in (("U", U, (n, 6)), ("Y", Y, (n, 4)), ("segment", seg, (n,)), ("split", split, (n,))):
        if a.shape != shape:
            raise InvalidValueError(src, name, a.shape, f"shape must be {shape}")
    if not (np.all(np.isfinite(U)) and np.all(np.isfinite(Y))):
        raise InvalidValueError(src, "U/Y", "non-finite", "every sample must be finite")
    return Dataset(U, Y, seg, split, list(head.get("sources", [])), head), sha256_hex(data)
