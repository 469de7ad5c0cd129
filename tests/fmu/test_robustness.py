"""The FMU under a host's bad calls (a fuzz campaign's): refused parameter values, unknown value
references, doStep at a NaN time or over a huge step, calls out of the FMI state machine.  Each
is refused with a logged message (a native FMU: fmi2Error, or fmi2Discard for a step the model
cannot take; never fmi2Fatal), changes nothing, and the instance steps on as one that never saw
them.  Also: the model description as tools read it (units, initial unknowns), and the road
inputs wired to their own wheels."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

import offhighway as oh
from offhighway.fmu import native as nt

from .conftest import FmuInstance, _native_available, fmu_kind

HERE = Path(__file__).parent
OK, DISCARD, ERROR = 0, 2, 3


@pytest.fixture(scope="module")
def fmu3(tractor, tmp_path_factory):
    from offhighway.fmu import export

    if not _native_available():
        pytest.skip("an FMI 3.0 FMU needs the native shim (a C compiler on 64-bit Linux)")
    return export(tractor, maneuver_road="moose", fmi_version=3, out=tmp_path_factory.mktemp("robust3") / "t3.fmu")


def _unzipped(path, tmp_path):
    folder = tmp_path / "unzipped"
    with zipfile.ZipFile(path) as z:
        z.extractall(folder)
    return folder


def _ctypes_host(path, tmp_path, version):
    """The ctypes host (``ctypes_host.py``) on the FMU ``path``, in its own process."""
    from fmpy import read_model_description

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = _unzipped(path, tmp_path)
    if version == 3:
        binary, resources = folder / "binaries" / "x86_64-linux" / "OffhighwayRT.so", f"{folder / 'resources'}/"
    else:
        binary, resources = folder / "binaries" / "linux64" / "OffhighwayRT.so", (folder / "resources").as_uri()
    proc = subprocess.run(
        [sys.executable, str(HERE / "ctypes_host.py"), str(binary), resources, md.guid, str(version), json.dumps(vr)],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert proc.returncode == 0, (proc.returncode, proc.stdout[-2000:], proc.stderr[-3000:])
    return json.loads(proc.stdout)


#: the statuses a native FMU answers the ctypes host's calls with, in order (the good sequence's
#: 5 steps of set, step, get in between)
NATIVE_STATUSES = (
    [ERROR] * 3  # masses.m_sp = -1, -2, -3: out of bounds
    + [ERROR, ERROR, ERROR]  # setReal / getReal of 0xFFFFFFFF; setReal of an output
    + [OK, OK]  # a good m_sp, exitInitializationMode
    + [ERROR]  # enterInitializationMode again
    + [ERROR] * 6  # doStep at NaN, over 1e300 s, 1e5 s, -h, NaN, at the wrong time
    + [ERROR]  # a parameter after initialization
    + [OK] * 15  # the good sequence
    + [OK, ERROR, ERROR, OK, ERROR]  # terminate; doStep, setReal after it; getReal; terminate again
)


def _check_ctypes_host(result, shim: bool, first: int) -> None:
    """The ctypes host's calls after the first ``first`` (the setup, all OK): each refusal has its
    status and one logged error message; the good sequence after them gives, to the bit, the
    outputs of an instance that made only the good calls."""
    assert [c[1] for c in result["calls"][:first]] == [OK] * first
    names = [c[0] for c in result["calls"][first:]]
    statuses = [c[1] for c in result["calls"][first:]]
    if shim:  # native steps or not, the shim answers each refusal's status
        assert statuses == NATIVE_STATUSES, list(zip(names, statuses))
    else:
        # pythonfmu's binary alone answers a refused step with fmi2Discard and any other refused
        # call with fmi2OK; never fmi2Fatal, and the refusals are logged all the same
        expected = [DISCARD if s == ERROR and n.startswith("doStep") else OK for n, s in zip(names, NATIVE_STATUSES)]
        assert statuses == expected, list(zip(names, statuses))
    errors = [m for s, m in result["messages"] if s == ERROR]
    assert len(errors) == NATIVE_STATUSES.count(ERROR), errors
    for words in (
        "masses.m_sp = -3.0",
        "value reference 4294967295",
        "chassis.x is an output",
        "enterInitializationMode",
        "t = nan",
        "1e+300 s",
        "100000.0 s",
        "fixed after initialization",
        "doStep is not allowed after terminate",
        "setReal is not allowed after terminate",
    ):
        assert any(words in m for m in errors), (words, errors)
    assert not any(s == 4 for s, _m in result["messages"])
    assert result["outputs"] == result["reference"]
    x = [row[0] for row in result["outputs"]]
    assert all(b != a for a, b in zip(x, x[1:]))  # the good steps do move the vehicle


@pytest.mark.slow
def test_refused_calls_leave_the_fmi2_instance_usable(moose_fmu, tmp_path):
    """The ctypes host's sequence on the FMI 2.0 FMU, native steps and Python steps (before, the
    third refused setReal crashed the host in pythonfmu's error path)."""
    _check_ctypes_host(_ctypes_host(moose_fmu, tmp_path, 2), fmu_kind(moose_fmu) != "plain", 2)


@pytest.mark.slow
def test_refused_calls_leave_the_plain_fmi2_instance_usable(plain_fmu, tmp_path):
    """The same on pythonfmu's binary alone (no compiler at export): the refusals are logged and
    answered fmi2OK (a step fmi2Discard), never fmi2Fatal, and the good sequence is unchanged."""
    _check_ctypes_host(_ctypes_host(plain_fmu, tmp_path, 2), False, 2)


@pytest.mark.slow
def test_refused_calls_leave_the_fmi3_instance_usable(fmu3, tmp_path):
    _check_ctypes_host(_ctypes_host(fmu3, tmp_path, 3), True, 1)


@pytest.mark.slow
def test_a_c_host_without_python_survives_the_refusals(moose_fmu, tmp_path):
    """A C host (``fmi_robust_host.c``, compiled here) with a bare environment: three refused
    setReal of masses.m_sp, an unknown value reference, doStep at NaN and over huge steps, each
    fmi2Error (the process lives: before, the third refusal crashed it in pythonfmu's error path);
    then the good steps equal a clean instance's, and calls after terminate are fmi2Error."""
    if fmu_kind(moose_fmu) == "plain":
        pytest.skip("pythonfmu's binary alone needs a host with Python")
    if nt.compiler() is None or nt.python_library() is None:
        pytest.skip("needs a C compiler and a shared libpython")
    from fmpy import read_model_description

    host = tmp_path / "host"
    subprocess.run([nt.compiler(), "-O2", "-o", str(host), str(HERE / "fmi_robust_host.c"), "-ldl", "-lm"], check=True)
    md = read_model_description(str(moose_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = _unzipped(moose_fmu, tmp_path)
    env = {"PATH": "/usr/bin:/bin", "HOME": os.environ.get("HOME", "/tmp")}
    for name in ("NUMBA_CACHE_DIR", "PYTHONPATH"):  # PYTHONPATH: the offhighway under test, if not installed
        if name in os.environ:
            env[name] = os.environ[name]
    proc = subprocess.run(
        [
            str(host),
            str(folder / "binaries" / "linux64" / "OffhighwayRT.so"),
            (folder / "resources").as_uri(),
            md.guid,
            *(str(vr[n]) for n in ("masses.m_sp", "drive_torque", "rack", "chassis.x", "tire_fl.fz")),
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=900,
    )
    assert proc.returncode == 0, (proc.returncode, proc.stderr[-3000:])
    lines = proc.stdout.splitlines()
    status = [(ln.split()[1], int(ln.split()[2])) for ln in lines if ln.startswith("status ")]
    expected = (
        [("setupExperiment", OK), ("enterInitializationMode", OK)]
        + [(f"setReal_m_sp_{v}", ERROR) for v in (-1, -2, -3)]
        + [
            ("setReal_0xFFFFFFFF", ERROR),
            ("setReal_m_sp_4600", OK),
            ("exitInitializationMode", OK),
            ("enterInitializationMode_again", ERROR),
            ("doStep_t_NaN", ERROR),
            ("doStep_dt_1e300", ERROR),
            ("doStep_dt_1e5", ERROR),
        ]
        + [("setReal_inputs", OK), ("doStep", OK), ("getReal", OK)] * 5
        + [("terminate", OK), ("doStep_after_terminate", ERROR), ("setReal_after_terminate", ERROR)]
    )
    assert status == expected
    out = [ln.split()[1:] for ln in lines if ln.startswith("out ")]
    ref = [ln.split()[1:] for ln in lines if ln.startswith("ref ")]
    assert len(out) == 5 and out == ref
    assert "masses.m_sp = -3.0" in proc.stderr and "value reference 4294967295" in proc.stderr


# ---------------------------------------------------------------------- the model description
def _description(path) -> ET.Element:
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


#: SI base-unit exponents of units, written out by hand (kg, m, s, rad)
HAND_UNITS = {
    "N": {"kg": 1, "m": 1, "s": -2},
    "N*m": {"kg": 1, "m": 2, "s": -2},
    "m/s^2": {"m": 1, "s": -2},
    "rad/s": {"rad": 1, "s": -1},
    "N/m": {"kg": 1, "s": -2},
    "N*s/m": {"kg": 1, "s": -1},
    "1": {},
}


def _check_description(root, version):
    units = {u.get("name"): u for u in root.find("UnitDefinitions").findall("Unit")}
    for name, exps in HAND_UNITS.items():
        if name in units:
            base = units[name].find("BaseUnit")
            assert {k: int(v) for k, v in base.attrib.items()} == exps, name
    deg = units["rad"].find("DisplayUnit")
    assert deg.get("name") == "deg" and float(deg.get("factor")) == pytest.approx(180.0 / math.pi, rel=1e-15)
    if version == 2:
        variables = [
            (sv.get("name"), sv.get("causality"), sv.get("initial"), sv.find("Real"))
            for sv in root.find("ModelVariables").findall("ScalarVariable")
        ]
        index = {i + 1: v[0] for i, v in enumerate(variables)}
        unknowns = [index[int(u.get("index"))] for u in root.find("ModelStructure/InitialUnknowns")]
    else:
        variables = [
            (fv.get("name"), fv.get("causality"), fv.get("initial"), fv)
            for fv in root.find("ModelVariables").findall("Float64")
        ]
        vr = {fv.get("valueReference"): fv.get("name") for fv in root.find("ModelVariables")}
        unknowns = [vr[u.get("valueReference")] for u in root.find("ModelStructure").findall("InitialUnknown")]
    outputs = [name for name, causality, _i, _r in variables if causality == "output"]
    assert outputs and unknowns == outputs
    for name, causality, initial, real in variables:
        assert real.get("unit") in units, name
        if causality == "output":
            assert initial == "calculated" and real.get("start") is None, name
        if real.get("displayUnit") is not None:
            assert real.get("displayUnit") in {d.get("name") for d in units[real.get("unit")].findall("DisplayUnit")}
    by_name = {name: real for name, _c, _i, real in variables}
    assert by_name["tire_fl.fz"].get("unit") == "N" and by_name["chassis.roll"].get("displayUnit") == "deg"
    assert by_name["drive_torque"].get("unit") == "N*m" and by_name["tire.front.LMUY"].get("unit") == "1"


def test_model_description_declares_units_and_initial_unknowns(moose_fmu):
    """Every variable has a unit of the UnitDefinitions (base units as written out by hand), the
    outputs are initial="calculated" without a start and are the InitialUnknowns; FMPy's
    validation and its reading of the model structure agree."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    _check_description(_description(moose_fmu), 2)
    assert validate_fmu(str(moose_fmu)) == []
    md = read_model_description(str(moose_fmu))
    assert [u.variable.name for u in md.initialUnknowns] == [o.variable.name for o in md.outputs]


def test_fmi3_model_description_declares_units_and_initial_unknowns(fmu3):
    from fmpy.validation import validate_fmu

    root = _description(fmu3)
    _check_description(root, 3)
    time = [v for v in root.find("ModelVariables") if v.get("name") == "time"][0]
    assert time.get("unit") == "s"
    assert validate_fmu(str(fmu3)) == []


def test_outputs_after_initialization_are_the_prepared_run(moose_fmu, tractor):
    """With no start in the description, the outputs read after exitInitializationMode are the
    run's state at t = 0: the tyres carry the vehicle's weight (their vertical loads sum to m g
    within the static solve's tolerance)."""
    fmu = FmuInstance(moose_fmu)
    try:
        fz = fmu.get([f"tire_{w}.fz" for w in ("fl", "fr", "rl", "rr")])
    finally:
        fmu.close()
    assert sum(fz) == pytest.approx(tractor.total_mass * 9.81, rel=0.01)


# ---------------------------------------------------------------------- road inputs
def test_road_inputs_reach_their_own_wheels_bit_for_bit(moose_fmu, tractor):
    """road.fl ... road.rr, each a different signal, through the FMU equal a host run of the
    real-time model given the same heights in the order fl, fr, rl, rr (every output, to the bit);
    and in that host run each height lifts its own wheel: a road raised under one wheel lifts that
    wheel's centre more than any other's.  A swapped wiring fails one or the other."""
    from offhighway.fmu.road import host_maneuver
    from offhighway.realtime.outputs import COLUMN
    from offhighway.realtime.run import RealtimeRun, prepare

    wheels = ("fl", "fr", "rl", "rr")
    h, n = oh.realtime.DEFAULT_STEP, 40
    man = host_maneuver(tractor, {"kind": "maneuver", "name": "moose"})
    setup = prepare(tractor, man)
    run = RealtimeRun(tractor, man, step=h, setup=setup, inputs="host")
    fmu = FmuInstance(moose_fmu)
    names = [v.name for v in fmu.md.modelVariables if v.causality == "output"]
    cols = [COLUMN[c] for c in names]
    try:
        for k in range(n):
            road = [0.004 * (i + 1) * math.sin(0.2 * k + i) for i in range(4)]
            fmu.set(drive_torque=1500.0, **{f"road__{w}": r for w, r in zip(wheels, road)})
            fmu.fmu.doStep(k * h, h)
            row = run.host_step(run.host_vector(0.0, 1500.0, 0.0, road, hold=h), 1)
            assert fmu.get(names) == row[cols].tolist(), k
    finally:
        fmu.close()
    z = [COLUMN[f"wheel_{w}.center.z"] for w in wheels]
    flat = RealtimeRun(tractor, man, step=h, setup=setup, inputs="host")
    for k in range(30):
        flat.host_step(flat.host_vector(0.0, 0.0, 0.0, [0.0] * 4, hold=h), 1)
    base = flat.outputs()[z]
    for i, w in enumerate(wheels):
        raised = RealtimeRun(tractor, man, step=h, setup=setup, inputs="host")
        for k in range(30):
            road = [0.0] * 4
            road[i] = 0.03 * min(1.0, (k + 1) / 10)  # ramped up over 0.1 s, then held
            raised.host_step(raised.host_vector(0.0, 0.0, 0.0, road, hold=h), 1)
        lift = raised.outputs()[z] - base
        assert int(np.argmax(lift)) == i and lift[i] > 0.015, (w, lift)
