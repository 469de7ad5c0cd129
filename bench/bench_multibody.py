"""Multibody model speed: real-time factor per maneuver, body/constraint counts, tyre-callback costs.

    python bench/bench_multibody.py [--duration T] [--step 0.002] [maneuver ...]

RTF = simulated time / CPU time of the time integration (process time, settle and set-up
excluded; > 1 is faster than real time).  Default: the full maneuvers.

Tyre callback: cost of one evaluation of the four tyres from the wheel bodies' state, (a) the
shared compiled chain (:func:`offhighway.multibody.tires.tires_eval`, as called at every
Newton residual, incl. reading the coordinates and writing the 12 Exudyn loads) and (b) the
previous pure-Python chain (``Tire.contact`` + ``vertical_force`` + ``wheel.geometry`` + MF kernel
per wheel, ``tests/multibody/reference_chain.wheel_forces``) on the same states.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import exudyn as exu
import numpy as np

import offhighway as oh
from offhighway.maneuvers import standard
from offhighway.multibody import MultibodyModel, simulate_mb
from offhighway.multibody.simulate import DEFAULT_STEP
from offhighway.multibody.euler_parameters import g_matrices
from offhighway.multibody.tires import COL, N_OUT
from offhighway.multibody.vehicle_sim import VehicleSimulation
from offhighway.road import FlatRoad

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the tests' reference chain
from tests.multibody.reference_chain import WheelTire, wheel_forces  # noqa: E402

MANEUVERS = ("bump", "iso5008-smooth", "iso5008-rough", "moose", "dlc", "comfort-bench")


def callback_timing(veh, n=2000):
    """(compiled chain incl. Exudyn I/O, kernel alone, Python chain) [us per 4-tyre evaluation]."""
    sim = VehicleSimulation(veh, FlatRoad(), step=DEFAULT_STEP)
    sim.settle()
    sim.set_initial_speed(5.0)
    mbs = sim.mbs
    q = np.asarray(mbs.systemData.GetODE2Coordinates(configuration=exu.ConfigurationType.Initial)) + sim.qref
    qt = np.asarray(mbs.systemData.GetODE2Coordinates_t(configuration=exu.ConfigurationType.Initial))
    mbs.systemData.SetODE2Coordinates_t(qt.tolist(), configuration=exu.ConfigurationType.Current)
    out = np.zeros((4, N_OUT))
    sim._pre_newton(mbs, 0.0, 0, 0)
    t0 = time.process_time()
    for _ in range(n):
        sim._pre_newton(mbs, 0.0, 0, 0)
    full = (time.process_time() - t0) / n
    t0 = time.process_time()
    for _ in range(n):
        sim.evaluate(q, qt, out)
    kern = (time.process_time() - t0) / n
    road = FlatRoad()
    wts = [
        WheelTire(sim.tires.tires[k], sim.model.corners[t].side, contact_model="point") for k, t in enumerate(sim.tags)
    ]
    states = []
    for k, tag in enumerate(sim.tags):
        i = sim.model.corners[tag].wheel.ode2
        e = q[i + 3 : i + 7]
        om = 2 * g_matrices(e[None])[0] @ qt[i + 3 : i + 7]
        c = out[k, 26:29]
        states.append((c, out[k, 6:9], qt[i : i + 3] + np.cross(om, c - q[i : i + 3]), float(om @ out[k, 6:9])))
    m = max(n // 10, 50)
    for k in range(4):  # warm-up (numba dispatch / caches)
        wheel_forces(wts[k], road, *states[k])
    t0 = time.process_time()
    for _ in range(m):
        for k in range(4):
            c, a, v, w = states[k]
            wheel_forces(wts[k], road, c, a, v, w)
    py = (time.process_time() - t0) / m
    return full * 1e6, kern * 1e6, py * 1e6, out[:, COL["fz"]]


def strut_timing(veh, impl, steps=1000):
    m = MultibodyModel(veh, strut_impl=impl, fix_chassis=True)
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps, ss.timeIntegration.endTime = steps, steps * 1e-3
    ss.timeIntegration.verboseMode = 0
    ss.solution.file.write = False
    t0 = time.process_time()
    m.mbs.SolveDynamic(ss)
    return time.process_time() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("maneuvers", nargs="*", default=list(MANEUVERS))
    ap.add_argument("--duration", type=float, default=None, help="simulated time [s] (default: full maneuver)")
    ap.add_argument("--step", type=float, default=DEFAULT_STEP)
    a = ap.parse_args()
    veh = oh.load_vehicle()
    c = MultibodyModel(veh).counts()
    print(
        f"model: {c['bodies']} bodies, {c['joints']} joints, {c['joint_constraint_equations']} joint "
        f"constraint equations (+{c['euler_parameter_constraints']} Euler-parameter), {c['dof']} DOF, "
        f"{c['ode2_coordinates']} ODE2 coordinates"
    )
    full, kern, py, _ = callback_timing(veh)
    print(
        f"tyre callback, 4 tyres: compiled chain {full:7.1f} us (kernel {kern:.1f} us, rest = coordinates in, "
        f"12 loads out) | Python chain {py:7.1f} us -> {py / full:.0f}x cheaper"
    )
    for impl in ("native", "symbolic", "python"):
        print(f"strut {impl:8s}: {strut_timing(veh, impl) * 1e3:7.1f} ms CPU / 1000 steps (held chassis)")
    print(f"RTF = simulated time / CPU time of the integration (> 1: faster than real time); step {a.step:g} s")
    for name in a.maneuvers:
        man = standard(name, veh)
        try:
            r = simulate_mb(veh, man, duration=a.duration, step=a.step)
        except Exception as exc:  # report and go on
            print(f"{name:15s} FAILED: {exc}")
            continue
        m = r.meta
        n_steps = m["sim_time_s"] / a.step
        cb = m["tire_callback_s"] / max(m["tire_evaluations"], 1) * 1e6
        print(
            f"{name:15s} RTF {m['rtf']:5.2f}  {m['sim_time_s']:6.1f} s in {m['cpu_s']:5.1f} s CPU, "
            f"{m['tire_evaluations'] / n_steps:.1f} residuals/step, {m['jacobian_updates']} Jacobians, "
            f"callback {cb:.0f} us = {m['tire_callback_s'] / m['cpu_s'] * 100:.0f} % of CPU, "
            f"max joint residual {m['max_joint_residual']:.1e} m ({m['worst_joint']})"
        )


if __name__ == "__main__":
    main()
