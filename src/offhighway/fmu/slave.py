"""The FMU's run-time side: a pythonfmu ``Fmi2Slave`` around a host-input
:class:`~offhighway.realtime.run.RealtimeRun`.

Variables, in value-reference order: the inputs (:func:`~.contents.input_specs`), the parameters
(:mod:`.parameters`: fixed, set before initialization) and the outputs (the chosen standard
channels).  The run is prepared at ``exit_initialization_mode`` from the embedded vehicle with the
parameters' changes.  ``do_step(t, dt)`` takes the inputs as set (each checked against its
bounds at the step; the rack from ``rack`` and ``steering_angle`` within the stroke) and advances the
run ``dt / h`` model steps and evaluates the outputs at the new time, in one compiled call
(:meth:`~offhighway.realtime.run.RealtimeRun.host_step`).

Every FMI call is checked against the FMI state machine (instantiated, initialization mode, step
mode, the run stopped, terminated, error) and its arguments (value references, the time, the
step size); a refused call logs an error and changes nothing.  The slave never raises into
pythonfmu (whose wrapper answers a Python exception with fmi2Fatal and frees the slave's Python
object, so that a later call crashes the host): it leaves the status of its refusal in the flags
it shares with the native shim (:data:`~.native.I_VERDICT`), and the shim answers the call with
it: fmi2Error for a call or an argument that is not allowed, fmi2Discard for a step the model
cannot take (an input out of bounds, the run failing in the step).  The shim is in front of every
FMU exported where a C compiler was found, native steps or not (the config's ``native_steps``);
pythonfmu's binary alone (a plain FMU) can answer only fmi2OK or, for a refused step,
fmi2Discard; the message is logged the same.  Inputs set after a step make the next read
evaluate the outputs again with them (their direct feedthrough).
``get_real`` answers from one preallocated value vector through a cached index array (no
per-variable attribute lookup).

In a native FMU (:mod:`.native`) the shim in front of pythonfmu answers ``doStep`` and the
inputs' and outputs' ``setReal``/``getReal`` itself once the run is attached; the slave and the
compiled step then share the input values (the first slots of the value vector), the outputs'
staleness and the current model step (the context's ``ints``), so either side can take the next
call.  Python is called only for the other calls and for every error, which it reports.
"""

from __future__ import annotations

import atexit
import json
import math
import sys
from pathlib import Path

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from ..realtime.layout import N_HOST_INPUTS, N_SCALARS
from ..realtime.stepper import put_host_inputs
from .contents import CONFIG_FORMAT, CONFIG_NAME, DATA_DIR, InputSpec, MODEL_NAME, VEHICLE_NAME
from .native import I_DIRTY, I_FAIL_K, I_K, I_STATUS, I_VERDICT, MAX_MODEL_STEPS, N_INTS, NativeLink, context
from .parameters import Parameter
from .units import display_unit, fmi_unit, unit_definitions

#: the FMI statuses a refusal is answered with (fmi2Status and fmi3Status alike)
FMI_DISCARD, FMI_ERROR = 2, 3
#: the instance's states (FMI 2.0 co-simulation, and FMI 3.0's without event mode): instantiated,
#: initialization mode, step mode (FMI 2.0 "stepComplete"), the run failed in a step (FMI 2.0
#: "stepFailed": read, terminate, reset or free), terminated, error (a failed initialization)
INSTANTIATED, INITIALIZATION, STEP, FAILED, TERMINATED, ERROR = range(6)
STATE_NAMES = (
    "before enterInitializationMode",
    "in initialization mode",
    "in step mode",
    "after the run stopped (terminate or reset)",
    "after terminate (reset or free the instance)",
    "after a failed initialization (reset or free the instance)",
)


class _Real(Real):
    """A pythonfmu Real with ``min``/``max``, ``unit`` and ``displayUnit`` in the model description."""

    def __init__(
        self,
        name: str,
        start: float | None,
        low: float | None = None,
        high: float | None = None,
        unit: str | None = None,
        **kw,
    ):
        super().__init__(name, start=start, **kw)
        self._bounds = (low, high)
        self.unit = fmi_unit(unit)

    def to_xml(self):
        node = super().to_xml()
        real = node.find("Real")
        real.set("unit", self.unit)
        shown = display_unit(self.unit)
        if shown is not None:
            real.set("displayUnit", shown)
        for attr, value in zip(("min", "max"), self._bounds):
            if value is not None:
                real.set(attr, f"{value:.16g}")
        return node


#: the largest embedded config read [bytes] (an export writes tens of kB: the parameters' table)
MAX_CONFIG_BYTES = 4 * 1024 * 1024


def read_config(resources) -> dict:
    """The embedded config of the FMU whose resources folder is ``resources``, read bounded
    (:func:`offhighway.fileio.read_input_bytes`: a regular file of at most
    :data:`MAX_CONFIG_BYTES`; :func:`offhighway.fileio.parse_json`: nested at most
    :data:`offhighway.fileio.MAX_NESTING` levels); a file that is missing, not regular, too large,
    too deep, not UTF-8 JSON, not an object or of another config format: a
    :class:`~offhighway.errors.FileFormatError` naming it."""
    from ..errors import FileFormatError
    from ..fileio import parse_json, read_input_bytes

    path = Path(resources) / DATA_DIR / CONFIG_NAME
    data = read_input_bytes(path, "config file", MAX_CONFIG_BYTES)
    try:
        config = parse_json(data, path, "<config>")
    except UnicodeDecodeError as exc:
        raise FileFormatError(path, f"byte {exc.start}", data[exc.start : exc.start + 4], "not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise FileFormatError(
            path, f"line {exc.lineno}", exc.doc[max(0, exc.pos - 20) : exc.pos + 20], f"not JSON ({exc.msg})"
        ) from None
    if not isinstance(config, dict):
        raise FileFormatError(path, "<config>", type(config).__name__, "expected a JSON object")
    if config.get("format") != CONFIG_FORMAT:
        raise FileFormatError(
            path,
            "format",
            config.get("format"),
            f"this offhighway reads FMU config format {CONFIG_FORMAT} (re-export the FMU)",
        )
    return config


def hold_namespace(namespace: dict) -> None:
    """Take one reference to the entry script's module namespace for pythonfmu 0.7's wrapper.

    At each instantiation the wrapper re-executes the entry script in its module's namespace and
    then releases a reference to that namespace that it never took (``PyModule_GetDict`` returns a
    borrowed reference, which the wrapper decrements as if it owned it).  Unheld, the namespace is
    freed: a second instance in the same process finds no slave class, and the interpreter
    crashes at exit.  The script calls this in its body, i.e. at its import and at each of those
    executions: one reference taken per release, plus the import's, which keeps the namespace for
    the process's life."""
    import ctypes

    ctypes.pythonapi.Py_IncRef(ctypes.py_object(namespace))


#: the extension module of SciPy's vendored uarray (loaded with ``scipy.fft``, which the road and
#: tyre preparation import) and its exception type that the module releases once too often
UARRAY_MODULE, UARRAY_ERROR = "scipy._lib._uarray._uarray", "BackendNotImplementedError"


def hold_uarray_error() -> bool:
    """Take one reference to SciPy's ``uarray.BackendNotImplementedError`` if its module is loaded;
    True when taken.

    When an embedded interpreter is finalized -- pythonfmu's binary calls ``Py_FinalizeEx`` when a
    host without Python of its own unloads the FMU -- the module's free function releases the
    reference its globals hold on that type, and the module's dict then releases its own: the type
    is freed on the first, and the second writes into freed heap memory (glibc's free chunk lists),
    which crashes the host in a later ``free`` of the same finalization, or not, by heap layout
    (Quansight-Labs/uarray pull request 271 describes the same double release).  One reference
    taken here, never returned, keeps the type alive through both; it runs at exit, before the
    interpreter clears its modules (:func:`atexit.register` below), so any import order is
    covered.  A process that never loaded the module takes nothing."""
    module = sys.modules.get(UARRAY_MODULE)
    error = getattr(module, UARRAY_ERROR, None)
    if error is None:
        return False
    import ctypes

    ctypes.pythonapi.Py_IncRef(ctypes.py_object(error))
    return True


atexit.register(hold_uarray_error)


class OffhighwaySlave(Fmi2Slave):
    """The offhighway real-time model as an FMI 2.0 co-simulation slave (see the module doc)."""

    author = "offhighway"
    description = "offhighway real-time vehicle model (host-driven: rack or steering angle, torques, road heights)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.modelName = MODEL_NAME
        cfg = read_config(self.resources)
        self.config = cfg
        self.inputs = [InputSpec(**d) for d in cfg["inputs"]]
        self.parameters = [Parameter(**d) for d in cfg["parameters"]]
        self.output_names = list(cfg["outputs"])
        self.step_size = float(cfg["step"])
        self.default_experiment = DefaultExperiment(0.0, float(cfg["duration"]), self.step_size)
        n_in, n_par = len(self.inputs), len(self.parameters)
        self._n_in, self._n_par = n_in, n_par
        self._out0 = n_in + n_par
        self._v = np.zeros(n_in + n_par + len(self.output_names))
        for i, spec in enumerate(self.inputs):
            self._v[i] = spec.start
            self.register_variable(
                _Real(
                    spec.name,
                    spec.start,
                    spec.low,
                    spec.high,
                    spec.unit,
                    causality=Fmi2Causality.input,
                    variability=Fmi2Variability.continuous,
                    description=f"[{spec.unit}] {spec.doc}",
                ),
                nested=False,
            )
        for j, par in enumerate(self.parameters):
            self._v[n_in + j] = par.default
            self.register_variable(
                _Real(
                    par.name,
                    par.default,
                    par.low,
                    par.high,
                    par.unit,
                    causality=Fmi2Causality.parameter,
                    variability=Fmi2Variability.fixed,
                    initial=Fmi2Initial.exact,
                    description=f"[{par.unit}] {par.doc}",
                ),
                nested=False,
            )
        units = cfg["units"]
        for name in self.output_names:
            # initial="calculated", no start: the outputs are known once the run is prepared (at
            # exitInitializationMode); each is an InitialUnknown of the model structure (to_xml)
            self.register_variable(
                _Real(
                    name,
                    None,
                    unit=units[name],
                    causality=Fmi2Causality.output,
                    variability=Fmi2Variability.continuous,
                    initial=Fmi2Initial.calculated,
                    description=f"[{units[name]}] standard channel {name}",
                ),
                nested=False,
            )
        self._n_vars = n_in + n_par + len(self.output_names)
        self._v[self._out0 :] = math.nan  # no output before the run is prepared
        self._lo = np.array([-math.inf if s.low is None else float(s.low) for s in self.inputs])
        self._hi = np.array([math.inf if s.high is None else float(s.high) for s in self.inputs])
        self._u = self._v[:n_in]  # the inputs as set (a view the shim writes into)
        self._par_index = {p.name: n_in + j for j, p in enumerate(self.parameters)}
        self._run = None
        self._state = INSTANTIATED
        # the flags shared with a native shim (the outputs' staleness, the current model step, a
        # failed native step's status, the verdict on a forwarded call); a plain FMU uses the same
        # slots
        self._ints = np.zeros(N_INTS, dtype=np.int64)
        self._dirty = True
        self._native = NativeLink.find(self.resources)
        if self._native is not None:
            self._native.bind(self._ints)
        self._t0 = 0.0
        self._steps = {}  # communication step [s] -> model steps
        self._w = None  # the run's host vector
        self._last_vrs, self._last_idx, self._last_bad = None, None, None
        self.last_error: str | None = None

    def to_xml(self, model_options=None):
        """pythonfmu's model description with the units (``UnitDefinitions``) and every output as an
        initial unknown (``ModelStructure/InitialUnknowns``: FMI 2.0 lists there each output of
        initial "calculated")."""
        import xml.etree.ElementTree as ET

        root = super().to_xml({} if model_options is None else model_options)
        units = [v.unit for v in self.vars.values()]
        index = [i for i, child in enumerate(root) if child.tag == "CoSimulation"][0]
        root.insert(index + 1, unit_definitions(units))
        structure = root.find("ModelStructure")
        unknowns = ET.SubElement(structure, "InitialUnknowns")
        for i, v in enumerate(self.vars.values()):
            if v.causality == Fmi2Causality.output:
                ET.SubElement(unknowns, "Unknown", {"index": str(i + 1)})
        return root

    @property
    def _dirty(self) -> bool:
        """The outputs are stale: an input was set since they were evaluated."""
        return bool(self._ints[I_DIRTY])

    @_dirty.setter
    def _dirty(self, value: bool) -> None:
        self._ints[I_DIRTY] = 1 if value else 0

    @property
    def native(self) -> bool:
        """The shim answers the communication steps (a native FMU with its run attached)."""
        return self._native is not None and self._native.attached

    # ------------------------------------------------------------------ errors
    def _error(self, msg: str, status: int = FMI_ERROR) -> None:
        """Refuse the current FMI call: log ``msg`` (status error) and leave the status the call is
        answered with (:data:`FMI_ERROR`, or :data:`FMI_DISCARD` for a step the model cannot take)
        for the native shim, which answers with it (pythonfmu alone answers fmi2OK, or fmi2Discard
        for a refused step).  Never raises: pythonfmu turns a Python exception into fmi2Fatal and
        frees the slave's Python object, after which the instance is unusable."""
        self.last_error = msg
        self._ints[I_VERDICT] = max(int(self._ints[I_VERDICT]), int(status))
        self.log(msg, Fmi2Status.error)

    def _allowed(self, call: str, states) -> bool:
        """Whether ``call`` is allowed in the current state (one of ``states``); else refused."""
        if self._state in states:
            return True
        self._error(f"{MODEL_NAME}: {call} is not allowed {STATE_NAMES[self._state]}")
        return False

    # ------------------------------------------------------------------ life cycle
    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None):
        if not self._allowed("setupExperiment (FMI 3.0: enterInitializationMode)", (INSTANTIATED,)):
            return
        if not math.isfinite(start_time):
            self._error(f"{MODEL_NAME}: setupExperiment start time {start_time!r} s is not finite")
            return
        self._t0 = float(start_time)

    def enter_initialization_mode(self):
        if self._allowed("enterInitializationMode", (INSTANTIATED,)):
            self._state = INITIALIZATION

    def exit_initialization_mode(self):
        """Prepare the run: the embedded vehicle with the parameters' changes, the road, the static
        state at the initial speed; compiles (or loads numba's cache) here, not in a step.  A
        failure (a parameter combination the vehicle's validation refuses, a road that cannot be
        built) is logged and puts the instance in the error state (only reset or free it)."""
        if not self._allowed("exitInitializationMode", (INITIALIZATION,)):
            return
        try:
            self._run = self._prepare()
        except Exception as exc:  # noqa: BLE001 -- any failure is the host's error status
            self._state = ERROR
            self._error(f"{MODEL_NAME}: cannot initialize: {exc}")
            return
        self._w = np.zeros(N_HOST_INPUTS)
        self._state = STEP
        self._ints[I_K] = self._run.k
        self._ints[I_STATUS] = 0
        if self._native is not None and self.config.get("native_steps", True):
            try:
                ints, reals = context(
                    self._run, self._u, self._lo, self._hi, self._w, self._angle_gain, self._t0, ints=self._ints
                )
                self._native.attach(
                    self._run,
                    ints,
                    reals,
                    self._out_cols,
                    len(self.output_names),
                    self._out0,
                    keep=(self._v, self._lo, self._hi, self._w),
                )
            except Exception as exc:  # noqa: BLE001 -- the Python path still steps the run
                self.log(f"{MODEL_NAME}: native steps unavailable, stepping through Python: {exc}", Fmi2Status.warning)
        self._dirty = True

    def terminate(self):
        if self._allowed("terminate", (STEP, FAILED)):
            self._sync()  # the outputs the native side evaluated last, kept
            self._state = TERMINATED
            if self._native is not None:
                self._native.detach()

    def _prepare(self):
        from ..realtime.run import RealtimeRun, prepare
        from ..vehicle import load_vehicle
        from .parameters import changes
        from .road import host_maneuver

        cfg = self.config
        values = {p.name: float(self._v[self._par_index[p.name]]) for p in self.parameters}
        vehicle_changes = changes(self.parameters, values)
        data = Path(self.resources) / DATA_DIR
        vehicle = load_vehicle(data / VEHICLE_NAME)
        if vehicle_changes:
            vehicle = vehicle.with_changes(vehicle_changes)
        road = dict(cfg["road"])
        if road.get("file"):
            road["spec"] = str(data / road["spec"])
        man = host_maneuver(vehicle, road, values.get("initial_speed"))
        setup = prepare(vehicle, man)
        run = RealtimeRun(vehicle, man, method=cfg["method"], step=self.step_size, setup=setup, inputs="host")
        run.warm_up()
        self._angle_gain = run.rack_per_rad / values["steering_ratio"]
        self._stroke = run.rack_stroke
        from ..realtime.outputs import COLUMN

        self._out_cols = np.array([COLUMN[n] for n in self.output_names])
        return run

    # ------------------------------------------------------------------ stepping
    def _stop(self, msg: str) -> bool:
        """The run has failed: log ``msg`` (the step is answered fmi2Discard), drop the run (and
        the shim's link to it); the instance can be terminated, reset or freed, not stepped.
        False."""
        self._error(msg, FMI_DISCARD)
        self._run = None
        self._state = FAILED
        if self._native is not None:
            self._native.detach()
        return False

    def _sync(self):
        """The run at the model step the shared flags hold (a native step moves it), the outputs
        the native side last evaluated in the value vector; None with the run dropped when a
        native step failed (the failure logged as the Python step logs it)."""
        run = self._run
        if run is None:
            return None
        if self.native:
            if not self._native.bound_to(run):  # the run rebound an array: Python only from here
                self._native.detach()
            else:
                # the run's row holds the latest evaluation of either side (a failed step leaves
                # the last good one): a host reading after a refusal gets those, as from a plain FMU
                self._v[self._out0 :] = run.arrays.row[self._out_cols]
        status = int(self._ints[I_STATUS])
        if status:
            self._ints[I_STATUS] = 0
            k = int(self._ints[I_FAIL_K])
            try:
                run.fail(status, k)
            except Exception as exc:  # noqa: BLE001 -- a failed run is the host's error status
                self._stop(f"{MODEL_NAME}: {exc}")
            return None
        run.k = int(self._ints[I_K])
        return run

    def do_step(self, current_time: float, step_size: float) -> bool:
        """One communication step from ``current_time`` [s] over ``step_size`` [s]; False (refused,
        nothing changed) for a call out of step mode, a time that is not where the FMU is, a step
        that is not a whole number of model steps (at most :data:`~.native.MAX_MODEL_STEPS`), an
        input out of bounds; False with the run stopped when the run fails in the step."""
        if self._state == FAILED:
            self._error(f"{MODEL_NAME}: doStep after the run stopped ({self.last_error}); terminate or reset")
            return False
        if not self._allowed("doStep", (STEP,)):
            return False
        run = self._sync()
        if run is None:  # a native step failed (reported)
            return False
        h = self.step_size
        now = self._t0 + run.k * h
        if not abs(current_time - now) <= 0.01 * h:  # a host's summed times drift by far less; NaN fails
            self._error(
                f"{MODEL_NAME}: doStep at t = {current_time!r} s, but the model is at "
                f"t = {now!r} s (communication points must follow each other)"
            )
            return False
        n = self._steps.get(step_size)
        if n is None:
            n = self._model_steps(step_size)
            if n is None:
                return False
        w = self._host_vector(n * h)
        if w is None:
            return False
        try:
            row = run.host_step(w, n)
        except Exception as exc:  # noqa: BLE001 -- a failed run is the host's error status
            return self._stop(f"{MODEL_NAME}: {exc}")
        self._ints[I_K] = run.k
        self._take_outputs(row)  # the outputs at the new time, the inputs held
        return True

    def _model_steps(self, dt: float):
        """The number of model steps in a communication step ``dt`` [s] (kept), or None with an
        error logged when ``dt`` is not a whole positive number of them, at most
        :data:`~.native.MAX_MODEL_STEPS`."""
        h = self.step_size
        if not (dt > 0 and dt <= (MAX_MODEL_STEPS + 0.5) * h):  # NaN and infinities fail too
            self._error(
                f"{MODEL_NAME}: communication step {dt!r} s is not within (0, {MAX_MODEL_STEPS * h:g}] s "
                f"({MAX_MODEL_STEPS} model steps of {h:g} s at most per doStep)"
            )
            return None
        n = round(dt / h)
        if n < 1 or abs(n * h - dt) > 1e-9 * dt:
            self._error(
                f"{MODEL_NAME}: communication step {dt!r} s is not a whole number of model steps of "
                f"{h:g} s (export the FMU with --step dividing the host's step)"
            )
            return None
        self._steps[dt] = n
        return n

    def _host_vector(self, hold: float, report: bool = True):
        """The run's host vector from the inputs as set (rack from ``rack`` and ``steering_angle``),
        held over ``hold`` [s]; None for an input out of its bounds or a rack beyond the stroke,
        with the error logged (the step answered fmi2Discard) when ``report``."""
        u = self._u
        bad = np.flatnonzero(~((self._lo <= u) & (u <= self._hi)))  # a NaN is out of bounds
        if bad.size:
            i = int(bad[0])
            s = self.inputs[i]
            if report:
                self._error(
                    f"{MODEL_NAME}: input {s.name} = {float(u[i])!r} {s.unit} outside "
                    f"[{self._lo[i]:g}, {self._hi[i]:g}] (not stepped)",
                    FMI_DISCARD,
                )
            return None
        rack = float(u[0] + u[1] * self._angle_gain)
        if not abs(rack) <= self._stroke:
            if report:
                self._error(
                    f"{MODEL_NAME}: rack + steering_angle / steering_ratio * rack_per_rad = {rack!r} m "
                    f"beyond the stroke +-{self._stroke:g} m (rack {float(u[0])!r} m, steering_angle "
                    f"{float(u[1])!r} rad; not stepped)",
                    FMI_DISCARD,
                )
            return None
        w = self._w
        w[0] = rack
        w[1:7] = u[2:8]
        w[7] = hold
        return w

    # ------------------------------------------------------------------ values
    def _refresh_outputs(self) -> None:
        """The outputs at the current state with the inputs as set now, into the value vector (the
        run's input slots are restored after: the next ``do_step`` takes the inputs again); inputs
        out of bounds leave the last good outputs (the step that takes them refuses them)."""
        w = self._host_vector(self.step_size, report=False)  # the hold does not enter the outputs here
        if w is None:
            return
        p = self._run.p
        scalars = p[:N_SCALARS].copy()  # the waiting slots too: this read takes nothing
        put_host_inputs(p, w)
        self._take_outputs(self._run.outputs_row())
        p[:N_SCALARS] = scalars

    def _take_outputs(self, row) -> None:
        self._v[self._out0 :] = row[self._out_cols]
        self._dirty = False

    def _references(self, vrs) -> tuple[np.ndarray, list]:
        """The value references ``vrs`` as an index array and the ones that are not this FMU's
        (pythonfmu passes an unsigned reference as a C int: 0xFFFFFFFF arrives as -1)."""
        idx = np.asarray(list(vrs), dtype=np.int64).reshape(-1)
        bad = [int(v) & 0xFFFFFFFF for v in idx[(idx < 0) | (idx >= self._n_vars)]]
        return np.clip(idx, 0, self._n_vars - 1).astype(np.intp), bad

    def get_real(self, vrs):
        """The values of ``vrs``: inputs and parameters as set, outputs at the current time (NaN
        before initialization); an unknown value reference is refused (its value NaN)."""
        if vrs != self._last_vrs:
            self._last_idx, self._last_bad = self._references(vrs)
            self._last_vrs = list(vrs)
        if self._last_bad:
            self._error(
                f"{MODEL_NAME}: getReal of value reference {self._last_bad[0]}: not a variable of this "
                f"FMU (0 .. {self._n_vars - 1})"
            )
            out = self._v[self._last_idx].tolist()
            return [math.nan if not 0 <= v < self._n_vars else x for v, x in zip(vrs, out)]
        if self._state == INSTANTIATED:
            self._allowed("getReal", ())  # refused, the values as they stand returned
        elif self._state in (INITIALIZATION, STEP):
            run = self._sync()
            if run is not None and self._dirty:
                self._refresh_outputs()
        return self._v[self._last_idx].tolist()

    def set_real(self, vrs, values):
        """Set inputs (any time before terminate) and parameters (before exitInitializationMode);
        every value checked first (a parameter within its bounds, a reference this FMU's and
        settable now): a refused call sets none of them."""
        vrs, values = list(vrs), list(values)
        if not self._allowed("setReal", (INSTANTIATED, INITIALIZATION, STEP)):
            return
        _idx, bad = self._references(vrs)
        if bad:
            self._error(
                f"{MODEL_NAME}: setReal of value reference {bad[0]}: not a variable of this FMU "
                f"(0 .. {self._n_vars - 1})"
            )
            return
        n_in, checked = self._n_in, []
        for vr, value in zip(vrs, values):
            if vr < n_in:  # an input: checked at the next step or read
                checked.append((vr, float(value)))
            elif vr < self._out0:
                par = self.parameters[vr - n_in]
                if self._state == STEP:
                    self._error(f"{MODEL_NAME}: parameter {par.name} is fixed after initialization")
                    return
                try:
                    checked.append((vr, par.check(value)))
                except Exception as exc:  # noqa: BLE001 -- logged and refused
                    self._error(f"{MODEL_NAME}: {exc}")
                    return
            else:
                self._error(f"{MODEL_NAME}: {self.output_names[vr - self._out0]} is an output (not settable)")
                return
        for vr, value in checked:
            self._v[vr] = value
            if vr < n_in:
                self._dirty = True

    # the model has Real variables only: any other type's non-empty request is refused
    def _no_variables(self, call: str, vrs) -> bool:
        if len(vrs):
            self._error(f"{MODEL_NAME}: {call}: the model has Real variables only")
            return False
        return True

    def get_integer(self, vrs):
        self._no_variables("getInteger", vrs)
        return [0] * len(vrs)

    def get_boolean(self, vrs):
        self._no_variables("getBoolean", vrs)
        return [False] * len(vrs)

    def get_string(self, vrs):
        self._no_variables("getString", vrs)
        return [""] * len(vrs)

    def set_integer(self, vrs, values):
        self._no_variables("setInteger", vrs)

    def set_boolean(self, vrs, values):
        self._no_variables("setBoolean", vrs)

    def set_string(self, vrs, values):
        self._no_variables("setString", vrs)

    # canGetAndSetFMUstate="false": a host that calls them anyway is refused (the native shim
    # answers them itself; pythonfmu alone calls these)
    def _get_fmu_state(self):
        self._error(f"{MODEL_NAME}: getFMUstate is not supported (canGetAndSetFMUstate is false)")
        return {}

    def _set_fmu_state(self, state):
        self._error(f"{MODEL_NAME}: setFMUstate is not supported (canGetAndSetFMUstate is false)")
