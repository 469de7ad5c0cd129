"""Batch runs: N parameter variants of one maneuver in one call, in parallel over the cores.

A variant is a mapping of changes to the vehicle file (dotted keys, SI values, validated like
the file itself), e.g. ``{"front_suspension.spring.rate": 2.6e5, "masses.m_sp": 4700}``, plus
tyre-coefficient changes ``{"tire.front.LMUY": 0.8, "tire.rear.LKY": 1.1}`` (scaling factors or
any Magic Formula coefficient of the packed tyre).  Each variant is re-derived from its vehicle
exactly as a single run is (lumping, K&C tables when hardpoints change, tyres), then all are
integrated by one numba-parallel loop; every variant's result is bit-equal to its single run.
"""
from __future__ import annotations

import copy
import time
from typing import Any, Mapping, Sequence

import numpy as np

from .._numba import njit, prange
from ..errors import InvalidValueError, SimulationError
from ..tire.coefficients import INDEX as TYRE_INDEX
from ..vehicle.loader import vehicle_from_dict
from .layout import P_TY_N, P_TY_OFF
from .model import N_OUT
from .simulate import DEFAULT_METHOD, DEFAULT_STEP, _set_speed, prepare, result_from, run_inputs, static_state
from .stepper import METHODS, STATUS_DIVERGED, STATUS_OFF_ROAD, STATUS_OSCILLATING, run
from ..maneuvers.setup import make_driver

_WHEELS = {"front": (0, 1), "rear": (2, 3)}


def vary_vehicle(vehicle, changes: Mapping[str, Any]):
    """A new, validated vehicle with the vehicle-file keys in ``changes`` replaced
    (``"tire.*"`` keys are ignored here; see :func:`apply_tyre_changes`)."""
    data = copy.deepcopy(dict(vehicle.raw))
    for key, value in changes.items():
        if key.startswith("tire."):
            continue
        parts = key.split(".")
        node = data
        for part in parts[:-1]:
            if not isinstance(node.get(part), dict):
                raise InvalidValueError("<variant>", key, value, f"no table {part!r} in the vehicle file")
            node = node[part]
        if parts[-1] not in node:
            raise InvalidValueError("<variant>", key, value,
                                    "not a key of the vehicle file (give it in the file to vary it)")
        node[parts[-1]] = value
    from pathlib import Path
    return vehicle_from_dict(data, source=f"{vehicle.source} (variant)", base_dir=Path(vehicle.source).parent)


def apply_tyre_changes(p: np.ndarray, changes: Mapping[str, Any]) -> None:
    """Set Magic Formula coefficients ``tire.front.NAME`` / ``tire.rear.NAME`` in a packed model."""
    ty_n, ty_off = int(p[P_TY_N]), int(p[P_TY_OFF])
    for key, value in changes.items():
        if not key.startswith("tire."):
            continue
        parts = key.split(".")
        if len(parts) != 3 or parts[1] not in _WHEELS or parts[2] not in TYRE_INDEX:
            raise InvalidValueError("<variant>", key, value,
                                    "expected tire.front.NAME or tire.rear.NAME with a Magic Formula coefficient")
        for w in _WHEELS[parts[1]]:
            p[ty_off + w * ty_n + TYRE_INDEX[parts[2]]] = float(value)


@njit(parallel=True, cache=True)
def _run_many(P, X0, h, n_steps, method, ctrl_every, out_every, DRV_P, DRV_ST, path_x, path_y, path_s,
              V_T, R_O, posts, posts_dt, OUT, STATUS, KSTOP):
    n = P.shape[0]
    for v in prange(n):
        p = P[v].copy()
        st = DRV_ST[v].copy()
        outs, times, states, x_end, status, k = run(p, X0[v], h, n_steps, method, ctrl_every, out_every,
                                                    DRV_P[v], st, path_x, path_y, path_s, V_T, R_O, posts,
                                                    posts_dt)
        m = outs.shape[0]
        OUT[v, :m, :] = outs
        STATUS[v] = status
        KSTOP[v] = k


def simulate_batch(vehicle, maneuver, variants: Sequence[Mapping[str, Any]], *, method: str = DEFAULT_METHOD,
                   step: float = DEFAULT_STEP, duration: float | None = None,
                   output_period: float | None = None) -> list:
    """Run ``maneuver`` for each variant of ``vehicle``; returns one Result per variant, in order.

    Each Result's ``meta["variant"]`` holds its changes; ``meta["cpu_s"]`` the batch CPU time
    shared by all (``meta["batch_size"]`` variants)."""
    if not variants:
        raise InvalidValueError("<argument>", "variants", variants, "need at least one variant")
    inp = run_inputs(maneuver, step, method, duration, output_period)
    base = prepare(vehicle, maneuver)
    Ps, X0s, DP, DS = [], [], [], []
    drv0 = None
    for changes in variants:
        veh_v = vary_vehicle(vehicle, changes)
        hp_changed = any(k.startswith("front_suspension.hardpoints") or k.startswith("steering.")
                         for k in changes)
        from .params import build
        setup = build(veh_v, _grid_of(base), kc=None if hp_changed else base.kc)
        setup.road_name = base.road_name
        apply_tyre_changes(setup.p, changes)
        drv = make_driver(veh_v, maneuver, kc=setup.kc)
        drv.reset()
        x0 = static_state(setup, *maneuver.start)
        _set_speed(x0, setup, maneuver.initial_speed)
        Ps.append(setup.p)
        X0s.append(x0)
        DP.append(drv.p)
        DS.append(drv.state.copy())
        drv0 = drv if drv0 is None else drv0
    sizes = {p.size for p in Ps}
    if len(sizes) != 1:
        raise InvalidValueError("<variant>", "variants", None, "variants must pack to the same model size")
    P = np.vstack(Ps)
    n_out = inp.n_steps // inp.out_every + 1
    OUT = np.zeros((len(variants), n_out, N_OUT))
    STATUS = np.zeros(len(variants), dtype=np.int64)
    KSTOP = np.zeros(len(variants), dtype=np.int64)
    # compile (or load from the cache) outside the timed run
    _run_many(P[:1].copy(), np.vstack(X0s)[:1], step, 1, METHODS[method][0], inp.ctrl_every, inp.out_every,
              np.vstack(DP)[:1], np.vstack(DS)[:1].copy(), drv0._px, drv0._py, drv0._ps, inp.v_target,
              inp.rack_open, inp.posts, inp.posts_dt, OUT[:1].copy(), STATUS[:1].copy(), KSTOP[:1].copy())
    c0 = time.process_time()
    w0 = time.perf_counter()
    _run_many(P, np.vstack(X0s), step, inp.n_steps, METHODS[method][0], inp.ctrl_every, inp.out_every,
              np.vstack(DP), np.vstack(DS), drv0._px, drv0._py, drv0._ps, inp.v_target, inp.rack_open, inp.posts,
              inp.posts_dt, OUT, STATUS, KSTOP)
    cpu = time.process_time() - c0
    wall = time.perf_counter() - w0
    times = np.arange(n_out) * (inp.out_every * step)
    results = []
    for v, changes in enumerate(variants):
        if STATUS[v] == STATUS_OFF_ROAD:
            raise SimulationError(f"variant {v} ({dict(changes)}): a wheel left the road grid at "
                                  f"t = {KSTOP[v] * step:.4f} s")
        if STATUS[v] in (STATUS_DIVERGED, STATUS_OSCILLATING):
            raise SimulationError(f"variant {v} ({dict(changes)}): diverged at t = {KSTOP[v] * step:.4f} s "
                                  f"with method {method!r}, step {step:g} s")
        res = result_from(OUT[v], times, inp, {
            "model": "rt", "maneuver": maneuver.name, "method": method, "step": step, "variant": dict(changes),
            "batch_size": len(variants), "cpu_s": cpu, "wall_s": wall, "sim_time_s": float(times[-1])})
        results.append(res)
    return results


def _grid_of(setup):
    """The RoadGrid (as sampled, before the tyres' enveloping) a packed model was built on."""
    return setup.info["grid"]
