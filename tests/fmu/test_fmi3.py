"""The FMI 3.0 co-simulation FMU (``export(..., fmi_version=3)``): valid for FMPy, the FMI 2.0
FMU's variables as ``Float64`` plus ``time``, reproduces ``oh.simulate`` from the driver's
recorded inputs through FMI 3.0 calls, and refuses what the FMI 2.0 FMU refuses."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh
from offhighway.errors import InvalidValueError

from .conftest import DURATION, FORWARDED_STEPS, NATIVE_STEPS, _native_available, native_counts

pytestmark = pytest.mark.skipif(
    not _native_available(), reason="an FMI 3.0 FMU needs the native shim (a C compiler on 64-bit Linux)"
)


@pytest.fixture(scope="module")
def fmu3(tractor, tmp_path_factory):
    from offhighway.fmu import export

    return export(tractor, maneuver_road="moose", fmi_version=3, out=tmp_path_factory.mktemp("fmi3") / "t3.fmu")


class Fmu3:
    """One FMI 3.0 instance through FMPy, its log messages collected."""

    def __init__(self, path):
        from fmpy import extract, read_model_description
        from fmpy.fmi3 import FMU3Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages: list[str] = []

        def log(env, status, category, message):
            self.messages.append(message.decode(errors="replace"))

        self.fmu = FMU3Slave(
            guid=self.md.guid,
            unzipDirectory=extract(str(path)),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="fmi3",
        )
        self.fmu.instantiate(logMessage=log, loggingOn=True)
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()

    def get(self, names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def counts(self):
        """``(native, forwarded)`` communication steps of the shim."""
        return native_counts(self.fmu, NATIVE_STEPS, FORWARDED_STEPS)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def test_fmpy_validates_the_fmi3_fmu_and_it_has_the_fmi2_variables(fmu3, moose_fmu):
    import zipfile

    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu3)) == []
    md3, md2 = read_model_description(str(fmu3)), read_model_description(str(moose_fmu))
    assert md3.fmiVersion == "3.0" and md3.coSimulation.modelIdentifier == "OffhighwayRT"
    v2 = {v.name: (v.valueReference, v.causality, v.variability) for v in md2.modelVariables}
    v3 = {v.name: (v.valueReference, v.causality, v.variability) for v in md3.modelVariables}
    time = v3.pop("time")
    assert v3 == v2 and time[1] == "independent" and time[0] == 1 + max(vr for vr, _c, _v in v2.values())
    assert all(v.type == "Float64" for v in md3.modelVariables)
    assert [o.variable.name for o in md3.outputs] == [v.name for v in md2.modelVariables if v.causality == "output"]
    with zipfile.ZipFile(fmu3) as z:
        binaries = sorted(n for n in z.namelist() if n.startswith("binaries/"))
    assert binaries == ["binaries/x86_64-linux/OffhighwayRT.so", "binaries/x86_64-linux/OffhighwayRT_python.so"]


def test_fmi3_steps_reproduce_every_channel(fmu3, moose_record):
    """Set the inputs, read, step through FMI 3.0: the outputs are ``oh.simulate``'s at each time,
    ``time`` the communication point, every step the shim's own."""
    res, cmds = moose_record
    h = oh.realtime.DEFAULT_STEP
    names = [c for c in res.channels if c != "driver.speed_target"]
    f = Fmu3(fmu3)
    try:
        vin = [f.vr["rack"], f.vr["drive_torque"], f.vr["brake_torque"]]
        got = np.zeros((len(cmds), len(names)))
        for k, cmd in enumerate(cmds):
            f.fmu.setFloat64(vin, list(cmd))
            got[k] = f.get(names)
            assert f.get(["time"])[0] == pytest.approx(k * h, abs=1e-12)
            event, terminate, early, last = f.fmu.doStep(k * h, h)
            assert not (event or terminate or early) and last == pytest.approx((k + 1) * h)
        assert f.counts() == (len(cmds), 0)
    finally:
        f.close()
    for j, c in enumerate(names):
        ref = res[c][: len(cmds)]
        assert np.max(np.abs(got[:, j] - ref)) <= 1e-9 * max(np.max(np.abs(ref)), 1.0), c  # to rounding
    assert len(cmds) * h == pytest.approx(DURATION, abs=h)


def test_fmi3_refusals_are_logged_and_answered(fmu3):
    from fmpy.fmi1 import FMICallException

    f = Fmu3(fmu3)
    try:
        with pytest.raises(FMICallException, match="error"):  # a bad argument
            f.fmu.doStep(0.0, 0.015)
        assert "whole number of model steps" in f.messages[-1]
        f.fmu.setFloat64([f.vr["rack"]], [0.5])
        with pytest.raises(FMICallException, match="discard"):
            f.fmu.doStep(0.0, 0.01)
        assert "input rack = 0.5" in f.messages[-1]
        with pytest.raises(FMICallException):
            f.fmu.setFloat64([f.vr["time"]], [1.0])
        assert "time is not settable" in f.messages[-1]
        f.fmu.setFloat64([f.vr["rack"]], [0.0])
        f.fmu.doStep(0.0, 0.02)
        assert f.get(["time"]) == [pytest.approx(0.02)] and f.counts() == (1, 2)
    finally:
        f.close()


def test_fmi3_needs_the_native_shim(tmp_path):
    from offhighway.fmu import export

    with pytest.raises(InvalidValueError, match="native"):
        export(None, fmi_version=3, native=False, out=tmp_path / "x.fmu")
    with pytest.raises(InvalidValueError, match="fmi_version"):
        export(None, fmi_version=4, out=tmp_path / "x.fmu")
    assert list(tmp_path.iterdir()) == []


def test_cli_exports_an_fmi3_fmu(tmp_path, capsys):
    from fmpy.validation import validate_fmu

    from offhighway.cli import main

    out = tmp_path / "flat3.fmu"
    assert (
        main(
            [
                "fmu",
                "export",
                "--road",
                "flat",
                "--road-length",
                "40",
                "--fmi-version",
                "3",
                "--outputs",
                "chassis.z",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert "FMI 3.0 co-simulation (native shim)" in capsys.readouterr().out
    assert validate_fmu(str(out)) == []
