"""The exported FMU: valid for FMPy, reproduces ``oh.simulate`` from the driver's recorded inputs,
refuses bad inputs, parameters and communication steps with a logged message."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh

from .conftest import DURATION, FmuInstance, fmu_kind

#: the channels that depend on the inputs at the same instant (direct feedthrough): the driver's
#: torques and, through them, the accelerations
FEEDTHROUGH = (
    "driver.drive_torque",
    "driver.brake_torque",
    "chassis.ax",
    "chassis.ay",
    "chassis.az",
    "seat.ax",
    "seat.ay",
    "seat.az",
)


def _expect_steps(fmu, path, native: int, forwarded: int) -> None:
    """The native FMU took ``native`` communication steps itself and forwarded ``forwarded`` to
    Python; a ``python`` FMU's shim forwarded them all; a plain FMU has no shim to ask."""
    kind = fmu_kind(path)
    if kind == "native":
        assert fmu.step_counts() == (native, forwarded)
    elif kind == "python":
        assert fmu.step_counts() == (0, native + forwarded)
    else:
        assert fmu.step_counts() is None


def _rel_error(a, b):
    """The largest difference relative to the channel's largest value, or to one SI unit
    for a channel that is zero but for rounding (a lateral position of 1e-14 m): the FMU's
    compiled step is its own copy of the right-hand side, equal to the offline run's to rounding."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / max(float(np.max(np.abs(b))), 1.0))


def test_fmpy_validation_finds_no_problem(moose_fmu):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(moose_fmu)) == []


def test_model_description(moose_fmu, tractor):
    from fmpy import read_model_description

    md = read_model_description(str(moose_fmu))
    by_name = {v.name: v for v in md.modelVariables}
    assert md.coSimulation.modelIdentifier == "OffhighwayRT"
    assert md.defaultExperiment.stepSize == "0.01" or float(md.defaultExperiment.stepSize) == 0.01
    for name in ("rack", "steering_angle", "drive_torque", "brake_torque", "road.fl", "road.rr"):
        assert by_name[name].causality == "input"
    assert float(by_name["rack"].max) == tractor.steering.stroke
    assert by_name["masses.m_sp"].causality == "parameter" and float(by_name["masses.m_sp"].start) == 4490.0
    assert by_name["tire.front.LMUY"].causality == "parameter"
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    assert "chassis.roll" in outputs and "tire_fl.fz" in outputs and "driver.speed_target" not in outputs


def test_simulate_fmu_reproduces_oh_simulate(moose_fmu, moose_record):
    """FMPy's simulate_fmu fed the driver's commands reproduces the moose run: every state channel
    exactly; the feedthrough channels are sampled by simulate_fmu after the step and before the
    next input (so they carry the previous step's torques: checked one sample shifted)."""
    from fmpy import simulate_fmu

    res, cmds = moose_record
    h = oh.realtime.DEFAULT_STEP
    n = len(cmds)
    sig = np.zeros(n, dtype=[("time", float), ("rack", float), ("drive_torque", float), ("brake_torque", float)])
    sig["time"] = np.arange(n) * h
    sig["rack"], sig["drive_torque"], sig["brake_torque"] = cmds.T
    names = [c for c in res.channels if c != "driver.speed_target"]
    out = simulate_fmu(str(moose_fmu), stop_time=n * h, output_interval=h, input=sig, output=names)
    assert out["time"][-1] == pytest.approx(DURATION)
    m = min(len(out), len(res.t))
    for c in names:
        if c in FEEDTHROUGH:
            continue
        assert _rel_error(out[c][:m], res[c][:m]) <= 1e-9, c
    # a torque recorded at t_k is the one held over the step that ended there
    assert _rel_error(out["driver.drive_torque"][1:m], res["driver.drive_torque"][: m - 1]) <= 1e-9


def test_fmi_steps_reproduce_every_channel(moose_fmu, moose_record):
    """Set the inputs, read the outputs, step: at each communication point the outputs are
    ``oh.simulate``'s at that time, feedthrough channels included."""
    res, cmds = moose_record
    h = oh.realtime.DEFAULT_STEP
    names = [c for c in res.channels if c != "driver.speed_target"]
    fmu = FmuInstance(moose_fmu)
    try:
        got = np.zeros((len(cmds), len(names)))
        for k, (rack, drive, brake) in enumerate(cmds):
            fmu.set(rack=rack, drive_torque=drive, brake_torque=brake)
            got[k] = fmu.get(names)
            fmu.fmu.doStep(k * h, h)
        _expect_steps(fmu, moose_fmu, len(cmds), 0)
        if "native" in moose_fmu.name:  # every set and get answered by the shim too
            assert fmu.call_counts() == (len(cmds), len(cmds))
    finally:
        fmu.close()
    for j, c in enumerate(names):
        assert _rel_error(got[:, j], res[c][: len(cmds)]) <= 1e-9, c


def _refused(fmu, t, dt, *words, status="discard"):
    """``doStep(t, dt)`` is refused with a logged message holding ``words``: with ``status``
    (``"error"`` for a bad argument or a call out of state, ``"discard"`` for a step the model
    cannot take) from a native FMU, with fmi2Discard from pythonfmu's binary alone (a plain FMU:
    it answers a refused step with nothing else)."""
    from fmpy.fmi1 import FMICallException

    native = fmu.step_counts() is not None
    with pytest.raises(FMICallException, match=status if native else "discard"):
        fmu.fmu.doStep(t, dt)
    assert any(all(w in m for w in words) for m in fmu.messages), fmu.messages


def test_bad_communication_step_and_input_are_refused_with_a_message(moose_fmu):
    fmu = FmuInstance(moose_fmu)
    try:
        before = fmu.get(["chassis.x"])
        _refused(fmu, 0.0, 0.015, "0.015", "whole number of model steps", status="error")
        assert fmu.get(["chassis.x"]) == before
        fmu.set(rack=0.5)  # beyond the +-0.12 m stroke
        _refused(fmu, 0.0, 0.01, "input rack = 0.5", "outside")
        fmu.set(rack=0.0, brake_torque=float("nan"))
        _refused(fmu, 0.0, 0.01, "input brake_torque = nan")
        fmu.set(brake_torque=0.0, steering_angle=2.0)  # 2 rad of road-wheel angle: beyond the stroke
        _refused(fmu, 0.0, 0.01, "beyond the stroke")
        fmu.set(steering_angle=0.0)
        _refused(fmu, 0.05, 0.01, "communication points must follow each other", status="error")
        fmu.fmu.doStep(0.0, 0.02)  # two model steps: accepted
        assert fmu.get(["chassis.x"]) != before
        _expect_steps(fmu, moose_fmu, 1, 5)  # each refusal is Python's
    finally:
        fmu.close()


def test_bad_parameter_is_refused_with_a_message(moose_fmu):
    """A parameter outside its range: setReal is refused after logging the parameter, the value
    and the valid range (a native FMU answers fmi2Error; pythonfmu's binary alone can answer only
    fmi2OK) and the value is not taken: the instance initializes with the default."""
    from fmpy.fmi1 import FMICallException

    messages = []
    if fmu_kind(moose_fmu) != "plain":  # the shim answers the refusal's status
        with pytest.raises(FMICallException, match=r"fmi2SetReal failed with status 3 \(error\)"):
            FmuInstance(moose_fmu, start_values={"masses.m_sp": -5.0}, messages=messages)
    else:
        fmu = FmuInstance(moose_fmu, start_values={"masses.m_sp": -5.0}, messages=messages)
        try:
            assert fmu.get(["masses.m_sp"]) == [4490.0]
        finally:
            fmu.close()
    assert any("masses.m_sp = -5.0" in m and "[100, 1e+06] kg" in m for m in messages), messages


def test_parameters_take_effect_at_initialization(moose_fmu):
    """A heavier chassis sits lower: the parameter re-prepares the run."""
    base = FmuInstance(moose_fmu)
    heavy = FmuInstance(moose_fmu, start_values={"masses.m_sp": 5500.0, "tire.front.LMUY": 0.8})
    try:
        z0, z1 = base.get(["chassis.z"])[0], heavy.get(["chassis.z"])[0]
        assert z1 < z0 - 1e-3
    finally:
        base.close()
        heavy.close()


def test_cli_export_on_a_road_spec(tmp_path, capsys):
    """``offhighway fmu export --road SPEC``: a valid FMU of a generated road, written atomically;
    a bad channel is refused by the library call with a typed error and nothing written."""
    from fmpy.validation import validate_fmu

    from offhighway.cli import main
    from offhighway.errors import InvalidValueError
    from offhighway.fmu import export

    out = tmp_path / "flat.fmu"
    assert (
        main(
            [
                "fmu",
                "export",
                "--road",
                "flat",
                "--road-length",
                "40",
                "--outputs",
                "chassis.z,tire_fl.fz",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "2 outputs" in capsys.readouterr().out
    assert validate_fmu(str(out)) == []
    with pytest.raises(InvalidValueError, match="strut_fl.force"):
        export(None, outputs=["strut_fl.force"], out=tmp_path / "no.fmu")  # a vehicle without struts
    with pytest.raises(InvalidValueError, match="maneuver"):
        export(None, road="flat", maneuver_road="moose", out=tmp_path / "no.fmu")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flat.fmu"]


def test_a_failed_run_is_reported_once_and_stops_the_fmu(moose_fmu):
    """Road heights of +-1 m swapped every step throw a wheel past its K&C tables within two
    steps: that step is refused with the run's own message (the time and the wheel), and every
    later one as a stopped run; a native FMU hands the failed step to Python to report."""
    from fmpy.fmi1 import FMICallException

    fmu = FmuInstance(moose_fmu)
    try:
        fmu.set(**{"road__fl": -1.0, "road__fr": 1.0})
        fmu.fmu.doStep(0.0, 0.01)
        fmu.set(**{"road__fl": 1.0, "road__fr": -1.0})
        with pytest.raises(FMICallException, match="discard"):
            fmu.fmu.doStep(0.01, 0.01)
        assert "left the K&C tables' range" in fmu.messages[-1] and "t = 0.0100 s" in fmu.messages[-1]
        _refused(fmu, 0.02, 0.01, "doStep after the run stopped", status="error")
        _expect_steps(fmu, moose_fmu, 1, 2)
    finally:
        fmu.close()


def test_an_mf6_tyre_pressure_is_an_fmu_parameter(tmp_path):
    """An FMU of the tractor on MF 6.1 tyres has ``tires.front_pressure`` (its file's INFLPRES by
    default); 120 kPa at initialization makes the front tyres softer (PFZ1 = 0.7): the chassis
    starts lower."""
    from pathlib import Path

    from fmpy import read_model_description

    from offhighway.fmu import export
    from offhighway.vehicle.changes import with_changes
    from offhighway.vehicle.loader import default_vehicle_path, vehicle_from_dict

    data_dir = Path(__file__).resolve().parents[1] / "data" / "tir"
    data = with_changes(
        oh.load_vehicle().raw,
        {
            "tires.front": str(data_dir / "mf61_front_540_65R28.tir"),
            "tires.rear": str(data_dir / "mf61_rear_650_65R38.tir"),
        },
    )
    veh = vehicle_from_dict(data, source="tractor on MF 6.1 tyres", base_dir=default_vehicle_path().parent)
    path = export(veh, maneuver_road="moose", out=tmp_path / "mf61.fmu")
    by_name = {v.name: v for v in read_model_description(str(path)).modelVariables}
    assert float(by_name["tires.front_pressure"].start) == 160000.0 and by_name["tires.rear_pressure"]
    base, soft = FmuInstance(path), FmuInstance(path, start_values={"tires.front_pressure": 1.2e5})
    try:
        assert soft.get(["chassis.z"])[0] < base.get(["chassis.z"])[0] - 1e-3
    finally:
        base.close()
        soft.close()
