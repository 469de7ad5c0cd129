"""The FMI status a refused call is answered with, by the kind of FMU: with the shim in front of
pythonfmu's binary (native steps or not) fmi2Error, or fmi2Discard for a step the model cannot
take; pythonfmu's binary alone (no C compiler at export) can answer a Python call only with
fmi2OK (a refused step: fmi2Discard).  Never fmi2Fatal, and the instance stays usable: a good
sequence after the refusals gives, to the bit, the outputs of an instance that made only the good
calls.  Also: the embedded config read bounded (a deep or oversized one is a typed error, the
instantiation fails with it and the process lives)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from offhighway.errors import FileFormatError

from .conftest import fmu_kind

OK, DISCARD, ERROR, FATAL = 0, 2, 3, 4
#: the good sequence: (rack [m], drive torque [N*m]) per 10 ms communication step
GOOD = [(0.0, 2000.0), (0.01, 2500.0), (0.02, 3000.0), (0.0, 0.0)]
OUTPUTS = ("chassis.x", "chassis.vx", "chassis.roll", "tire_fl.fz", "tire_rr.fz")


class Host:
    """One FMU through FMPy's FMI 2.0 API, each call's status recorded (not raised) with the
    status of every logged message."""

    def __init__(self, path):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (
            FMU2Slave,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            calloc,
            free,
        )

        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.messages: list[tuple[int, str]] = []

        def logger(env, name, status, category, message):
            self.messages.append((int(status), message.decode(errors="replace")))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb = cb
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=extract(str(path)),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="status",
        )
        self.fmu.instantiate(callbacks=cb, loggingOn=True)

    def status(self, name, *args) -> int:
        """The FMI status of ``self.fmu.<name>(*args)``."""
        from fmpy.fmi1 import FMICallException

        try:
            getattr(self.fmu, name)(*args)
        except FMICallException as exc:
            return int(re.search(r"status (\d)", str(exc)).group(1))
        return OK

    def good_sequence(self) -> list[list[float]]:
        """Initialize, then :data:`GOOD`'s steps; the :data:`OUTPUTS` after each."""
        assert self.status("exitInitializationMode") == OK
        out = []
        for k, (rack, drive) in enumerate(GOOD):
            assert self.status("setReal", [self.vr["rack"], self.vr["drive_torque"]], [rack, drive]) == OK
            assert self.status("doStep", k * 0.01, 0.01) == OK
            out.append(self.fmu.getReal([self.vr[n] for n in OUTPUTS]))
        return out

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def _refusals_then_good(path):
    """``(statuses, messages, outputs, reference)``: three refused setReal of ``masses.m_sp``
    (-1, -2, -3 kg) and one of the value reference 0xFFFFFFFF in initialization mode, a doStep
    before initialization ends, then the good sequence; ``reference``: a clean instance's."""
    bad, clean = Host(path), Host(path)
    try:
        for h in (bad, clean):
            assert h.status("setupExperiment", False, 0.0, 0.0) == OK
            assert h.status("enterInitializationMode") == OK
        statuses = [bad.status("setReal", [bad.vr["masses.m_sp"]], [v]) for v in (-1.0, -2.0, -3.0)]
        statuses.append(bad.status("setReal", [0xFFFFFFFF], [1.0]))
        statuses.append(bad.status("doStep", 0.0, 0.01))
        outputs, reference = bad.good_sequence(), clean.good_sequence()
        return statuses, bad.messages, outputs, reference
    finally:
        bad.close()
        clean.close()


def _check(path, expected):
    statuses, messages, outputs, reference = _refusals_then_good(path)
    assert statuses == expected
    assert outputs == reference  # to the bit: the refusals changed nothing
    assert outputs[-1][0] != outputs[0][0]  # and the good steps moved the vehicle
    errors = [m for s, m in messages if s == ERROR]
    for words in (
        "masses.m_sp = -1.0",
        "masses.m_sp = -3.0",
        "value reference 4294967295",
        "doStep is not allowed in initialization mode",
    ):
        assert any(words in m for m in errors), (words, errors)
    assert not any(s == FATAL for s, _m in messages)


def test_refusals_are_fmi2_error_with_the_shim_native_steps_or_not(moose_fmu):
    """native=True and native=False alike (the shim in front of both): fmi2Error for each
    refusal; the instance initializes and steps as a clean one."""
    if fmu_kind(moose_fmu) == "plain":
        pytest.skip("no C compiler: the shim cannot be built")
    _check(moose_fmu, [ERROR] * 5)


def test_refusals_of_a_plain_fmu_are_logged_and_answered_ok(plain_fmu):
    """pythonfmu's binary alone (exported without a C compiler, with a RuntimeWarning): each
    refusal logged at status error and answered fmi2OK, a refused step fmi2Discard."""
    with zipfile.ZipFile(plain_fmu) as z:
        assert not any(n.endswith("_python.so") for n in z.namelist())  # no shim
    _check(plain_fmu, [OK] * 4 + [DISCARD])


def test_native_false_keeps_every_step_in_python(moose_fmu):
    """native=False: the shim forwards every call (its counters: no step of its own)."""
    if fmu_kind(moose_fmu) != "python":
        pytest.skip("the native=False FMU with the shim")
    from .conftest import FmuInstance

    f = FmuInstance(moose_fmu)
    try:
        for k in range(3):
            f.set(drive_torque=1000.0)
            f.fmu.doStep(k * 0.01, 0.01)
        assert f.step_counts() == (0, 3) and f.call_counts() == (0, 0)
    finally:
        f.close()


# ---------------------------------------------------------------------- the embedded config
def _resources(tmp_path, text: str | bytes) -> Path:
    folder = tmp_path / "resources"
    data = folder / "offhighway_fmu"
    data.mkdir(parents=True)
    (data / "config.json").write_bytes(text.encode() if isinstance(text, str) else text)
    return folder


@pytest.mark.parametrize(
    "text, words",
    [
        ("[" * 100_000 + "]" * 100_000, "nested too deeply"),
        ('{"a": ' * 40 + "1" + "}" * 40, "nested too deeply"),
        (" " * (4 * 1024 * 1024 + 1) + "{}", "too large for a config file"),
        (b'{"format": "\xff"}', "not UTF-8"),
        ("{", "not JSON"),
        ("[1]", "expected a JSON object"),
    ],
)
def test_a_bad_config_is_a_typed_error(tmp_path, text, words):
    """The bounded reader refuses before it parses or recurses: a deep (a hundred thousand
    brackets, or 40 levels > 32), an oversized (4 MiB + 1 byte), a non-UTF-8 or non-JSON config."""
    from offhighway.fmu.slave import read_config

    with pytest.raises(FileFormatError, match=words):
        read_config(_resources(tmp_path, text))


def test_a_config_that_is_a_fifo_is_refused_unopened(tmp_path):
    from offhighway.fmu.slave import read_config

    folder = tmp_path / "resources"
    (folder / "offhighway_fmu").mkdir(parents=True)
    os.mkfifo(folder / "offhighway_fmu" / "config.json")
    with pytest.raises(FileFormatError, match="not a regular file"):
        read_config(folder)  # opening a FIFO would block


#: a host that instantiates an FMU whose config was replaced, then a good copy in the same process
_HOST = r"""
import sys
from pathlib import Path
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
fmu = sys.argv[1]
md = read_model_description(fmu)
bad = extract(fmu)
(Path(bad) / "resources/offhighway_fmu/config.json").write_text("[" * 100000 + "]" * 100000)
f = FMU2Slave(guid=md.guid, unzipDirectory=bad, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="b")
try:
    f.instantiate(loggingOn=True)
    print("instantiated")
except Exception as exc:
    print("refused:", exc)
g = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier,
              instanceName="g")
g.instantiate(loggingOn=True)
g.setupExperiment(startTime=0.0)
g.enterInitializationMode()
g.exitInitializationMode()
g.doStep(0.0, 0.01)
print("good", g.getReal([md.modelVariables[0].valueReference]))
g.terminate()
g.freeInstance()
"""


@pytest.mark.slow
def test_an_fmu_with_a_deep_config_fails_to_instantiate_and_the_host_lives(moose_fmu):
    """A deeply nested config: fmi2Instantiate answers NULL (FMI 2.0's failure) with the typed
    error logged, the host process lives, and a good instance in it initializes and steps."""
    proc = subprocess.run([sys.executable, "-c", _HOST, str(moose_fmu)], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "refused: Failed to instantiate" in proc.stdout, proc.stdout
    assert "nested too deeply (at most 32 levels)" in proc.stdout + proc.stderr
    assert "good [" in proc.stdout


def test_cli_native_no_reports_python_steps(tmp_path, capsys):
    """``fmu export --native no --json``: the shim is in the FMU where a compiler is found, and
    the summary says the steps are not native."""
    import json
    import warnings

    from offhighway.cli import main

    out = tmp_path / "python.fmu"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # no compiler: a plain FMU
        assert main(["fmu", "export", "--native", "no", "--out", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["native"] is False
    with zipfile.ZipFile(out) as z:
        cfg = json.loads(z.read("resources/offhighway_fmu/config.json"))
        shim = any(n.endswith("_python.so") for n in z.namelist())
    from offhighway.fmu import native as nt

    assert cfg["native_steps"] is False
    assert shim == (nt.platform_folder() is not None and nt.compiler() is not None)
