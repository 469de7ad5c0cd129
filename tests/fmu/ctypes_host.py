"""A host that drives an FMU's binary through ctypes the way a C host does (no FMPy), run as a
script in its own process by the robustness tests, so that a crash is an exit status and not the
test process's death.

``python ctypes_host.py BINARY RESOURCES GUID VERSION VR_JSON``: instantiates the FMU (FMI 2.0 or
3.0 co-simulation), makes the fuzz campaign's bad calls (three refused parameter values, an
unknown value reference, doStep at NaN, huge and negative steps, calls out of their state), then
a good sequence, and alongside a reference instance that makes only the good calls; prints one
JSON object: ``calls`` (each call's name and FMI status), ``outputs`` and ``reference`` (the
output read after each good step), ``messages`` (the logged messages with their status).
"""

from __future__ import annotations

import ctypes as C
import json
import math
import sys

STEPS, H = 5, 0.01
BAD_VR = 0xFFFFFFFF


def main(binary, resources, guid, version, vr_json):
    vr = json.loads(vr_json)
    lib = C.CDLL(binary)
    messages = []
    fmi3 = version == "3"
    u32 = C.c_uint32
    if fmi3:
        LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)

        def log(env, status, category, message):
            messages.append([status, message.decode(errors="replace")])

        logger = LOG(log)
        lib.fmi3InstantiateCoSimulation.restype = C.c_void_p
        lib.fmi3InstantiateCoSimulation.argtypes = [
            C.c_char_p,
            C.c_char_p,
            C.c_char_p,
            C.c_bool,
            C.c_bool,
            C.c_bool,
            C.c_bool,
            C.c_void_p,
            C.c_size_t,
            C.c_void_p,
            LOG,
            C.c_void_p,
        ]
        for name in ("fmi3ExitInitializationMode", "fmi3Terminate"):
            getattr(lib, name).argtypes = [C.c_void_p]
        lib.fmi3EnterInitializationMode.argtypes = [C.c_void_p, C.c_bool, C.c_double, C.c_double, C.c_bool, C.c_double]
        lib.fmi3SetFloat64.argtypes = [C.c_void_p, C.POINTER(u32), C.c_size_t, C.POINTER(C.c_double), C.c_size_t]
        lib.fmi3GetFloat64.argtypes = lib.fmi3SetFloat64.argtypes
        b = C.POINTER(C.c_bool)
        lib.fmi3DoStep.argtypes = [C.c_void_p, C.c_double, C.c_double, C.c_bool, b, b, b, C.POINTER(C.c_double)]
        lib.fmi3FreeInstance.argtypes = [C.c_void_p]
        lib.fmi3FreeInstance.restype = None

        def instantiate(name):
            return lib.fmi3InstantiateCoSimulation(
                name.encode(), guid.encode(), resources.encode(), False, True, False, False, None, 0, None, logger, None
            )

        def setup_enter(c):
            return [("enterInitializationMode", lib.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0))]

        def enter(c):
            return lib.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0)

        def exit_(c):
            return lib.fmi3ExitInitializationMode(c)

        def set_(c, refs, values):
            n = len(refs)
            return lib.fmi3SetFloat64(c, (u32 * n)(*refs), n, (C.c_double * n)(*values), n)

        def get(c, refs):
            n = len(refs)
            out = (C.c_double * n)()
            st = lib.fmi3GetFloat64(c, (u32 * n)(*refs), n, out, n)
            return st, list(out)

        def step(c, t, dt):
            flags = [C.c_bool() for _ in range(3)]
            last = C.c_double()
            return lib.fmi3DoStep(c, t, dt, True, *(C.byref(f) for f in flags), C.byref(last))

        def terminate(c):
            return lib.fmi3Terminate(c)

        def free(c):
            lib.fmi3FreeInstance(c)
    else:
        LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)

        def log(env, name, status, category, message):
            messages.append([status, message.decode(errors="replace")])

        class Callbacks(C.Structure):
            _fields_ = [
                ("logger", LOG),
                ("allocateMemory", C.c_void_p),
                ("freeMemory", C.c_void_p),
                ("stepFinished", C.c_void_p),
                ("componentEnvironment", C.c_void_p),
            ]

        libc = C.CDLL(None)
        cb = Callbacks(LOG(log), C.cast(libc.calloc, C.c_void_p), C.cast(libc.free, C.c_void_p), None, None)
        lib.fmi2Instantiate.restype = C.c_void_p
        lib.fmi2Instantiate.argtypes = [
            C.c_char_p,
            C.c_int,
            C.c_char_p,
            C.c_char_p,
            C.POINTER(Callbacks),
            C.c_int,
            C.c_int,
        ]
        for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate"):
            getattr(lib, name).argtypes = [C.c_void_p]
        lib.fmi2SetupExperiment.argtypes = [C.c_void_p, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]
        lib.fmi2SetReal.argtypes = [C.c_void_p, C.POINTER(u32), C.c_size_t, C.POINTER(C.c_double)]
        lib.fmi2GetReal.argtypes = lib.fmi2SetReal.argtypes
        lib.fmi2DoStep.argtypes = [C.c_void_p, C.c_double, C.c_double, C.c_int]
        lib.fmi2FreeInstance.argtypes = [C.c_void_p]
        lib.fmi2FreeInstance.restype = None

        def instantiate(name):
            return lib.fmi2Instantiate(name.encode(), 1, guid.encode(), resources.encode(), C.byref(cb), 0, 1)

        def setup_enter(c):
            return [
                ("setupExperiment", lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
                ("enterInitializationMode", lib.fmi2EnterInitializationMode(c)),
            ]

        def enter(c):
            return lib.fmi2EnterInitializationMode(c)

        def exit_(c):
            return lib.fmi2ExitInitializationMode(c)

        def set_(c, refs, values):
            n = len(refs)
            return lib.fmi2SetReal(c, (u32 * n)(*refs), n, (C.c_double * n)(*values))

        def get(c, refs):
            n = len(refs)
            out = (C.c_double * n)()
            return lib.fmi2GetReal(c, (u32 * n)(*refs), n, out), list(out)

        def step(c, t, dt):
            return lib.fmi2DoStep(c, t, dt, 1)

        def terminate(c):
            return lib.fmi2Terminate(c)

        def free(c):
            lib.fmi2FreeInstance(c)

    calls = []

    def call(name, status):
        calls.append([name, int(status)])
        sys.stdout.flush()

    c = instantiate("fuzzed")
    ref = instantiate("reference")
    if not c or not ref:
        print(json.dumps({"error": "instantiate failed", "messages": messages}))
        return 1
    for name, st in setup_enter(c):
        call(name, st)
    setup_enter(ref)
    m_sp, out = vr["masses.m_sp"], vr["chassis.x"]
    for bad in (-1.0, -2.0, -3.0):
        call("setReal masses.m_sp", set_(c, [m_sp], [bad]))
    call("setReal 0xFFFFFFFF", set_(c, [BAD_VR], [0.5]))
    call("getReal 0xFFFFFFFF", get(c, [BAD_VR])[0])
    call("setReal an output", set_(c, [out], [1.0]))
    call("setReal masses.m_sp good", set_(c, [m_sp], [4600.0]))
    set_(ref, [m_sp], [4600.0])
    call("exitInitializationMode", exit_(c))
    exit_(ref)
    call("enterInitializationMode again", enter(c))
    for name, t, dt in (
        ("doStep t=NaN", math.nan, H),
        ("doStep dt=1e300", 0.0, 1e300),
        ("doStep dt=1e5", 0.0, 1e5),
        ("doStep dt=-h", 0.0, -H),
        ("doStep dt=NaN", 0.0, math.nan),
        ("doStep t=0.5", 0.5, H),
    ):
        call(name, step(c, t, dt))
    call("setReal masses.m_sp after init", set_(c, [m_sp], [4000.0]))
    outputs, reference = [], []
    for k in range(STEPS):
        for inst, rows in ((c, outputs), (ref, reference)):
            st = set_(inst, [vr["drive_torque"], vr["rack"]], [2000.0, 0.01])
            if inst == c:
                call("setReal inputs", st)
            st = step(inst, k * H, H)
            if inst == c:
                call("doStep", st)
            st, values = get(inst, [out, vr["tire_fl.fz"]])
            if inst == c:
                call("getReal outputs", st)
            rows.append(values)
    call("terminate", terminate(c))
    call("doStep after terminate", step(c, STEPS * H, H))
    call("setReal after terminate", set_(c, [vr["rack"]], [0.0]))
    call("getReal after terminate", get(c, [out])[0])
    call("terminate again", terminate(c))
    terminate(ref)
    free(c)
    free(ref)
    print(json.dumps({"calls": calls, "outputs": outputs, "reference": reference, "messages": messages}))
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
