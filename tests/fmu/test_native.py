"""The native FMU step (:mod:`offhighway.fmu.native`): the compiled step over a run's arrays is
the run's own host step bit for bit, declines (changing nothing) whatever the Python slave would
refuse, and reports a failed run; the C shim's slots are the context's."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import SimulationError
from offhighway.fmu import native as nt
from offhighway.fmu.contents import input_specs
from offhighway.fmu.road import host_maneuver
from offhighway.realtime.layout import N_SCALARS
from offhighway.realtime.run import MAX_HOST_ROAD, RealtimeRun
from offhighway.realtime.stepper import put_host_inputs


def test_the_shims_slots_are_the_contexts():
    """The C enums name the same slots as the Python layout (an independent reading of the C
    source: a slot moved on one side only breaks this)."""
    src = nt.SHIM_SOURCE.read_text()
    enums = {m.group(1): m.group(2) for m in re.finditer(r"\b([A-Z][A-Z0-9_]*) = ([^,}]+)", src)}
    slots = {
        "I_MODE": nt.I_MODE,
        "I_K": nt.I_K,
        "I_DIRTY": nt.I_DIRTY,
        "I_N_IN": nt.I_N_IN,
        "I_VERDICT": nt.I_VERDICT,
        "I_ARRAYS": nt.I_ARRAYS,
        "R_T": nt.R_T,
        "R_DT": nt.R_DT,
        "R_T0": nt.R_T0,
        "R_H": nt.R_H,
        "MODE_STEP": nt.MODE_STEP,
        "MODE_OUTPUTS": nt.MODE_OUTPUTS,
        "NATIVE_OK": nt.NATIVE_OK,
    }
    for name, value in slots.items():
        assert int(enums[name]) == value, name
    for name, array in (("A_INPUTS", "inputs"), ("A_ROW", "row")):
        index = int(re.fullmatch(r"I_ARRAYS \+ 3 \* (\d+)", enums[name].strip()).group(1))
        assert index == nt.ARRAYS.index(array), name


class Pair:
    """Two host runs of the moose road: one stepped by ``host_step``, one by the native step on its
    context (the slave's input vector, bounds and host vector)."""

    def __init__(self, tractor, step=0.01):
        man = host_maneuver(tractor, {"kind": "maneuver", "name": "moose"})
        self.ref = RealtimeRun(tractor, man, step=step, inputs="host")
        self.run = RealtimeRun(tractor, man, step=step, inputs="host")
        specs = input_specs(tractor, MAX_HOST_ROAD)
        self.u = np.zeros(len(specs))
        # the context points into these arrays: they live as long as the pair
        self.low = np.array([-np.inf if s.low is None else s.low for s in specs])
        self.high = np.array([np.inf if s.high is None else s.high for s in specs])
        self.w = np.zeros(8)
        self.gain = self.run.rack_per_rad / 2.0  # a steering ratio of 2
        self.ints, self.reals = nt.context(self.run, self.u, self.low, self.high, self.w, self.gain, 0.0)

    def native(self, mode, t=0.0, dt=0.0):
        self.ints[nt.I_MODE] = mode
        self.reals[nt.R_T], self.reals[nt.R_DT] = t, dt
        return nt.call(self.ints, self.reals)

    def snapshot(self):
        a = self.run.arrays
        return [v.copy() for v in (a.x, a.p, a.drv_st, a.row, a.osc_last, a.osc_count, self.ints)]


@pytest.fixture(scope="module")
def tractor():
    return oh.load_vehicle()


def test_native_steps_are_the_host_steps_bit_for_bit(tractor):
    """Communication steps of 1 to 3 model steps with changing inputs (rack and steering angle
    together, torques, road heights): state, outputs and guards equal to ``host_step``'s."""
    pair = Pair(tractor)
    h = pair.run.step_size
    t = 0.0
    rng = np.random.default_rng(3)
    for j in range(120):
        n = 1 + j % 3
        rack, angle = 0.02 * np.sin(0.07 * j), 0.05 * np.cos(0.05 * j)
        drive, brake = 3000.0 * rng.random(), 200.0 * (j % 7 == 0)
        road = 0.01 * rng.standard_normal(4)
        pair.u[:] = [rack, angle, drive, brake, *road]
        assert pair.native(nt.MODE_STEP, t, n * h) == nt.NATIVE_OK
        w = pair.ref.host_vector(rack + angle * pair.gain, drive, brake, road, hold=n * h)
        row = pair.ref.host_step(w, n)
        t += n * h
        assert pair.ints[nt.I_K] == pair.ref.k
        assert np.array_equal(pair.run.x, pair.ref.x) and np.array_equal(pair.run.arrays.row, row), j
    assert np.array_equal(pair.run.p, pair.ref.p)
    assert np.array_equal(pair.run.arrays.osc_count, pair.ref.arrays.osc_count)


def test_native_outputs_with_new_inputs_leave_the_run_as_it_was(tractor):
    """The outputs' mode: the run's outputs at the current state with the inputs as set (the
    slave's feedthrough read), every waiting slot and the driver's state restored after."""
    pair = Pair(tractor)
    h = pair.run.step_size
    pair.u[:] = [0.01, 0.0, 2000.0, 0.0, 0, 0, 0, 0]
    assert pair.native(nt.MODE_STEP, 0.0, 2 * h) == nt.NATIVE_OK
    pair.u[2] = 2500.0
    before = pair.snapshot()
    assert pair.native(nt.MODE_OUTPUTS) == nt.NATIVE_OK
    after = pair.snapshot()
    for i in (0, 1, 2, 4, 5):
        assert np.array_equal(before[i], after[i]), i
    # the same read made the Python way: the inputs put, the outputs evaluated, the slots restored
    run = pair.run
    run.k = int(pair.ints[nt.I_K])
    scalars = run.p[:N_SCALARS].copy()
    put_host_inputs(run.p, np.array([0.01, 2500.0, 0.0, 0, 0, 0, 0, h]))
    expected = run.outputs_row().copy()
    run.p[:N_SCALARS] = scalars
    assert np.array_equal(after[3], expected)
    assert pair.ints[nt.I_DIRTY] == 0


@pytest.mark.parametrize("bad", ["rack", "nan", "steer", "dt", "time"])
def test_native_step_declines_what_python_refuses_and_changes_nothing(tractor, bad):
    pair = Pair(tractor)
    h = pair.run.step_size
    t, dt = 0.0, h
    if bad == "rack":
        pair.u[0] = 0.5  # beyond the stroke bound
    elif bad == "nan":
        pair.u[3] = np.nan
    elif bad == "steer":
        pair.u[1] = 2.0 / pair.gain * pair.run.rack_stroke  # within no bound, beyond the stroke as rack
    elif bad == "dt":
        dt = 1.5 * h
    else:
        t = 0.05
    pair.ints[nt.I_DIRTY] = 1
    before = pair.snapshot()
    assert pair.native(nt.MODE_STEP, t, dt) == nt.NATIVE_SLOW
    assert all(np.array_equal(a, b) for a, b in zip(before, pair.snapshot()))
    if bad in ("rack", "nan", "steer"):
        assert pair.native(nt.MODE_OUTPUTS) == nt.NATIVE_SLOW


def test_a_failed_native_step_is_reported_as_the_run_reports_it(tractor):
    """A state no step survives: the native step returns FAILED with the status and step kept, and
    ``RealtimeRun.fail`` raises the run's own error there."""
    pair = Pair(tractor)
    pair.run.x[:] = np.nan
    assert pair.native(nt.MODE_STEP, 0.0, pair.run.step_size) == nt.NATIVE_FAILED
    status, k = int(pair.ints[nt.I_STATUS]), int(pair.ints[nt.I_FAIL_K])
    assert status != 0 and k == 0
    with pytest.raises(SimulationError, match="t = 0"):
        pair.run.fail(status, k)
    assert pair.run.k == 1


def test_context_refuses_an_array_it_cannot_point_into(tractor):
    pair = Pair(tractor)
    with pytest.raises(nt.InvalidValueError, match="host"):
        nt.context(pair.run, pair.u, pair.u, pair.u, np.zeros(8, dtype=np.float32), 1.0, 0.0)


def test_build_without_a_compiler_is_a_typed_error(monkeypatch, tmp_path):
    monkeypatch.setattr(nt, "compiler", lambda: None)
    with pytest.raises(nt.NativeBuildError, match="compiler"):
        nt.build_shim("OffhighwayRT", tmp_path / "x.so")
    monkeypatch.setattr(nt, "platform_folder", lambda: None)
    with pytest.raises(nt.NativeBuildError, match="platform"):
        nt.build_shim("OffhighwayRT", tmp_path / "x.so")


def _host_and_unzipped_native_fmu(tmp_path):
    """``(host, fmu, folder)``: the C host ``fmi_host.c`` compiled into ``tmp_path``, a native
    moose FMU of the default tractor, and that FMU unzipped."""
    import subprocess
    import zipfile

    from offhighway.fmu import export

    host = tmp_path / "host"
    subprocess.run(
        [nt.compiler(), "-O2", "-o", str(host), str(Path(__file__).with_name("fmi_host.c")), "-ldl", "-lm"], check=True
    )
    path = export(oh.load_vehicle(), maneuver_road="moose", native=True, out=tmp_path / "t.fmu")
    folder = tmp_path / "unzipped"
    with zipfile.ZipFile(path) as z:
        z.extractall(folder)
    return host, path, folder


def test_a_host_without_python_runs_the_native_fmu(tmp_path):
    """A C host (``fmi_host.c``, compiled here) with a bare environment loads the native FMU: the
    shim starts the exporting environment's Python, the steps are the shim's own, and every output
    equals FMPy's (in this Python process) with the same inputs, to rounding."""
    import os
    import subprocess

    from .conftest import FmuInstance

    if nt.platform_folder() is None or nt.compiler() is None or nt.python_library() is None:
        pytest.skip("needs a C compiler, 64-bit Linux and a shared libpython")
    host, path, folder = _host_and_unzipped_native_fmu(tmp_path)
    fmu = FmuInstance(path)
    names = ["chassis.x", "chassis.roll", "tire_fl.fz", "driver.rack"]
    steps, h = 40, 0.01
    try:
        expected = []
        for k in range(steps):
            fmu.set(rack=0.02 * np.sin(0.05 * k), drive_torque=2000.0)
            fmu.fmu.doStep(k * h, h)
            expected.append(fmu.get(names))
        guid = fmu.md.guid
        vr = fmu.vr
    finally:
        fmu.close()
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp")}
    for name in ("NUMBA_CACHE_DIR", "PYTHONPATH"):  # PYTHONPATH: the offhighway under test, if not installed
        if name in os.environ:
            env[name] = os.environ[name]
    proc = subprocess.run(
        [
            str(host),
            str(folder / "binaries" / "linux64" / "OffhighwayRT.so"),
            (folder / "resources").as_uri(),
            guid,
            str(steps),
            str(h),
            str(vr["rack"]),
            str(vr["drive_torque"]),
            *(str(vr[n]) for n in names),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    got, ref = np.array([[float(v) for v in line.split(",")] for line in proc.stdout.split()]), np.array(expected)
    # the same compiled steps, to rounding: a process that compiles the kernels afresh and one that
    # loads them from numba's cache may fuse the RHS's products differently (a last-bit difference)
    assert got.shape == ref.shape
    for j, name in enumerate(names):
        assert np.max(np.abs(got[:, j] - ref[:, j])) <= 1e-9 * max(np.max(np.abs(ref[:, j])), 1.0), name
    assert f"steps: native {steps} forwarded 0" in proc.stderr


@pytest.mark.slow
def test_a_bare_host_unloads_python_cleanly_whatever_the_heap_layout(tmp_path):
    """The C host's run ends in a clean exit for every heap layout tried: the embedded interpreter's
    finalization (pythonfmu calls ``Py_FinalizeEx`` when the host unloads the FMU) once wrote into
    freed heap memory through SciPy's uarray module (:func:`offhighway.fmu.slave.hold_uarray_error`)
    and crashed the host after its steps for some layouts only.  The layout follows the hash seed
    (``PYTHONHASHSEED``) and, with address randomisation off (``setarch -R``), nothing else: on the
    machine this was found on, 8 of these 12 seeds crashed every time without the fix."""
    import os
    import shutil
    import subprocess

    from fmpy import read_model_description

    if nt.platform_folder() is None or nt.compiler() is None or nt.python_library() is None:
        pytest.skip("needs a C compiler, 64-bit Linux and a shared libpython")
    host, path, folder = _host_and_unzipped_native_fmu(tmp_path)
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cmd = [
        str(host),
        str(folder / "binaries" / "linux64" / "OffhighwayRT.so"),
        (folder / "resources").as_uri(),
        md.guid,
        "5",
        "0.01",
        str(vr["rack"]),
        str(vr["drive_torque"]),
        str(vr["chassis.x"]),
    ]
    setarch = shutil.which("setarch")
    if setarch is not None and subprocess.run([setarch, "-R", "true"], capture_output=True).returncode == 0:
        cmd = [setarch, "-R", *cmd]
    crashed = []
    for seed in range(12):
        env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp"), "PYTHONHASHSEED": str(seed)}
        for name in ("NUMBA_CACHE_DIR", "PYTHONPATH"):
            if name in os.environ:
                env[name] = os.environ[name]
        proc = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
        if proc.returncode != 0 or "steps: native 5 forwarded 0" not in proc.stderr:
            crashed.append((seed, proc.returncode, proc.stderr[-300:]))
    assert not crashed


def test_the_uarray_error_is_held_once_per_call():
    """:func:`~offhighway.fmu.slave.hold_uarray_error` takes exactly one reference to the type
    when SciPy's uarray module is loaded (what the embedded interpreter's finalization releases
    once too often)."""
    import sys

    import scipy.fft  # noqa: F401 -- loads the uarray extension module

    from offhighway.fmu import slave

    error = getattr(sys.modules[slave.UARRAY_MODULE], slave.UARRAY_ERROR)
    before = sys.getrefcount(error)
    assert slave.hold_uarray_error() is True
    assert sys.getrefcount(error) == before + 1


@pytest.fixture(scope="module")
def fmu_pair(tmp_path_factory):
    """The moose-road FMU with native steps and without (the shim in front, every call through Python)."""
    from offhighway.fmu import export

    if nt.platform_folder() is None or nt.compiler() is None:
        pytest.skip("the native shim needs a C compiler on 64-bit Linux")
    folder = tmp_path_factory.mktemp("pair")
    veh = oh.load_vehicle()
    return (
        export(veh, maneuver_road="moose", native=True, out=folder / "native.fmu"),
        export(veh, maneuver_road="moose", native=False, out=folder / "python.fmu"),
    )


def test_native_and_plain_fmus_answer_alike_through_refusals_and_a_failure(fmu_pair):
    """The same calls on both kinds, bad ones included: every output read, every status, bit for
    bit -- after a refused input the outputs are the last good ones, after a failed run too."""
    from fmpy.fmi1 import FMICallException

    from .conftest import FmuInstance

    native, plain = (FmuInstance(p) for p in fmu_pair)
    names = [v.name for v in native.md.modelVariables if v.causality == "output"]
    script = (
        [dict(drive_torque=3000.0)] * 3
        + [dict(brake_torque=float("nan"))]
        + [dict(brake_torque=0.0)] * 2
        + [dict(rack=0.5), dict(rack=0.01)]
        + [{"road__fl": -1.0, "road__fr": 1.0}, {"road__fl": 1.0, "road__fr": -1.0}]
        + [dict(rack=0.0)]
    )
    try:
        t = {id(native): 0.0, id(plain): 0.0}
        statuses = []
        for k, inputs in enumerate(script):
            answers = []
            for f in (native, plain):
                try:
                    f.set(**inputs)
                except FMICallException:  # after the run stopped: fmi2Error from either
                    assert "stopped" in f.messages[-1]
                read = f.get(names)  # the feedthrough read (refused inputs: last good)
                try:
                    f.fmu.doStep(t[id(f)], 0.01)
                    t[id(f)] += 0.01
                    status = "ok"
                except FMICallException as exc:
                    status = str(exc)
                answers.append((read, status, f.get(names)))
            assert answers[0] == answers[1], k
            statuses.append(answers[0][1])
        # the run failed (fmi2Discard) and the step after it was refused (fmi2Error: the run stopped)
        assert "discard" in statuses[-2] and statuses[-1].endswith("status 3 (error)."), statuses
        assert native.step_counts()[0] >= 5 and native.call_counts()[0] >= 10
    finally:
        native.close()
        plain.close()


def test_a_reset_native_fmu_steps_natively_again(fmu_pair):
    """fmi2Reset: pythonfmu builds a new slave, which attaches to the shim again: after the second
    initialization the steps are native and the outputs those of a fresh instance."""
    from .conftest import FmuInstance

    f, fresh = FmuInstance(fmu_pair[0]), FmuInstance(fmu_pair[0])
    names = ["chassis.x", "chassis.vx", "tire_fl.fz"]
    try:
        for k in range(3):
            f.set(drive_torque=2000.0)
            f.fmu.doStep(k * 0.01, 0.01)
        assert f.step_counts() == (3, 0)
        f.fmu.reset()
        f.fmu.setupExperiment(startTime=0.0)
        f.fmu.enterInitializationMode()
        f.fmu.exitInitializationMode()
        for k in range(3):
            for g in (f, fresh):
                g.set(drive_torque=1000.0)
                g.fmu.doStep(k * 0.01, 0.01)
            assert f.get(names) == fresh.get(names), k
        assert f.step_counts() == (6, 0)
    finally:
        f.close()
        fresh.close()
