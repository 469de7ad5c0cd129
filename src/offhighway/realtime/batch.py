"""Batch runs: N parameter variants of one maneuver in one call, in parallel over the cores.

A variant is a mapping of changes to the vehicle (dotted keys as
:meth:`Vehicle.with_changes <offhighway.vehicle.model.Vehicle.with_changes>` takes them, validated
like the file itself), e.g. ``{"front_suspension.spring.rate": 2.6e5, "masses.m_sp": 4700}`` or
Magic Formula coefficients ``{"tire.front.LMUY": 0.8, "tire.rear.PDY1": 0.95}``.  Each variant's
vehicle is prepared exactly as a single run's is (lumping, K&C tables when the kinematics change,
tyres), then all are integrated by one numba-parallel loop; every variant's result is bit-equal to
the single run of ``vehicle.with_changes(variant)``.
"""

from __future__ import annotations

import time
from typing import Any, Mapping, Sequence

import numpy as np

from .._numba import njit, prange
from ..errors import InvalidValueError, SimulationError
from ..channels import has_strut
from .outputs import N_OUT
from .params import build
from ..vehicle.provenance import run_provenance
from .run import DEFAULT_METHOD, DEFAULT_STEP, RealtimeRun, prepare, result_from
from .stepper import (
    A_CTRL_EVERY,
    A_H,
    A_PATH_S,
    A_PATH_X,
    A_PATH_Y,
    A_POSTS,
    A_POSTS_DT,
    A_RACK_OPEN,
    A_ROW,
    A_TAB,
    A_V_TARGET,
    STATUS_DIVERGED,
    STATUS_OFF_ROAD,
    STATUS_OFF_TABLES,
    STATUS_OK,
    STATUS_OSCILLATING,
    integrate,
    new_guard,
    new_work,
    outputs_at,
)


@njit(parallel=True, cache=True)
def _run_many(P, X0, DRV_P, DRV_ST, a0, n_steps, out_every, OUT, STATUS, KSTOP):
    """Every variant's whole run (the compiled loop of a single run, with the outputs at the final
    time), in parallel over the variants.  ``a0``: the first variant's run arrays
    (:class:`~.stepper.RunArrays` as a plain tuple), whose method, schedule and driver path every
    variant shares; each variant gets its own state, parameters, driver and work arrays."""
    n = P.shape[0]
    n_rows = OUT.shape[1]
    for v in prange(n):
        p = P[v]  # the variant's own row (P is this call's copy): the loop writes only its scalars
        st = DRV_ST[v].copy()
        x = X0[v].copy()
        kb, ws = new_work(x.shape[0])
        osc_last, osc_count = new_guard()
        a = (
            x,
            np.empty_like(x),
            p,
            a0[A_TAB],
            a0[A_H],
            a0[A_CTRL_EVERY],
            DRV_P[v],
            st,
            a0[A_PATH_X],
            a0[A_PATH_Y],
            a0[A_PATH_S],
            a0[A_V_TARGET],
            a0[A_RACK_OPEN],
            a0[A_POSTS],
            a0[A_POSTS_DT],
            kb,
            ws,
            np.zeros(N_OUT),
            np.zeros(8),
            osc_last,
            osc_count,
        )
        times = np.zeros(n_rows)
        states = np.zeros((n_rows, x.shape[0]))
        outs = OUT[v]
        j, status, k = integrate(0, n_steps, out_every, a, outs, times, states)
        if status == STATUS_OK and n_steps % out_every == 0:
            outputs_at(n_steps, st, a)
            outs[j] = a[A_ROW]
        STATUS[v] = status
        KSTOP[v] = k


def simulate_batch(
    vehicle,
    maneuver,
    variants: Sequence[Mapping[str, Any]],
    *,
    method: str = DEFAULT_METHOD,
    step: float = DEFAULT_STEP,
    duration: float | None = None,
    output_period: float | None = None,
) -> list:
    """Run ``maneuver`` for each variant of ``vehicle``; returns one Result per variant, in order.

    Each Result's ``meta["variant"]`` holds its changes; ``meta["cpu_s"]`` the batch CPU time
    shared by all (``meta["batch_size"]`` variants)."""
    if not variants:
        raise InvalidValueError("<argument>", "variants", variants, "need at least one variant")
    base = prepare(vehicle, maneuver)
    runs = []
    for changes in variants:
        veh_v = vehicle.with_changes(changes) if changes else vehicle
        # the default K&C tables are kept by what they depend on: a variant with the base's
        # kinematics gets the base's tables, one that moves a hardpoint or a stop its own
        setup = build(veh_v, base.info["grid"])
        setup.road_name = base.road_name
        runs.append(
            RealtimeRun(
                veh_v, maneuver, method=method, step=step, duration=duration, output_period=output_period, setup=setup
            )
        )
    sizes = {r.p.size for r in runs}
    if len(sizes) != 1:
        raise InvalidValueError("<variant>", "variants", None, "variants must pack to the same model size")
    first, sch = runs[0], runs[0].schedule
    P = np.vstack([r.p for r in runs])
    X0 = np.vstack([r.x for r in runs])
    DP = np.vstack([r.driver.p for r in runs])
    DS = np.vstack([r.driver.state for r in runs])
    n_out = sch.n_steps // sch.out_every + 1
    OUT = np.zeros((len(variants), n_out, N_OUT))
    STATUS = np.zeros(len(variants), dtype=np.int64)
    KSTOP = np.zeros(len(variants), dtype=np.int64)
    a0 = tuple(first.arrays)
    # compile (or load from the cache) outside the timed run
    _run_many(
        P[:1].copy(),
        X0[:1],
        DP[:1],
        DS[:1].copy(),
        a0,
        1,
        sch.out_every,
        OUT[:1].copy(),
        STATUS[:1].copy(),
        KSTOP[:1].copy(),
    )
    c0 = time.process_time()
    w0 = time.perf_counter()
    _run_many(P, X0, DP, DS, a0, sch.n_steps, sch.out_every, OUT, STATUS, KSTOP)
    cpu = time.process_time() - c0
    wall = time.perf_counter() - w0
    step = first.step_size
    times = np.arange(n_out) * (sch.out_every * step)
    results = []
    for v, changes in enumerate(variants):
        if STATUS[v] == STATUS_OFF_ROAD:
            raise SimulationError(
                f"variant {v} ({dict(changes)}): a wheel left the road grid at t = {KSTOP[v] * step:.4f} s"
            )
        if STATUS[v] == STATUS_OFF_TABLES:
            raise SimulationError(
                f"variant {v} ({dict(changes)}): a front travel left the K&C tables' range at "
                f"t = {KSTOP[v] * step:.4f} s"
            )
        if STATUS[v] in (STATUS_DIVERGED, STATUS_OSCILLATING):
            raise SimulationError(
                f"variant {v} ({dict(changes)}): diverged at t = {KSTOP[v] * step:.4f} s "
                f"with method {method!r}, step {step:g} s"
            )
        res = result_from(
            OUT[v],
            times,
            sch,
            {
                "model": "rt",
                "maneuver": maneuver.name,
                "method": method,
                "step": step,
                "variant": dict(changes),
                "batch_size": len(variants),
                "cpu_s": cpu,
                "wall_s": wall,
                "sim_time_s": float(times[-1]),
                **run_provenance(runs[v].vehicle, maneuver),
            },
            strut=has_strut(runs[v].vehicle),
            p=P[v],
        )
        results.append(res)
    return results
