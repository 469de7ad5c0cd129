"""Fixtures of the FMU tests: one exported FMU of the bundled tractor on the moose road, and the
moose run it is checked against (its driver's commands recorded per step)."""

from __future__ import annotations

import numpy as np
import pytest

import offhighway as oh

#: simulated time of the checks [s] (the whole lane change is 6.5 s; 2 s keep the tests fast)
DURATION = 2.0


@pytest.fixture(scope="session")
def tractor():
    return oh.load_vehicle()


def _native_available() -> bool:
    from offhighway.fmu.native import compiler, platform_folder

    return platform_folder() is not None and compiler() is not None


def fmu_kind(path) -> str:
    """What an FMU of these fixtures is, by its file name's last word: ``native`` (the shim takes
    the steps), ``python`` (the shim in front, every call through the Python slave: native=False
    with a compiler) or ``plain`` (pythonfmu's binary alone: no compiler at export)."""
    return path.stem.rsplit("_", 1)[-1]


@pytest.fixture(scope="session", params=["native", "python"])
def moose_fmu(request, tractor, tmp_path_factory):
    """The moose-road FMU of the bundled tractor, with native steps and without (the shim in
    front of pythonfmu's binary, every call through Python; without a C compiler: pythonfmu's
    binary alone): every check on it runs for both."""
    import warnings

    from offhighway.fmu import export

    kind = request.param
    if not _native_available():
        if kind == "native":
            pytest.skip("the native shim needs a C compiler on 64-bit Linux")
        kind = "plain"  # native=False without a compiler: pythonfmu's binary alone
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return export(
            tractor,
            maneuver_road="moose",
            native=kind == "native",
            out=tmp_path_factory.mktemp("fmu") / f"tractor_{kind}.fmu",
        )


@pytest.fixture(scope="session")
def plain_fmu(tractor, tmp_path_factory):
    """The moose-road FMU exported as on a machine without a C compiler: pythonfmu's binary alone."""
    from offhighway.fmu import export
    from offhighway.fmu import native as nt

    mp = pytest.MonkeyPatch()
    mp.setattr(nt, "compiler", lambda: None)
    try:
        with pytest.warns(RuntimeWarning, match="plain pythonfmu FMU .*answered fmi2OK"):
            return export(
                tractor, maneuver_road="moose", native=None, out=tmp_path_factory.mktemp("plain") / "tractor_plain.fmu"
            )
    finally:
        mp.undo()


@pytest.fixture(scope="session")
def moose_record(tractor):
    """``(result, commands)``: ``oh.simulate``'s moose run with outputs every step, and per step
    ``k`` the driver's (rack command, drive torque, brake torque) taken at that step."""
    from offhighway.realtime import RealtimeRun

    man = oh.maneuvers.standard("moose", tractor, duration=DURATION)
    res = oh.simulate(tractor, man, model="rt", output_period=oh.realtime.DEFAULT_STEP)
    run = RealtimeRun(tractor, man, output_period=oh.realtime.DEFAULT_STEP)
    commands = np.zeros((run.n_steps, 3))
    for k in range(run.n_steps):
        run.step()
        commands[k] = run.driver_inputs()
    return res, commands


#: the counters of ``offhighway_native_count(instance, which)`` (``native_shim.c``): the
#: communication steps the shim took itself and those it forwarded to Python, the getReal and
#: setReal calls it answered itself
NATIVE_STEPS, FORWARDED_STEPS, NATIVE_GETS, NATIVE_SETS = 0, 1, 2, 3


def native_counts(fmu, *which: int) -> tuple[int, ...]:
    """The native shim's counters ``which`` of the FMPy instance ``fmu`` (FMI 2.0 or 3.0); an
    ``AttributeError`` from a binary without the shim."""
    import ctypes

    count = fmu.dll.offhighway_native_count
    count.argtypes, count.restype = [ctypes.c_void_p, ctypes.c_int], ctypes.c_int64
    return tuple(int(count(fmu.component, w)) for w in which)


class FmuInstance:
    """One FMU instantiated through FMPy's FMI 2.0 API, with its log messages collected."""

    def __init__(self, path, start_values=None, messages=None):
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

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.messages: list[str] = [] if messages is None else messages

        def logger(env, name, status, category, message):
            self.messages.append(message.decode(errors="replace"))

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._cb = cb
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=extract(str(path)),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="test",
        )
        self.fmu.instantiate(callbacks=cb, loggingOn=True)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for name, value in (start_values or {}).items():
            self.fmu.setReal([self.vr[name]], [value])
        self.fmu.exitInitializationMode()

    def set(self, **values):
        self.fmu.setReal([self.vr[n.replace("__", ".")] for n in values], list(values.values()))

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def step_counts(self) -> tuple[int, int]:
        """``(native, forwarded)``: the communication steps the native shim took itself and those
        it forwarded to Python (a ``python`` FMU: ``(0, n)``); None from a plain FMU, which has
        no shim."""
        try:
            return native_counts(self.fmu, NATIVE_STEPS, FORWARDED_STEPS)
        except AttributeError:
            return None

    def call_counts(self) -> tuple[int, int]:
        """``(getReal, setReal)`` calls the native shim answered itself (a native FMU only)."""
        return native_counts(self.fmu, NATIVE_GETS, NATIVE_SETS)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
