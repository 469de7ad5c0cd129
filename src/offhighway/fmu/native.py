"""The FMU's native communication step: ``doStep``, the inputs' ``setReal`` and the outputs'
``getReal`` answered in C and compiled code, with no Python call per step.

A pythonfmu FMU calls Python at every FMI call; at a 1 ms communication step that glue costs
more than the model step itself.  A *native* FMU (``export(..., native=True)``) puts a small C
shim (``native_shim.c``, compiled at export) in front of pythonfmu's binary: the shim forwards
every FMI call to it, except, once the slave has attached its run, ``fmi2DoStep``,
``fmi2SetReal`` of inputs and ``fmi2GetReal`` of inputs and outputs.  Those it answers itself:
the inputs go straight into the slave's value vector, the outputs come from the run's output row,
and a step calls :func:`native_step` -- a numba ``cfunc`` over the run's own arrays (the same
:func:`~offhighway.realtime.stepper.advance_host` that :meth:`RealtimeRun.host_step
<offhighway.realtime.run.RealtimeRun.host_step>` runs, so the results are the same to the bit).

The slave and the compiled step share two arrays (the *context*): ``ints`` (:data:`I_MODE`,
:data:`I_K`, ... then the address and shape of each run array, see :func:`context`) and
``reals`` (:data:`R_T` ...).  The compiled step checks what the Python ``do_step`` checks (the
communication step a whole number of model steps, at most :data:`MAX_MODEL_STEPS`, the time
finite and where the run is, each input within its bounds, the
rack within the stroke) and returns :data:`NATIVE_SLOW` without touching the run when one fails:
the shim then forwards the call to Python, which logs the error as a pythonfmu FMU does.  A run
that fails inside the step (divergence, a wheel off the road grid) returns
:data:`NATIVE_FAILED` with the status kept in ``ints``; the forwarded Python ``do_step`` reports
it.  So every error message, and every status returned to the host, is the Python slave's.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from numba import carray, cfunc, njit, types
from numba.extending import intrinsic

from ..errors import InvalidValueError
from ..realtime.layout import N_SCALARS
from ..realtime.stepper import STATUS_OK, advance_host, outputs_at, put_host_inputs

#: ``ints`` slots: the call's mode (:data:`MODE_STEP`, :data:`MODE_OUTPUTS`), the current model
#: step, the outputs' staleness (1: an input was set since the outputs were evaluated), the failed
#: run's status and step, the model steps of the last communication step, the driver's period in
#: model steps, the number of inputs, and the slave's verdict on the FMI call the shim forwarded
#: to it (0, or the FMI status it refused the call with: pythonfmu can answer a Python refusal
#: only with fmi2OK or fmi2Discard, so the shim reads the refusal's status here)
I_MODE, I_K, I_DIRTY, I_STATUS, I_FAIL_K, I_N, I_CTRL_EVERY, I_N_IN, I_VERDICT = range(9)
#: first slot of the array table in ``ints``: per array its address and two extents
I_ARRAYS = 9
#: the most model steps one communication step may take (a ``doStep`` over more is refused):
#: 1000 s of simulated time at the default 10 ms step, 100 s at 1 ms, about 1.5 s of compute on
#: this project's machine -- a host's call returns within seconds, whatever step size it asks for
MAX_MODEL_STEPS = 100_000
#: ``reals`` slots: the communication point and step [s] of the call, the start time [s], the
#: model step [s], the road posts' sample period [s], the steering angle's gain [m/rad], the rack
#: stroke [m], the last communication step [s]
R_T, R_DT, R_T0, R_H, R_POSTS_DT, R_GAIN, R_STROKE, R_LAST_DT = range(8)
N_REALS = 8

MODE_STEP, MODE_OUTPUTS = 0, 1
#: return values of :func:`native_step`: not done, nothing changed (take the Python path; also
#: what a compiled callback returns if it raised, so a bug declines instead of passing for done);
#: done; the run failed in the step (the status in ``ints[I_STATUS]``)
NATIVE_SLOW, NATIVE_OK, NATIVE_FAILED = 0, 1, 2

#: the arrays of the context, in table order: the slave's inputs as set, their bounds, the
#: host vector, then the run's arrays of :func:`~offhighway.realtime.stepper.advance_host`
ARRAYS = (
    "inputs",
    "low",
    "high",
    "host",
    "x",
    "xn",
    "p",
    "tab",
    "drv_p",
    "drv_st",
    "path_x",
    "path_y",
    "path_s",
    "v_target",
    "rack_open",
    "posts",
    "kb",
    "ws",
    "row",
    "aux",
    "osc_last",
    "osc_count",
)
_A = {name: I_ARRAYS + 3 * i for i, name in enumerate(ARRAYS)}
#: the context's arrays that are the run's: the fields of its RunArrays of the same names (the C
#: shim reads "row" at its slot, native_shim.c: A_ROW)
_RUN_ARRAYS = ARRAYS[4:]
N_INTS = I_ARRAYS + 3 * len(ARRAYS)
# the table slots as module constants (numba freezes integer globals, not a dict's items)
(
    _A_INPUTS,
    _A_LOW,
    _A_HIGH,
    _A_HOST,
    _A_X,
    _A_XN,
    _A_P,
    _A_TAB,
    _A_DRV_P,
    _A_DRV_ST,
    _A_PATH_X,
    _A_PATH_Y,
    _A_PATH_S,
    _A_V_TARGET,
    _A_RACK_OPEN,
    _A_POSTS,
    _A_KB,
    _A_WS,
    _A_ROW,
    _A_AUX,
    _A_OSC_LAST,
    _A_OSC_COUNT,
) = (_A[name] for name in ARRAYS)


@intrinsic
def _f8ptr(typingctx, address):
    """An int64 address as a ``double *``."""
    sig = types.CPointer(types.float64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.float64)))

    return sig, codegen


@intrinsic
def _i8ptr(typingctx, address):
    """An int64 address as an ``int64_t *``."""
    sig = types.CPointer(types.int64)(types.int64)

    def codegen(context, builder, signature, args):
        return builder.inttoptr(args[0], context.get_value_type(types.CPointer(types.int64)))

    return sig, codegen


@njit(inline="always")
def _vector(ints, slot):
    """The float64 vector at the context table's entry ``slot`` (its address and length)."""
    return carray(_f8ptr(ints[slot]), (ints[slot + 1],))


@njit(inline="always")
def _matrix(ints, slot):
    """The C-ordered float64 matrix at the context table's entry ``slot`` (address, rows, columns)."""
    return carray(_f8ptr(ints[slot]), (ints[slot + 1], ints[slot + 2]))


_SIG = types.int64(types.CPointer(types.int64), types.CPointer(types.float64))


def _native_step(ints, reals):
    """One native call on the context ``(ints, reals)``: a communication step
    (``ints[I_MODE] == MODE_STEP``, from ``reals[R_T]`` over ``reals[R_DT]``) or the outputs at
    the current state with the inputs as set (``MODE_OUTPUTS``); returns :data:`NATIVE_OK`,
    :data:`NATIVE_SLOW` or :data:`NATIVE_FAILED` (see the module doc)."""
    u, lo, hi = _vector(ints, _A_INPUTS), _vector(ints, _A_LOW), _vector(ints, _A_HIGH)
    for i in range(u.shape[0]):
        if not (lo[i] <= u[i] <= hi[i]):  # a NaN fails too
            return NATIVE_SLOW
    rack = u[0] + u[1] * reals[R_GAIN]
    if not abs(rack) <= reals[R_STROKE]:
        return NATIVE_SLOW
    h = reals[R_H]
    k = ints[I_K]
    mode = ints[I_MODE]
    n = 1
    if mode == MODE_STEP:
        if not abs(reals[R_T] - reals[R_T0] - k * h) <= 0.01 * h:  # a NaN time fails too
            return NATIVE_SLOW
        dt = reals[R_DT]
        if dt == reals[R_LAST_DT]:
            n = ints[I_N]
        else:
            if not (dt > 0.0 and dt <= (MAX_MODEL_STEPS + 0.5) * h):
                return NATIVE_SLOW
            n = int(round(dt / h))
            if n < 1 or abs(n * h - dt) > 1e-9 * dt:
                return NATIVE_SLOW
            ints[I_N] = n
            reals[R_LAST_DT] = dt
    w = _vector(ints, _A_HOST)
    w[0] = rack
    for i in range(6):
        w[1 + i] = u[2 + i]
    w[7] = n * h
    p = _vector(ints, _A_P)
    drv_st = _vector(ints, _A_DRV_ST)
    # the run's arrays as the stepper takes them (RunArrays' field order, a plain tuple)
    a = (
        _vector(ints, _A_X),
        _vector(ints, _A_XN),
        p,
        _vector(ints, _A_TAB),
        h,
        ints[I_CTRL_EVERY],
        _vector(ints, _A_DRV_P),
        drv_st,
        _vector(ints, _A_PATH_X),
        _vector(ints, _A_PATH_Y),
        _vector(ints, _A_PATH_S),
        _vector(ints, _A_V_TARGET),
        _vector(ints, _A_RACK_OPEN),
        _matrix(ints, _A_POSTS),
        reals[R_POSTS_DT],
        _matrix(ints, _A_KB),
        _vector(ints, _A_WS),
        _vector(ints, _A_ROW),
        _vector(ints, _A_AUX),
        _vector(ints, _A_OSC_LAST),
        carray(_i8ptr(ints[_A_OSC_COUNT]), (ints[_A_OSC_COUNT + 1],)),
    )
    if mode == MODE_STEP:
        st, k_end = advance_host(w, k, n, a)
        if st != STATUS_OK:
            ints[I_STATUS] = st
            ints[I_FAIL_K] = k_end
            return NATIVE_FAILED
        ints[I_K] = k_end
    else:
        # the outputs at this instant with the inputs as set: the waiting slots and the driver's
        # state restored after, so the next step takes the inputs afresh
        scalars = p[:N_SCALARS].copy()
        drv = drv_st.copy()
        put_host_inputs(p, w)
        outputs_at(k, drv, a)
        p[:N_SCALARS] = scalars
    ints[I_DIRTY] = 0
    return NATIVE_OK


_COMPILED = []


def native_step():
    """The compiled :func:`_native_step` (a numba ``cfunc``; its ``address`` is what the shim
    calls), compiled or loaded from numba's cache at the first call, not at import."""
    if not _COMPILED:
        _COMPILED.append(cfunc(_SIG, cache=True, error_model="numpy")(_native_step))
    return _COMPILED[0]


def context(run, inputs, low, high, host, gain: float, t0: float, ints=None):
    """``(ints, reals)``: the context of :func:`native_step` over the host-input run ``run``
    (:class:`~offhighway.realtime.run.RealtimeRun`) and the slave's ``inputs`` (the values as set),
    their bounds ``low``/``high`` and its host vector ``host`` (float arrays, kept alive by the
    caller as long as the context is used); ``gain`` [m/rad]: the steering angle's rack per
    radian; ``t0`` [s]: the start time; ``ints``: an int64 array of :data:`N_INTS` to fill (the
    caller's shared flags; default a new one).  Every array must be C-contiguous float64
    (``osc_count`` int64), as the run makes them."""
    s = run.schedule
    arrays = {"inputs": inputs, "low": low, "high": high, "host": host, **run_arrays(run)}
    if ints is None:
        ints = np.zeros(N_INTS, dtype=np.int64)
    for name in ARRAYS:
        a = arrays[name]
        dtype = np.int64 if name == "osc_count" else np.float64
        if not (isinstance(a, np.ndarray) and a.dtype == dtype and a.flags.c_contiguous and 1 <= a.ndim <= 2):
            raise InvalidValueError(
                "<native FMU>",
                name,
                getattr(a, "dtype", type(a).__name__),
                f"a C-contiguous {np.dtype(dtype).name} array of 1 or 2 dimensions",
            )
        j = _A[name]
        ints[j] = a.ctypes.data
        ints[j + 1] = a.shape[0]
        ints[j + 2] = a.shape[1] if a.ndim == 2 else 1
    if host.shape != (8,) or inputs.shape[0] < 8:
        raise InvalidValueError("<native FMU>", "inputs", inputs.shape, "8 inputs and a host vector of 8")
    ints[I_K] = run.k
    ints[I_DIRTY] = 1
    ints[I_CTRL_EVERY] = int(s.ctrl_every)
    ints[I_N_IN] = inputs.shape[0]
    reals = np.zeros(N_REALS)
    reals[R_T0] = float(t0)
    reals[R_H] = run.step_size
    reals[R_POSTS_DT] = float(s.posts_dt)
    reals[R_GAIN] = float(gain)
    reals[R_STROKE] = float(run.rack_stroke)
    reals[R_LAST_DT] = np.nan
    return ints, reals


def run_arrays(run) -> dict:
    """The arrays of ``run`` (a host-input :class:`~offhighway.realtime.run.RealtimeRun`) the
    context points into, by context name: the arrays of its
    :class:`~offhighway.realtime.stepper.RunArrays` (the scalars among them travel in ``ints``
    and ``reals``)."""
    arrays = run.arrays
    return {name: getattr(arrays, name) for name in _RUN_ARRAYS}


def call(ints, reals) -> int:
    """:func:`native_step` on a context, called from Python through its C address (what the shim
    does; for tests)."""
    fn = ctypes.CFUNCTYPE(ctypes.c_int64, ctypes.c_void_p, ctypes.c_void_p)(native_step().address)
    return int(fn(ints.ctypes.data, reals.ctypes.data))


# ---------------------------------------------------------------------- the shim
#: the shim's C source, shipped with the package
SHIM_SOURCE = Path(__file__).with_name("native_shim.c")
#: the name pythonfmu's binary takes inside a native FMU, beside the shim
IMPL_SUFFIX = "_python"


class NativeBuildError(InvalidValueError):
    """The native shim cannot be built here (no C compiler, an unsupported platform, a failed
    compile); the message names what is missing."""


def platform_folder() -> str | None:
    """The FMI 2.0 binaries folder of this platform (``linux64``), or None where the shim is not
    supported (it uses ``dlopen``/``dladdr``: Linux only)."""
    if sys.platform.startswith("linux") and sys.maxsize > 2**32:
        return "linux64"
    return None


def compiler() -> str | None:
    """The C compiler the shim is built with: ``$CC``, else ``cc``/``gcc``/``clang`` on the PATH."""
    for name in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def python_library() -> str | None:
    """This interpreter's shared libpython (the shim loads it in a host without Python), or None
    for a statically linked interpreter."""
    import sysconfig

    if not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        return None
    name = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY")
    folder = sysconfig.get_config_var("LIBDIR")
    if not name or not folder or not (Path(folder) / name).is_file():
        return None
    return str(Path(folder) / name)


def build_shim(model_identifier: str, dest: Path, time_value_reference: int | None = None) -> Path:
    """Compile the shim for an FMU whose model identifier is ``model_identifier`` into ``dest``
    (a ``.so`` path); it forwards to ``<model_identifier>_python.so`` beside it, and in a host
    without Python loads this interpreter's libpython and names this interpreter
    (``sys.executable``, so a virtual environment's packages are found).  Raises
    :class:`NativeBuildError` naming the compiler's error.  ``time_value_reference``: the FMI 3.0
    ``time`` variable's (:mod:`.fmi3`), answered by the shim."""
    if platform_folder() is None:
        raise NativeBuildError("<native FMU>", "platform", sys.platform, "the native shim is built on 64-bit Linux")
    cc = compiler()
    if cc is None:
        raise NativeBuildError(
            "<native FMU>",
            "compiler",
            None,
            "a C compiler (cc, gcc or clang on the PATH, or $CC) to build the native shim",
        )
    if not model_identifier.isidentifier():
        raise NativeBuildError("<native FMU>", "model_identifier", model_identifier, "a C identifier")
    with tempfile.TemporaryDirectory(prefix="offhighway-shim-") as tmp:
        out = Path(tmp) / "shim.so"
        defines = {
            "IMPL_NAME": f"{model_identifier}{IMPL_SUFFIX}.so",
            "PYTHON_LIB": python_library() or "",
            "PYTHON_EXE": sys.executable or "",
        }
        for name, value in defines.items():
            if '"' in value or "\\" in value:
                raise NativeBuildError("<native FMU>", name, value, "a path without quotes or backslashes")
        numbers = [] if time_value_reference is None else [f"-DTIME_VR={int(time_value_reference)}u"]
        cmd = [
            cc,
            "-O2",
            "-shared",
            "-fPIC",
            "-fvisibility=hidden",
            *(f'-D{name}="{value}"' for name, value in defines.items()),
            *numbers,
            "-o",
            str(out),
            str(SHIM_SOURCE),
            "-ldl",
            "-lpthread",
        ]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if proc.returncode != 0:
            raise NativeBuildError(
                str(SHIM_SOURCE), "compile", proc.returncode, f"{' '.join(cmd)} failed: {proc.stderr.strip()[-2000:]}"
            )
        dest.write_bytes(out.read_bytes())
    return dest


# ---------------------------------------------------------------------- the slave's side
class NativeLink:
    """The slave's handle on the shim that loaded it: found at instantiation (the shim exports
    ``offhighway_native_current``, the instance it is creating), attached once the run exists."""

    def __init__(self, lib, instance: int):
        self._lib, self._instance = lib, instance
        self.attached = False
        self._keep = ()

    @classmethod
    def find(cls, resources) -> "NativeLink | None":
        """The link of the FMU whose resources folder is ``resources``, or None for a plain
        pythonfmu FMU (no shim in its binaries folder, or a host that loaded the binary from
        elsewhere)."""
        folder = platform_folder()
        if folder is None or resources is None:
            return None
        from .contents import MODEL_NAME
        from .fmi3 import PLATFORM

        # a native FMU's shim has pythonfmu's binary beside it (a plain FMU's binary is pythonfmu's)
        paths = [Path(resources).parent / "binaries" / f / f"{MODEL_NAME}.so" for f in (folder, PLATFORM)]
        path = next((p for p in paths if p.is_file() and p.with_name(f"{MODEL_NAME}{IMPL_SUFFIX}.so").is_file()), None)
        if path is None:
            return None
        try:
            lib = ctypes.CDLL(str(path))
            current = lib.offhighway_native_current
        except (OSError, AttributeError):
            return None
        current.restype = ctypes.c_void_p
        instance = current()
        if not instance:
            return None
        lib.offhighway_native_attach.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.offhighway_native_attach.restype = ctypes.c_int
        lib.offhighway_native_detach.argtypes = [ctypes.c_void_p]
        lib.offhighway_native_detach.restype = None
        lib.offhighway_native_bind.argtypes = [ctypes.c_void_p, ctypes.c_void_p]
        lib.offhighway_native_bind.restype = None
        return cls(lib, instance)

    def bind(self, ints) -> None:
        """Hand the shim the slave's shared flags ``ints`` (int64, :data:`N_INTS`; the caller keeps
        them alive as long as the slave lives): from here the shim reads the slave's verdict
        (:data:`I_VERDICT`) after each call it forwards."""
        self._flags = ints
        self._lib.offhighway_native_bind(self._instance, ints.ctypes.data)

    def attach(self, run, ints, reals, out_cols, n_out: int, out0: int, keep=()) -> None:
        """Hand the shim the context of ``run``, the output columns (int64, the row's column of
        each output in value-reference order) and the first output's value reference; ``keep``:
        the slave's arrays the context points into.  The run's arrays (:func:`run_arrays`) and
        ``keep`` are held here as long as the link is attached."""
        handle = np.array(
            [ints.ctypes.data, reals.ctypes.data, out_cols.ctypes.data, n_out, out0, native_step().address],
            dtype=np.int64,
        )
        self._bound = run_arrays(run)
        self._keep = (ints, reals, out_cols, handle, self._bound) + tuple(keep)
        if self._lib.offhighway_native_attach(self._instance, handle.ctypes.data) != 0:  # pragma: no cover
            self._keep = ()
            return
        self.attached = True

    def bound_to(self, run) -> bool:
        """Whether the context still points into ``run``'s arrays (a run that rebinds one, e.g. by
        ``reset``, must be attached again)."""
        if not self.attached:
            return False
        now = run_arrays(run)
        return all(now[name] is a for name, a in self._bound.items())

    def detach(self) -> None:
        """The shim forwards every call to Python again."""
        if self.attached:
            self._lib.offhighway_native_detach(self._instance)
            self.attached = False
            self._keep = ()
