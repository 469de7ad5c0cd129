/*
 * The native shim of an offhighway FMU (FMI 2.0 co-simulation, 64-bit Linux).
 *
 * It is the FMU's binary, <modelIdentifier>.so; pythonfmu's binary sits beside it as
 * IMPL_NAME (<modelIdentifier>_python.so) and runs the Python slave.  Every FMI call is
 * forwarded to it, except, while the slave has attached a run (offhighway_native_attach):
 *   - fmi2SetReal of inputs only: the values go into the slave's input vector;
 *   - fmi2GetReal of inputs and outputs only: from that vector and the run's output row, the
 *     outputs evaluated first by the compiled step when an input was set since;
 *   - fmi2DoStep: the compiled step (a numba cfunc over the run's arrays).
 * When the compiled step declines (an input out of bounds, a step that is not a whole number of
 * model steps, a run that failed), the call is forwarded to Python, which logs and answers it.
 * The slave finds its instance through offhighway_native_current() while fmi2Instantiate is
 * forwarded.  See offhighway/fmu/native.py for the context's layout; the slots below match it.
 *
 * pythonfmu's binary expects Python's symbols in the process (a Python host).  In any other host
 * the shim first loads the exporting machine's libpython (PYTHON_LIB, or $OFFHIGHWAY_LIBPYTHON)
 * globally and names the exporting environment's interpreter (PYTHON_EXE, or
 * $OFFHIGHWAY_PYTHON) as the program, so the embedded interpreter finds that environment's
 * packages (a virtual environment included) when pythonfmu's binary starts it.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <wchar.h>

#ifndef IMPL_NAME
#error "IMPL_NAME (the forwarded binary's file name) must be defined"
#endif
#ifndef PYTHON_LIB
#define PYTHON_LIB ""
#endif
#ifndef PYTHON_EXE
#define PYTHON_EXE ""
#endif

#define EXPORT __attribute__((visibility("default")))

/* FMI 2.0 types (fmi2TypesPlatform.h, fmi2FunctionTypes.h) */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* the context's slots (offhighway/fmu/native.py) */
enum { I_MODE = 0, I_K = 1, I_DIRTY = 2, I_N_IN = 7, I_ARRAYS = 8 };
enum { A_INPUTS = I_ARRAYS + 3 * 0, A_ROW = I_ARRAYS + 3 * 18 };
enum { R_T = 0, R_DT = 1 };
enum { MODE_STEP = 0, MODE_OUTPUTS = 1 };
enum { NATIVE_OK = 0 };

typedef int64_t (*native_fn)(int64_t *, double *);

typedef struct {
    fmi2Component impl;      /* pythonfmu's instance */
    native_fn step;          /* NULL: forward everything */
    int64_t *ints;
    double *reals;
    const int64_t *out_cols;
    int64_t n_in, out0, n_out;
    double *inputs;
    const double *row;
    int64_t native_steps, forwarded_steps;   /* communication steps taken by each side */
} Instance;

/* the forwarded binary's functions */
static void *impl_lib;
#define IMPL(name) static name##TYPE *impl_##name
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
typedef fmi2Component fmi2InstantiateTYPE(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
                                          fmi2Boolean, fmi2Boolean);
typedef void fmi2FreeInstanceTYPE(fmi2Component);
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
typedef fmi2Status fmi2ComponentOnlyTYPE(fmi2Component);
typedef fmi2Status fmi2GetRealTYPE(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component, const fmi2ValueReference[], size_t, fmi2Integer[]);
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component, const fmi2ValueReference[], size_t, fmi2Boolean[]);
typedef fmi2Status fmi2GetStringTYPE(fmi2Component, const fmi2ValueReference[], size_t, fmi2String[]);
typedef fmi2Status fmi2SetRealTYPE(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[]);
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Boolean[]);
typedef fmi2Status fmi2SetStringTYPE(fmi2Component, const fmi2ValueReference[], size_t, const fmi2String[]);
typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component, fmi2FMUstate *);
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component, fmi2FMUstate);
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component, fmi2FMUstate *);
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component, fmi2FMUstate, size_t *);
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t);
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate *);
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(fmi2Component, const fmi2ValueReference[], size_t,
                                                    const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[]);
typedef fmi2Status fmi2SetRealInputDerivativesTYPE(fmi2Component, const fmi2ValueReference[], size_t,
                                                   const fmi2Integer[], const fmi2Real[]);
typedef fmi2Status fmi2GetRealOutputDerivativesTYPE(fmi2Component, const fmi2ValueReference[], size_t,
                                                    const fmi2Integer[], fmi2Real[]);
typedef fmi2Status fmi2DoStepTYPE(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component, const fmi2StatusKind, fmi2Status *);
typedef fmi2Status fmi2GetRealStatusTYPE(fmi2Component, const fmi2StatusKind, fmi2Real *);
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component, const fmi2StatusKind, fmi2Integer *);
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component, const fmi2StatusKind, fmi2Boolean *);
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component, const fmi2StatusKind, fmi2String *);

IMPL(fmi2SetDebugLogging); IMPL(fmi2Instantiate); IMPL(fmi2FreeInstance); IMPL(fmi2SetupExperiment);
static fmi2ComponentOnlyTYPE *impl_fmi2EnterInitializationMode, *impl_fmi2ExitInitializationMode,
    *impl_fmi2Terminate, *impl_fmi2Reset, *impl_fmi2CancelStep;
IMPL(fmi2GetReal); IMPL(fmi2GetInteger); IMPL(fmi2GetBoolean); IMPL(fmi2GetString);
IMPL(fmi2SetReal); IMPL(fmi2SetInteger); IMPL(fmi2SetBoolean); IMPL(fmi2SetString);
IMPL(fmi2GetFMUstate); IMPL(fmi2SetFMUstate); IMPL(fmi2FreeFMUstate); IMPL(fmi2SerializedFMUstateSize);
IMPL(fmi2SerializeFMUstate); IMPL(fmi2DeSerializeFMUstate); IMPL(fmi2GetDirectionalDerivative);
IMPL(fmi2SetRealInputDerivatives); IMPL(fmi2GetRealOutputDerivatives); IMPL(fmi2DoStep);
IMPL(fmi2GetStatus); IMPL(fmi2GetRealStatus); IMPL(fmi2GetIntegerStatus); IMPL(fmi2GetBooleanStatus);
IMPL(fmi2GetStringStatus);

/* the instance being created while fmi2Instantiate is forwarded (the slave asks for it) */
static __thread Instance *creating;

EXPORT void *offhighway_native_current(void) { return creating; }

/* handle: ints, reals, out_cols addresses, n_out, out0, the compiled step's address */
EXPORT int offhighway_native_attach(void *instance, const int64_t *handle)
{
    Instance *I = instance;
    if (I == NULL || handle == NULL) return 1;
    I->ints = (int64_t *)(intptr_t)handle[0];
    I->reals = (double *)(intptr_t)handle[1];
    I->out_cols = (const int64_t *)(intptr_t)handle[2];
    I->n_out = handle[3];
    I->out0 = handle[4];
    I->n_in = I->ints[I_N_IN];
    I->inputs = (double *)(intptr_t)I->ints[A_INPUTS];
    I->row = (const double *)(intptr_t)I->ints[A_ROW];
    I->step = (native_fn)(intptr_t)handle[5];
    return 0;
}

/* which 0: the communication steps the compiled step took; 1: those forwarded to Python */
EXPORT int64_t offhighway_native_count(void *instance, int which)
{
    const Instance *I = instance;
    if (I == NULL) return -1;
    return which == 0 ? I->native_steps : I->forwarded_steps;
}

EXPORT void offhighway_native_detach(void *instance)
{
    Instance *I = instance;
    if (I != NULL) I->step = NULL;
}

/* in a host without Python: the exporting machine's libpython loaded globally and its
 * environment's interpreter named as the program (before pythonfmu's binary starts Python);
 * 0 on success or when the host has Python already */
static int ensure_python(char *why, size_t why_size)
{
    const char *lib, *exe;
    void *h;
    int (*is_initialized)(void);
    void (*set_program_name)(const wchar_t *);
    wchar_t *(*decode_locale)(const char *, size_t *);
    if (dlsym(RTLD_DEFAULT, "Py_IsInitialized") != NULL) return 0;
    lib = getenv("OFFHIGHWAY_LIBPYTHON");
    if (lib == NULL || *lib == 0) lib = PYTHON_LIB;
    if (*lib == 0) {
        strncpy(why, "the host has no Python and the FMU names no libpython (exported with a static Python; "
                "set OFFHIGHWAY_LIBPYTHON)", why_size - 1);
        return 1;
    }
    h = dlopen(lib, RTLD_NOW | RTLD_GLOBAL);
    if (h == NULL) {
        const char *e = dlerror();
        strncpy(why, e ? e : "dlopen of libpython failed", why_size - 1);
        return 1;
    }
    is_initialized = (int (*)(void))dlsym(h, "Py_IsInitialized");
    set_program_name = (void (*)(const wchar_t *))dlsym(h, "Py_SetProgramName");
    decode_locale = (wchar_t *(*)(const char *, size_t *))dlsym(h, "Py_DecodeLocale");
    exe = getenv("OFFHIGHWAY_PYTHON");
    if (exe == NULL || *exe == 0) exe = PYTHON_EXE;
    if (is_initialized && !is_initialized() && set_program_name && decode_locale && *exe) {
        wchar_t *name = decode_locale(exe, NULL);     /* kept for the process: Python holds it */
        if (name != NULL) set_program_name(name);
    }
    return 0;
}

/* load the forwarded binary (beside this one) and its functions; 0 on success */
static int load_impl(char *why, size_t why_size)
{
    Dl_info info;
    char path[4096];
    const char *slash;
    size_t dir;
    if (impl_lib != NULL) return 0;
    if (!dladdr((void *)&load_impl, &info) || info.dli_fname == NULL) {
        strncpy(why, "cannot locate the shim's own file (dladdr)", why_size - 1);
        return 1;
    }
    slash = strrchr(info.dli_fname, '/');
    dir = slash ? (size_t)(slash - info.dli_fname + 1) : 0;
    if (dir + sizeof(IMPL_NAME) > sizeof(path)) {
        strncpy(why, "path of the FMU's binaries folder too long", why_size - 1);
        return 1;
    }
    memcpy(path, info.dli_fname, dir);
    memcpy(path + dir, IMPL_NAME, sizeof(IMPL_NAME));
    if (ensure_python(why, why_size) != 0) return 1;
    impl_lib = dlopen(path, RTLD_LAZY | RTLD_LOCAL);
    if (impl_lib == NULL) {
        const char *e = dlerror();
        strncpy(why, e ? e : "dlopen failed", why_size - 1);
        return 1;
    }
#define LOAD(name) impl_##name = (void *)dlsym(impl_lib, #name)
    LOAD(fmi2SetDebugLogging); LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment);
    LOAD(fmi2EnterInitializationMode); LOAD(fmi2ExitInitializationMode); LOAD(fmi2Terminate); LOAD(fmi2Reset);
    LOAD(fmi2CancelStep); LOAD(fmi2GetReal); LOAD(fmi2GetInteger); LOAD(fmi2GetBoolean); LOAD(fmi2GetString);
    LOAD(fmi2SetReal); LOAD(fmi2SetInteger); LOAD(fmi2SetBoolean); LOAD(fmi2SetString); LOAD(fmi2GetFMUstate);
    LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate); LOAD(fmi2SerializedFMUstateSize); LOAD(fmi2SerializeFMUstate);
    LOAD(fmi2DeSerializeFMUstate); LOAD(fmi2GetDirectionalDerivative); LOAD(fmi2SetRealInputDerivatives);
    LOAD(fmi2GetRealOutputDerivatives); LOAD(fmi2DoStep); LOAD(fmi2GetStatus); LOAD(fmi2GetRealStatus);
    LOAD(fmi2GetIntegerStatus); LOAD(fmi2GetBooleanStatus); LOAD(fmi2GetStringStatus);
#undef LOAD
    if (impl_fmi2Instantiate == NULL || impl_fmi2DoStep == NULL) {
        strncpy(why, IMPL_NAME " lacks the FMI 2.0 functions", why_size - 1);
        dlclose(impl_lib);
        impl_lib = NULL;
        return 1;
    }
    return 0;
}

#define IMPL_OF(c) (((Instance *)(c))->impl)
#define FORWARD(name, ...) return impl_##name ? impl_##name(__VA_ARGS__) : fmi2Error

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                     fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                     fmi2Boolean visible, fmi2Boolean loggingOn)
{
    char why[512] = {0};
    Instance *I;
    if (load_impl(why, sizeof(why)) != 0) {
        if (functions != NULL && functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Fatal, "logStatusFatal",
                              "offhighway native FMU: cannot load " IMPL_NAME ": %s", why);
        return NULL;
    }
    I = calloc(1, sizeof(Instance));
    if (I == NULL) return NULL;
    creating = I;
    I->impl = impl_fmi2Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, visible,
                                   loggingOn);
    creating = NULL;
    if (I->impl == NULL) {
        free(I);
        return NULL;
    }
    return I;
}

EXPORT void fmi2FreeInstance(fmi2Component c)
{
    Instance *I = c;
    if (I == NULL) return;
    I->step = NULL;
    if (impl_fmi2FreeInstance) impl_fmi2FreeInstance(I->impl);
    free(I);
}

EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[])
{ FORWARD(fmi2SetDebugLogging, IMPL_OF(c), on, n, categories); }

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stopDefined, fmi2Real stop)
{ FORWARD(fmi2SetupExperiment, IMPL_OF(c), tolDefined, tol, start, stopDefined, stop); }

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { FORWARD(fmi2EnterInitializationMode, IMPL_OF(c)); }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { FORWARD(fmi2ExitInitializationMode, IMPL_OF(c)); }

EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    ((Instance *)c)->step = NULL;
    FORWARD(fmi2Terminate, IMPL_OF(c));
}

EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    ((Instance *)c)->step = NULL;
    FORWARD(fmi2Reset, IMPL_OF(c));
}

/* 1 when every value reference is an input (outputs_too: or an output) */
static int native_refs(const Instance *I, const fmi2ValueReference vr[], size_t nvr, int outputs_too)
{
    size_t i;
    for (i = 0; i < nvr; i++) {
        int64_t v = (int64_t)vr[i];
        if (v < I->n_in) continue;
        if (outputs_too && v >= I->out0 && v < I->out0 + I->n_out) continue;
        return 0;
    }
    return 1;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    Instance *I = c;
    if (I->step != NULL && native_refs(I, vr, nvr, 1)) {
        size_t i;
        int ok = 1;
        if (I->ints[I_DIRTY]) {
            I->ints[I_MODE] = MODE_OUTPUTS;
            ok = I->step(I->ints, I->reals) == NATIVE_OK;
        }
        if (ok) {
            for (i = 0; i < nvr; i++) {
                int64_t v = (int64_t)vr[i];
                value[i] = v < I->n_in ? I->inputs[v] : I->row[I->out_cols[v - I->out0]];
            }
            return fmi2OK;
        }
    }
    FORWARD(fmi2GetReal, I->impl, vr, nvr, value);
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    Instance *I = c;
    if (I->step != NULL && native_refs(I, vr, nvr, 0)) {
        size_t i;
        for (i = 0; i < nvr; i++) I->inputs[vr[i]] = value[i];
        if (nvr > 0) I->ints[I_DIRTY] = 1;
        return fmi2OK;
    }
    FORWARD(fmi2SetReal, I->impl, vr, nvr, value);
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real dt, fmi2Boolean noSetPrior)
{
    Instance *I = c;
    if (I->step != NULL) {
        I->reals[R_T] = t;
        I->reals[R_DT] = dt;
        I->ints[I_MODE] = MODE_STEP;
        if (I->step(I->ints, I->reals) == NATIVE_OK) {
            I->native_steps++;
            return fmi2OK;
        }
    }
    I->forwarded_steps++;
    FORWARD(fmi2DoStep, I->impl, t, dt, noSetPrior);
}

EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{ FORWARD(fmi2GetInteger, IMPL_OF(c), vr, nvr, value); }
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{ FORWARD(fmi2GetBoolean, IMPL_OF(c), vr, nvr, value); }
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{ FORWARD(fmi2GetString, IMPL_OF(c), vr, nvr, value); }
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Integer value[])
{ FORWARD(fmi2SetInteger, IMPL_OF(c), vr, nvr, value); }
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Boolean value[])
{ FORWARD(fmi2SetBoolean, IMPL_OF(c), vr, nvr, value); }
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{ FORWARD(fmi2SetString, IMPL_OF(c), vr, nvr, value); }

EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { FORWARD(fmi2GetFMUstate, IMPL_OF(c), s); }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s)
{
    ((Instance *)c)->step = NULL;       /* the slave's state changes under the run: Python from here */
    FORWARD(fmi2SetFMUstate, IMPL_OF(c), s);
}
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { FORWARD(fmi2FreeFMUstate, IMPL_OF(c), s); }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size)
{ FORWARD(fmi2SerializedFMUstateSize, IMPL_OF(c), s, size); }
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte out[], size_t size)
{ FORWARD(fmi2SerializeFMUstate, IMPL_OF(c), s, out, size); }
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte in[], size_t size, fmi2FMUstate *s)
{ FORWARD(fmi2DeSerializeFMUstate, IMPL_OF(c), in, size, s); }
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference k[], size_t nk, const fmi2Real dk[],
                                               fmi2Real du[])
{ FORWARD(fmi2GetDirectionalDerivative, IMPL_OF(c), u, nu, k, nk, dk, du); }
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                              const fmi2Integer order[], const fmi2Real value[])
{ FORWARD(fmi2SetRealInputDerivatives, IMPL_OF(c), vr, nvr, order, value); }
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                               const fmi2Integer order[], fmi2Real value[])
{ FORWARD(fmi2GetRealOutputDerivatives, IMPL_OF(c), vr, nvr, order, value); }
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { FORWARD(fmi2CancelStep, IMPL_OF(c)); }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v)
{ FORWARD(fmi2GetStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v)
{ FORWARD(fmi2GetRealStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v)
{ FORWARD(fmi2GetIntegerStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v)
{ FORWARD(fmi2GetBooleanStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v)
{ FORWARD(fmi2GetStringStatus, IMPL_OF(c), s, v); }
