"""FMU and paced-mode overhead, measured in one run.

Prints, on the moose maneuver of the bundled tractor (default method):

* the compiled step alone [us per model step] at 10 ms and 1 ms (``RealtimeRun.step_n``: one
  compiled call over many steps, so the Python around it is negligible);
* the paced mode (``run_paced`` at real time, 10 ms steps): compute per step (mean, p99) and its
  overhead over the compiled step, sleeping the waits (the default at 10 ms) and spinning through
  them (``spin=True``); the paced mode at 1 ms (whose default spins); the same loop with no waits (its own Python cost with hot
  caches); and the paced loop written the way it was before (``RealtimeRun.step`` returning a
  copied row, the row stored by Python) for comparison;
* the FMU through FMPy's FMI 2.0 API (FMUs exported with a 1 ms model step, with the native shim
  and without it): per communication step ``setReal`` (rack, torques), ``doStep`` and ``getReal``
  of every output, for a 1 ms and a 10 ms communication step; the overhead per model step over
  the compiled step, for ``doStep`` alone and for the whole exchange; the real-time factor of the
  exchange loop; the floor of any FMI call through FMPy (a ``getReal`` of one input, which
  the native shim answers from memory); and two instances stepped one after the other against
  in two threads (a native FMU's steps do not take Python's lock).

Usage: ``python bench/bench_fmu.py [--seconds 5] [--paced-seconds 3]``.  Wall-clock figures:
run on a quiet machine (other processes on the cores change them); the script prints the
machine-speed index of ``bench_realtime.py`` before and after.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import offhighway as oh  # noqa: E402
from bench_realtime import machine_index  # noqa: E402
from offhighway.realtime import DEFAULT_STEP, RealtimeRun, run_paced  # noqa: E402


def compiled_step_us(veh, man, step: float, seconds: float) -> float:
    """us per model step of the compiled loop alone (best of 3)."""
    run = RealtimeRun(veh, man, step=step, inputs="host")
    run.warm_up()
    n = int(round(seconds / step))
    best = np.inf
    for _ in range(3):
        run.reset()
        t0 = time.perf_counter()
        run.step_n(n)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6


def old_paced_loop(veh, man, seconds: float):
    """The paced loop as it was: ``outs[k] = run.step()`` (a copied row), compute from the step's start."""
    run = RealtimeRun(veh, man, duration=seconds, output_period=DEFAULT_STEP)
    run.warm_up()
    run.step()
    run.reset()
    n, h = run.n_steps, run.step_size
    outs = np.zeros((n, len(run.outputs())))
    compute = np.zeros(n)
    t_start = time.perf_counter()
    for k in range(n):
        c0 = time.perf_counter()
        outs[k] = run.step()
        compute[k] = time.perf_counter() - c0
        deadline = t_start + (k + 1) * h
        while True:
            left = deadline - time.perf_counter()
            if left <= 0:
                break
            if left > 3e-4:
                time.sleep(left - 2e-4)
    return compute


def fmu_exchange(path, comm_step: float, seconds: float, outputs):
    """(doStep alone, set+doStep+get) wall time per communication step [s], and the loop's RTF."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(str(path)),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="bench",
    )
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    ins = [vr["rack"], vr["drive_torque"], vr["brake_torque"]]
    outs = [vr[n] for n in outputs]
    n = int(round(seconds / comm_step))
    step_only = np.zeros(n)
    whole = np.zeros(n)
    t = 0.0
    t_loop = time.perf_counter()
    for k in range(n):
        c0 = time.perf_counter()
        fmu.setReal(ins, [0.0, 2000.0, 0.0])
        c1 = time.perf_counter()
        fmu.doStep(t, comm_step)
        c2 = time.perf_counter()
        fmu.getReal(outs)
        c3 = time.perf_counter()
        step_only[k] = c2 - c1
        whole[k] = c3 - c0
        t = (k + 1) * comm_step
    rtf = n * comm_step / (time.perf_counter() - t_loop)
    floor = np.zeros(2000)
    one = [vr["rack"]]
    for k in range(len(floor)):
        c0 = time.perf_counter()
        fmu.getReal(one)
        floor[k] = time.perf_counter() - c0
    fmu.terminate()
    fmu.freeInstance()
    return step_only, whole, rtf, float(np.median(floor))


def threaded_speedup(path, comm_step: float, steps: int) -> tuple[float, float]:
    """Two instances of ``path``, each stepped ``steps`` communication steps: ``(wall time of the
    two one after the other, wall time of the two in two threads)`` [s].  A native FMU's steps
    do not take Python's lock, so on two free cores the threads can halve the time."""
    import threading

    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(path))
    folder = extract(str(path))
    fmus = []
    for i in range(2):
        fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=folder,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=f"thread{i}",
        )
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmus.append(fmu)

    def run(fmu, k0):
        for k in range(k0, k0 + steps):
            fmu.doStep(k * comm_step, comm_step)

    t0 = time.perf_counter()
    for fmu in fmus:
        run(fmu, 0)
    serial = time.perf_counter() - t0
    threads = [threading.Thread(target=run, args=(fmu, steps)) for fmu in fmus]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    for fmu in fmus:
        fmu.terminate()
        fmu.freeInstance()
    return serial, parallel


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=5.0, help="simulated seconds of the compiled and FMU loops")
    ap.add_argument("--paced-seconds", type=float, default=3.0, help="simulated (= wall) seconds of each paced run")
    args = ap.parse_args()
    veh = oh.load_vehicle()
    man = oh.maneuvers.standard("moose", veh)
    print(f"offhighway {oh.__version__}: FMU and paced-mode overhead (moose, {oh.realtime.DEFAULT_METHOD})")
    print(f"  machine-speed index before: {machine_index():.2f} ns per reference step")
    step10 = compiled_step_us(veh, man, DEFAULT_STEP, args.seconds)
    step1 = compiled_step_us(veh, man, 1e-3, args.seconds)
    print(f"  compiled step: {step10:.1f} us at 10 ms, {step1:.1f} us at 1 ms")

    paced_man = oh.maneuvers.standard("moose", veh, duration=args.paced_seconds)
    _res, st = run_paced(veh, paced_man, speedup=1.0)
    old = old_paced_loop(veh, paced_man, args.paced_seconds)
    # the same loop with no waits (every deadline already past): the loop's own Python cost, hot caches
    _res, hot = run_paced(veh, paced_man, speedup=1e6)
    _res, spun = run_paced(veh, paced_man, speedup=1.0, spin=True)
    _res, fast = run_paced(veh, paced_man, step=1e-3, speedup=1.0)  # the default spins a 1 ms cycle
    print(
        f"  paced, 10 ms steps: compute {st.compute_mean * 1e6:.1f} us mean, {st.compute_p99 * 1e6:.1f} us p99 "
        f"per step -> overhead {st.compute_mean * 1e6 - step10:.1f} us mean, {st.compute_p99 * 1e6 - step10:.1f} "
        f"us p99; {st.overruns} overruns"
    )
    print(
        f"  paced, 10 ms steps, spinning through the waits (spin=True): compute {spun.compute_mean * 1e6:.1f} us "
        f"mean, {spun.compute_p99 * 1e6:.1f} us p99 -> overhead {spun.compute_mean * 1e6 - step10:.1f} us mean, "
        f"{spun.compute_p99 * 1e6 - step10:.1f} us p99; {spun.overruns} overruns"
    )
    print(
        f"  paced, 1 ms steps (default: spins a cycle of 2 ms or less): compute {fast.compute_mean * 1e6:.1f} us "
        f"mean, {fast.compute_p99 * 1e6:.1f} us p99 -> overhead {fast.compute_mean * 1e6 - step1:.1f} us mean, "
        f"{fast.compute_p99 * 1e6 - step1:.1f} us p99; {fast.overruns} overruns"
    )
    print(
        f"  paced loop without waits (hot caches): {hot.compute_mean * 1e6:.1f} us mean per step -> "
        f"overhead {hot.compute_mean * 1e6 - step10:.1f} us; the rest of the paced overhead is the machine "
        "waking from the wait (cold caches, a descheduled core)"
    )
    print(
        f"  paced, the previous loop (step() + row copy): {old.mean() * 1e6:.1f} us mean, "
        f"{np.percentile(old, 99) * 1e6:.1f} us p99 -> overhead {old.mean() * 1e6 - step10:.1f} us mean"
    )

    from offhighway.channels import standard_channels
    from offhighway.fmu import export

    names = [c for c in standard_channels() if c != "driver.speed_target"]
    from offhighway.fmu.native import compiler, platform_folder

    kinds = (
        ((True, "native shim"), (False, "pythonfmu")) if platform_folder() and compiler() else ((False, "pythonfmu"),)
    )
    with tempfile.TemporaryDirectory() as tmp:
        for native, kind in kinds:
            path = export(
                veh, maneuver_road="moose", step=1e-3, native=native, out=Path(tmp) / f"tractor_1ms_{native}.fmu"
            )
            for comm in (1e-3, 1e-2):
                m = int(round(comm / 1e-3))
                do, whole, rtf, floor = fmu_exchange(path, comm, args.seconds, names)
                print(
                    f"  FMU ({kind}, 1 ms model step), communication step {comm * 1e3:g} ms ({m} model "
                    f"steps): doStep {np.mean(do) * 1e6:.1f} us mean, {np.percentile(do, 99) * 1e6:.1f} us p99; "
                    f"set + doStep + get {len(names)} outputs {np.mean(whole) * 1e6:.1f} us; overhead per "
                    f"model step: doStep {(np.mean(do) * 1e6 - m * step1) / m:.1f} us, whole exchange "
                    f"{(np.mean(whole) * 1e6 - m * step1) / m:.1f} us; RTF {rtf:.0f}; one getReal "
                    f"{floor * 1e6:.1f} us"
                )
            serial, parallel = threaded_speedup(path, 1e-2, int(round(args.seconds / 1e-2)))
            print(
                f"  FMU ({kind}): two instances, 10 ms communication steps, one after the other {serial:.3f} s, "
                f"in two threads {parallel:.3f} s (ratio {serial / parallel:.2f})"
            )
    print(f"  machine-speed index after: {machine_index():.2f} ns per reference step")


if __name__ == "__main__":
    main()
