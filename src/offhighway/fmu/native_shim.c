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
 * The Python slave never raises (pythonfmu answers a Python exception with fmi2Fatal and frees the
 * slave's object): it leaves the status it refuses a call with in its flags' verdict slot
 * (offhighway_native_bind), and the shim answers the forwarded call with it (FORWARD_PY).
 * The slave finds its instance through offhighway_native_current() while fmi2Instantiate is
 * forwarded.  See offhighway/fmu/native.py for the context's layout; the slots below match it.
 *
 * pythonfmu's binary expects Python's symbols in the process (a Python host).  In any other host
 * the shim first loads the exporting machine's libpython (PYTHON_LIB, or $OFFHIGHWAY_LIBPYTHON)
 * globally and names the exporting environment's interpreter (PYTHON_EXE, or
 * $OFFHIGHWAY_PYTHON) as the program, so the embedded interpreter finds that environment's
 * packages (a virtual environment included) when pythonfmu's binary starts it.
 *
 * The same binary is an FMI 3.0 co-simulation FMU (the fmi3 functions at the end): each FMI 3.0
 * call is answered as its FMI 2.0 counterpart above (pythonfmu's binary speaks FMI 2.0 only), with
 * the FMI 3.0 independent variable, time, answered here (value reference TIME_VR).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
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
#ifndef TIME_VR
#define TIME_VR 0xFFFFFFFFu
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
enum { I_MODE = 0, I_K = 1, I_DIRTY = 2, I_N_IN = 7, I_VERDICT = 8, I_ARRAYS = 9 };
enum { A_INPUTS = I_ARRAYS + 3 * 0, A_ROW = I_ARRAYS + 3 * 18 };
enum { R_T = 0, R_DT = 1, R_T0 = 2, R_H = 3 };
enum { MODE_STEP = 0, MODE_OUTPUTS = 1 };
enum { NATIVE_OK = 1 };   /* 0: declined (and what a compiled callback that raised returns) */

typedef int64_t (*native_fn)(int64_t *, double *);

typedef struct {
    fmi2Component impl;      /* pythonfmu's instance */
    native_fn step;          /* NULL: forward everything */
    int64_t *flags;          /* the slave's shared flags (offhighway_native_bind), NULL before */
    int64_t *ints;
    double *reals;
    const int64_t *out_cols;
    int64_t n_in, out0, n_out;
    double *inputs;
    const double *row;
    int64_t native_steps, forwarded_steps;   /* communication steps taken by each side */
    int64_t native_gets, native_sets;         /* getReal / setReal calls answered here */
    /* FMI 3.0: the host's logger and environment, the FMI 2.0 callbacks handed to pythonfmu's
     * binary (they point back here), the current time [s] */
    void (*log3)(void *, int, const char *, const char *);
    void *env3;
    fmi2CallbackFunctions cb2;
    double time;
    /* FMI 2.0: the host's callbacks and the instance's name (for the messages logged here) */
    fmi2CallbackFunctions host_cb;
    char name[128];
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

/* which 0: the communication steps the compiled step took; 1: those forwarded to Python;
 * 2: the getReal calls answered here; 3: the setReal calls answered here */
EXPORT int64_t offhighway_native_count(void *instance, int which)
{
    const Instance *I = instance;
    if (I == NULL) return -1;
    switch (which) {
    case 0: return I->native_steps;
    case 1: return I->forwarded_steps;
    case 2: return I->native_gets;
    case 3: return I->native_sets;
    default: return -1;
    }
}

/* the slave's shared flags: its verdict on each forwarded call is read from them */
EXPORT void offhighway_native_bind(void *instance, int64_t *flags)
{
    Instance *I = instance;
    if (I != NULL) I->flags = flags;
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

/* A call forwarded to the Python slave: the slave never raises (a Python exception is
 * pythonfmu's fmi2Fatal, and pythonfmu 0.7 frees the slave on it), it logs a refusal and leaves
 * the status it refuses with in its flags' verdict slot; the call's status is the worse of the
 * two. */
static void verdict_clear(Instance *I)
{
    if (I->flags != NULL) I->flags[I_VERDICT] = 0;
}

static fmi2Status verdict(Instance *I, fmi2Status st)
{
    if (I->flags != NULL) {
        int64_t v = I->flags[I_VERDICT];
        I->flags[I_VERDICT] = 0;
        if (st < fmi2Fatal && v > (int64_t)st && v <= (int64_t)fmi2Fatal) st = (fmi2Status)v;
    }
    return st;
}

#define FORWARD_PY(name, ...)                                           \
    do {                                                                \
        Instance *I_ = c;                                               \
        fmi2Status st_;                                                 \
        if (I_ == NULL) return fmi2Error;                               \
        if (impl_##name == NULL) return fmi2Error;                      \
        verdict_clear(I_);                                              \
        st_ = impl_##name(I_->impl, __VA_ARGS__);                       \
        return verdict(I_, st_);                                        \
    } while (0)
#define FORWARD_PY0(name)                                               \
    do {                                                                \
        Instance *I_ = c;                                               \
        fmi2Status st_;                                                 \
        if (I_ == NULL) return fmi2Error;                               \
        if (impl_##name == NULL) return fmi2Error;                      \
        verdict_clear(I_);                                              \
        st_ = impl_##name(I_->impl);                                    \
        return verdict(I_, st_);                                        \
    } while (0)

/* a call this FMU does not support, answered here (pythonfmu's Python side would raise) */
static fmi2Status refuse2(fmi2Component c, const char *function)
{
    Instance *I = c;
    char text[200];
    if (I == NULL) return fmi2Error;
    snprintf(text, sizeof(text), "OffhighwayRT: %s is not supported by this FMU", function);
    if (I->log3 != NULL) {
        I->log3(I->env3, fmi2Error, "logStatusError", text);
    } else if (I->host_cb.logger != NULL) {
        I->host_cb.logger(I->host_cb.componentEnvironment, I->name, fmi2Error, "logStatusError", "%s", text);
    }
    return fmi2Error;
}

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

/* pythonfmu's instance behind ``I`` (allocated by the caller, freed here on failure); I or NULL */
static pthread_mutex_t load_lock = PTHREAD_MUTEX_INITIALIZER;

static Instance *instantiate(Instance *I, fmi2String instanceName, fmi2String fmuGUID,
                             fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                             fmi2Boolean visible, fmi2Boolean loggingOn)
{
    char why[512] = {0};
    int failed;
    pthread_mutex_lock(&load_lock);          /* the first instantiations may come from several threads */
    failed = load_impl(why, sizeof(why));
    pthread_mutex_unlock(&load_lock);
    if (failed != 0) {
        if (functions != NULL && functions->logger != NULL)
            functions->logger(functions->componentEnvironment, instanceName, fmi2Fatal, "logStatusFatal",
                              "offhighway native FMU: cannot load " IMPL_NAME ": %s", why);
        free(I);
        return NULL;
    }
    if (instanceName != NULL) snprintf(I->name, sizeof(I->name), "%s", instanceName);
    creating = I;
    I->impl = impl_fmi2Instantiate(instanceName, fmi2CoSimulation, fmuGUID, fmuResourceLocation, functions,
                                   visible, loggingOn);
    creating = NULL;
    if (I->impl == NULL) {
        free(I);
        return NULL;
    }
    return I;
}

EXPORT fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                     fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                                     fmi2Boolean visible, fmi2Boolean loggingOn)
{
    Instance *I;
    if (fmuType != fmi2CoSimulation) return NULL;
    I = calloc(1, sizeof(Instance));
    if (I == NULL) return NULL;
    if (functions != NULL) I->host_cb = *functions;
    return instantiate(I, instanceName, fmuGUID, fmuResourceLocation, functions, visible, loggingOn);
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
{
    if (c == NULL) return fmi2Error;
    FORWARD(fmi2SetDebugLogging, IMPL_OF(c), on, n, categories);
}

EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined, fmi2Real tol, fmi2Real start,
                                      fmi2Boolean stopDefined, fmi2Real stop)
{ FORWARD_PY(fmi2SetupExperiment, tolDefined, tol, start, stopDefined, stop); }

EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { FORWARD_PY0(fmi2EnterInitializationMode); }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { FORWARD_PY0(fmi2ExitInitializationMode); }

EXPORT fmi2Status fmi2Terminate(fmi2Component c)
{
    if (c == NULL) return fmi2Error;
    ((Instance *)c)->step = NULL;
    FORWARD_PY0(fmi2Terminate);
}

EXPORT fmi2Status fmi2Reset(fmi2Component c)
{
    Instance *I = c;
    fmi2Status st;
    if (I == NULL) return fmi2Error;
    I->step = NULL;
    I->flags = NULL;             /* the old slave's: the new one binds its own */
    if (impl_fmi2Reset == NULL) return fmi2Error;
    creating = I;                /* pythonfmu builds a new slave, which finds this instance again */
    st = impl_fmi2Reset(I->impl);
    creating = NULL;
    return st;
}

/* 1 when every value reference is an input (outputs_too: or an output) */
static int native_refs(const Instance *I, const fmi2ValueReference vr[], size_t nvr, int outputs_too)
{
    size_t i;
    if (nvr > 0 && vr == NULL) return 0;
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
    if (I == NULL) return fmi2Error;
    if (I->step != NULL && native_refs(I, vr, nvr, 1) && (nvr == 0 || value != NULL)) {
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
            I->native_gets++;
            return fmi2OK;
        }
    }
    FORWARD_PY(fmi2GetReal, vr, nvr, value);
}

EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    Instance *I = c;
    if (I == NULL) return fmi2Error;
    if (I->step != NULL && native_refs(I, vr, nvr, 0) && (nvr == 0 || value != NULL)) {
        size_t i;
        for (i = 0; i < nvr; i++) I->inputs[vr[i]] = value[i];
        if (nvr > 0) I->ints[I_DIRTY] = 1;
        I->native_sets++;
        return fmi2OK;
    }
    FORWARD_PY(fmi2SetReal, vr, nvr, value);
}

EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real dt, fmi2Boolean noSetPrior)
{
    Instance *I = c;
    if (I == NULL) return fmi2Error;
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
    FORWARD_PY(fmi2DoStep, t, dt, noSetPrior);
}

/* the model has Real variables only: the slave refuses any other type's non-empty request */
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{ FORWARD_PY(fmi2GetInteger, vr, nvr, value); }
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{ FORWARD_PY(fmi2GetBoolean, vr, nvr, value); }
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{ FORWARD_PY(fmi2GetString, vr, nvr, value); }
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Integer value[])
{ FORWARD_PY(fmi2SetInteger, vr, nvr, value); }
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                 const fmi2Boolean value[])
{ FORWARD_PY(fmi2SetBoolean, vr, nvr, value); }
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{ FORWARD_PY(fmi2SetString, vr, nvr, value); }

/* canGetAndSetFMUstate="false": refused here (pythonfmu's state functions would raise in the
 * slave, whose variables have no Python attributes) */
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)s; return refuse2(c, "fmi2GetFMUstate"); }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)s; return refuse2(c, "fmi2SetFMUstate"); }
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s)
{ (void)s; return refuse2(c, "fmi2FreeFMUstate"); }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *size)
{ (void)s; (void)size; return refuse2(c, "fmi2SerializedFMUstateSize"); }
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte out[], size_t size)
{ (void)s; (void)out; (void)size; return refuse2(c, "fmi2SerializeFMUstate"); }
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte in[], size_t size, fmi2FMUstate *s)
{ (void)in; (void)size; (void)s; return refuse2(c, "fmi2DeSerializeFMUstate"); }
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                               const fmi2ValueReference k[], size_t nk, const fmi2Real dk[],
                                               fmi2Real du[])
{ (void)u; (void)nu; (void)k; (void)nk; (void)dk; (void)du; return refuse2(c, "fmi2GetDirectionalDerivative"); }
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                              const fmi2Integer order[], const fmi2Real value[])
{ (void)vr; (void)nvr; (void)order; (void)value; return refuse2(c, "fmi2SetRealInputDerivatives"); }
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                               const fmi2Integer order[], fmi2Real value[])
{ (void)vr; (void)nvr; (void)order; (void)value; return refuse2(c, "fmi2GetRealOutputDerivatives"); }
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return refuse2(c, "fmi2CancelStep"); }
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v)
{ if (c == NULL) return fmi2Error; FORWARD(fmi2GetStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v)
{
    Instance *I = c;
    if (I == NULL) return fmi2Error;
    if (I->step != NULL && s == fmi2LastSuccessfulTime && v != NULL) {
        *v = I->reals[R_T0] + (double)I->ints[I_K] * I->reals[R_H];     /* native steps move it */
        return fmi2OK;
    }
    FORWARD(fmi2GetRealStatus, IMPL_OF(c), s, v);
}
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v)
{ if (c == NULL) return fmi2Error; FORWARD(fmi2GetIntegerStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v)
{ if (c == NULL) return fmi2Error; FORWARD(fmi2GetBooleanStatus, IMPL_OF(c), s, v); }
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v)
{ if (c == NULL) return fmi2Error; FORWARD(fmi2GetStringStatus, IMPL_OF(c), s, v); }

/* ====================================================================== FMI 3.0 co-simulation */
typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef unsigned int fmi3ValueReference;
typedef double fmi3Float64;
typedef float fmi3Float32;
typedef int8_t fmi3Int8;
typedef uint8_t fmi3UInt8;
typedef int16_t fmi3Int16;
typedef uint16_t fmi3UInt16;
typedef int32_t fmi3Int32;
typedef uint32_t fmi3UInt32;
typedef int64_t fmi3Int64;
typedef uint64_t fmi3UInt64;
typedef bool fmi3Boolean;
typedef const char *fmi3String;
typedef uint8_t fmi3Byte;
typedef const fmi3Byte *fmi3Binary;
typedef bool fmi3Clock;
typedef int fmi3DependencyKind;
typedef int fmi3IntervalQualifier;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*fmi3LogMessageCallback)(void *, fmi3Status, fmi3String, fmi3String);
typedef void (*fmi3IntermediateUpdateCallback)(void *, fmi3Float64, fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                               fmi3Boolean, fmi3Boolean *, fmi3Float64 *);

/* pythonfmu's FMI 2.0 log messages, formatted, to the FMI 3.0 host's logger */
static void log2to3(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                    fmi2String message, ...)
{
    Instance *I = env;
    char text[4096];
    va_list ap;
    (void)name;
    if (I == NULL || I->log3 == NULL) return;
    va_start(ap, message);
    vsnprintf(text, sizeof(text), message ? message : "", ap);
    va_end(ap);
    I->log3(I->env3, status > fmi2Fatal ? (int)fmi3Warning : (int)status, category ? category : "", text);
}

static fmi3Status log3(Instance *I, fmi3Status status, const char *message)
{
    if (I != NULL && I->log3 != NULL) I->log3(I->env3, status, status == fmi3OK ? "logAll" : "logStatusError", message);
    return status;
}

EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance c, fmi3Boolean on, size_t n, const fmi3String categories[])
{ return (fmi3Status)fmi2SetDebugLogging(c, on, n, categories); }

EXPORT fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                                fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                                fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                                const fmi3ValueReference requiredIntermediateVariables[],
                                                size_t nRequiredIntermediateVariables, void *instanceEnvironment,
                                                fmi3LogMessageCallback logMessage,
                                                fmi3IntermediateUpdateCallback intermediateUpdate)
{
    Instance *I;
    char uri[4200];
    (void)requiredIntermediateVariables; (void)intermediateUpdate; (void)earlyReturnAllowed;
    I = calloc(1, sizeof(Instance));
    if (I == NULL) return NULL;
    I->log3 = (void (*)(void *, int, const char *, const char *))logMessage;
    I->env3 = instanceEnvironment;
    if (eventModeUsed || nRequiredIntermediateVariables > 0) {
        log3(I, fmi3Error, "offhighway native FMU: no event mode and no intermediate variables");
        free(I);
        return NULL;
    }
    if (resourcePath == NULL || snprintf(uri, sizeof(uri), "file://%s", resourcePath) >= (int)sizeof(uri)) {
        log3(I, fmi3Error, "offhighway native FMU: no resource path, or one too long");
        free(I);
        return NULL;
    }
    I->cb2.logger = (fmi2CallbackLogger)log2to3;
    I->cb2.allocateMemory = calloc;
    I->cb2.freeMemory = free;
    I->cb2.componentEnvironment = I;
    return instantiate(I, instanceName, instantiationToken, uri, &I->cb2, visible, loggingOn);
}

EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                                 fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                                 void *instanceEnvironment, fmi3LogMessageCallback logMessage)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError", "co-simulation only");
    return NULL;
}

EXPORT fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                                      fmi3String resourcePath, fmi3Boolean visible,
                                                      fmi3Boolean loggingOn, void *instanceEnvironment,
                                                      fmi3LogMessageCallback logMessage, void *clockUpdate,
                                                      void *lockPreemption, void *unlockPreemption)
{
    (void)instanceName; (void)instantiationToken; (void)resourcePath; (void)visible; (void)loggingOn;
    (void)clockUpdate; (void)lockPreemption; (void)unlockPreemption;
    if (logMessage) logMessage(instanceEnvironment, fmi3Error, "logStatusError", "co-simulation only");
    return NULL;
}

EXPORT void fmi3FreeInstance(fmi3Instance c) { fmi2FreeInstance(c); }

EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance c, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                              fmi3Float64 startTime, fmi3Boolean stopTimeDefined,
                                              fmi3Float64 stopTime)
{
    fmi2Status st;
    if (c == NULL) return fmi3Error;
    st = fmi2SetupExperiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
    if (st > fmi2Warning) return (fmi3Status)st;
    st = fmi2EnterInitializationMode(c);
    if (st <= fmi2Warning) ((Instance *)c)->time = startTime;
    return (fmi3Status)st;
}

EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance c) { return (fmi3Status)fmi2ExitInitializationMode(c); }
EXPORT fmi3Status fmi3EnterEventMode(fmi3Instance c) { return log3(c, fmi3Error, "no event mode"); }
EXPORT fmi3Status fmi3Terminate(fmi3Instance c) { return (fmi3Status)fmi2Terminate(c); }
EXPORT fmi3Status fmi3Reset(fmi3Instance c) { return (fmi3Status)fmi2Reset(c); }
/* without event mode a co-simulation instance is in step mode from exitInitializationMode on:
 * entering it (from event mode only) is not allowed */
EXPORT fmi3Status fmi3EnterStepMode(fmi3Instance c) { return log3(c, fmi3Error, "fmi3EnterStepMode: no event mode"); }

EXPORT fmi3Status fmi3GetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                                 size_t nValues)
{
    Instance *I = c;
    size_t i;
    if (I == NULL) return fmi3Error;
    if (nValues != nvr) return log3(I, fmi3Error, "fmi3GetFloat64: every variable is a scalar (nValues = nvr)");
    for (i = 0; i < nvr; i++)
        if (vr[i] == TIME_VR) break;
    if (i == nvr) return (fmi3Status)fmi2GetReal(c, vr, nvr, values);
    for (i = 0; i < nvr; i++) {          /* the time among them: one at a time */
        if (vr[i] == TIME_VR) {
            values[i] = I->time;
        } else {
            fmi2Status st = fmi2GetReal(c, &vr[i], 1, &values[i]);
            if (st > fmi2Warning) return (fmi3Status)st;
        }
    }
    return fmi3OK;
}

EXPORT fmi3Status fmi3SetFloat64(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                 const fmi3Float64 values[], size_t nValues)
{
    size_t i;
    if (nValues != nvr) return log3(c, fmi3Error, "fmi3SetFloat64: every variable is a scalar (nValues = nvr)");
    for (i = 0; i < nvr; i++)
        if (vr[i] == TIME_VR) return log3(c, fmi3Error, "fmi3SetFloat64: time is not settable");
    return (fmi3Status)fmi2SetReal(c, vr, nvr, values);
}

EXPORT fmi3Status fmi3DoStep(fmi3Instance c, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                             fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean *eventHandlingNeeded,
                             fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                             fmi3Float64 *lastSuccessfulTime)
{
    Instance *I = c;
    fmi2Status st;
    if (I == NULL) return fmi3Error;
    st = fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint);
    if (eventHandlingNeeded) *eventHandlingNeeded = false;
    if (terminateSimulation) *terminateSimulation = false;
    if (earlyReturn) *earlyReturn = false;
    if (st <= fmi2Warning) I->time = currentCommunicationPoint + communicationStepSize;
    if (lastSuccessfulTime) *lastSuccessfulTime = I->time;
    return (fmi3Status)st;
}

/* the model has Float64 variables only: any other type is an error for a non-empty request */
static fmi3Status no_variables(fmi3Instance c, size_t nvr, const char *function)
{
    char text[160];
    if (nvr == 0) return fmi3OK;
    snprintf(text, sizeof(text), "%s: the model has Float64 variables only", function);
    return log3(c, fmi3Error, text);
}

#define NO_GET(Name, T)                                                                                   \
    EXPORT fmi3Status fmi3Get##Name(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, T values[],  \
                                    size_t nValues)                                                       \
    { (void)vr; (void)values; (void)nValues; return no_variables(c, nvr, "fmi3Get" #Name); }
#define NO_SET(Name, T)                                                                                   \
    EXPORT fmi3Status fmi3Set##Name(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,            \
                                    const T values[], size_t nValues)                                     \
    { (void)vr; (void)values; (void)nValues; return no_variables(c, nvr, "fmi3Set" #Name); }
NO_GET(Float32, fmi3Float32) NO_GET(Int8, fmi3Int8) NO_GET(UInt8, fmi3UInt8) NO_GET(Int16, fmi3Int16)
NO_GET(UInt16, fmi3UInt16) NO_GET(Int32, fmi3Int32) NO_GET(UInt32, fmi3UInt32) NO_GET(Int64, fmi3Int64)
NO_GET(UInt64, fmi3UInt64) NO_GET(Boolean, fmi3Boolean) NO_GET(String, fmi3String)
NO_SET(Float32, fmi3Float32) NO_SET(Int8, fmi3Int8) NO_SET(UInt8, fmi3UInt8) NO_SET(Int16, fmi3Int16)
NO_SET(UInt16, fmi3UInt16) NO_SET(Int32, fmi3Int32) NO_SET(UInt32, fmi3UInt32) NO_SET(Int64, fmi3Int64)
NO_SET(UInt64, fmi3UInt64) NO_SET(Boolean, fmi3Boolean) NO_SET(String, fmi3String)

EXPORT fmi3Status fmi3GetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                                fmi3Binary values[], size_t nValues)
{ (void)vr; (void)valueSizes; (void)values; (void)nValues; return no_variables(c, nvr, "fmi3GetBinary"); }
EXPORT fmi3Status fmi3SetBinary(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                                const fmi3Binary values[], size_t nValues)
{ (void)vr; (void)valueSizes; (void)values; (void)nValues; return no_variables(c, nvr, "fmi3SetBinary"); }
EXPORT fmi3Status fmi3GetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
{ (void)vr; (void)values; return no_variables(c, nvr, "fmi3GetClock"); }
EXPORT fmi3Status fmi3SetClock(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
{ (void)vr; (void)values; return no_variables(c, nvr, "fmi3SetClock"); }

#define UNSUPPORTED(what) return log3(c, fmi3Error, what " is not supported by this FMU")
EXPORT fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance c, fmi3ValueReference vr, size_t *n)
{ (void)vr; (void)n; UNSUPPORTED("fmi3GetNumberOfVariableDependencies"); }
EXPORT fmi3Status fmi3GetVariableDependencies(fmi3Instance c, fmi3ValueReference dependent, size_t elementsDep[],
                                              fmi3ValueReference independents[], size_t elementsInd[],
                                              fmi3DependencyKind kinds[], size_t n)
{ (void)dependent; (void)elementsDep; (void)independents; (void)elementsInd; (void)kinds; (void)n;
  UNSUPPORTED("fmi3GetVariableDependencies"); }
EXPORT fmi3Status fmi3GetFMUState(fmi3Instance c, fmi3FMUState *s) { (void)s; UNSUPPORTED("fmi3GetFMUState"); }
EXPORT fmi3Status fmi3SetFMUState(fmi3Instance c, fmi3FMUState s) { (void)s; UNSUPPORTED("fmi3SetFMUState"); }
EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance c, fmi3FMUState *s) { (void)s; UNSUPPORTED("fmi3FreeFMUState"); }
EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance c, fmi3FMUState s, size_t *size)
{ (void)s; (void)size; UNSUPPORTED("fmi3SerializedFMUStateSize"); }
EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance c, fmi3FMUState s, fmi3Byte out[], size_t size)
{ (void)s; (void)out; (void)size; UNSUPPORTED("fmi3SerializeFMUState"); }
EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance c, const fmi3Byte in[], size_t size, fmi3FMUState *s)
{ (void)in; (void)size; (void)s; UNSUPPORTED("fmi3DeserializeFMUState"); }
EXPORT fmi3Status fmi3GetDirectionalDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                               const fmi3ValueReference k[], size_t nk, const fmi3Float64 seed[],
                                               size_t nseed, fmi3Float64 sens[], size_t nsens)
{ (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)nseed; (void)sens; (void)nsens;
  UNSUPPORTED("fmi3GetDirectionalDerivative"); }
EXPORT fmi3Status fmi3GetAdjointDerivative(fmi3Instance c, const fmi3ValueReference u[], size_t nu,
                                           const fmi3ValueReference k[], size_t nk, const fmi3Float64 seed[],
                                           size_t nseed, fmi3Float64 sens[], size_t nsens)
{ (void)u; (void)nu; (void)k; (void)nk; (void)seed; (void)nseed; (void)sens; (void)nsens;
  UNSUPPORTED("fmi3GetAdjointDerivative"); }
EXPORT fmi3Status fmi3EnterConfigurationMode(fmi3Instance c) { UNSUPPORTED("fmi3EnterConfigurationMode"); }
EXPORT fmi3Status fmi3ExitConfigurationMode(fmi3Instance c) { UNSUPPORTED("fmi3ExitConfigurationMode"); }
EXPORT fmi3Status fmi3GetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                         fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[])
{ (void)vr; (void)intervals; (void)qualifiers; return no_variables(c, nvr, "fmi3GetIntervalDecimal"); }
EXPORT fmi3Status fmi3GetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                          fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                          fmi3IntervalQualifier qualifiers[])
{ (void)vr; (void)counters; (void)resolutions; (void)qualifiers;
  return no_variables(c, nvr, "fmi3GetIntervalFraction"); }
EXPORT fmi3Status fmi3GetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                      fmi3Float64 shifts[])
{ (void)vr; (void)shifts; return no_variables(c, nvr, "fmi3GetShiftDecimal"); }
EXPORT fmi3Status fmi3GetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                       fmi3UInt64 counters[], fmi3UInt64 resolutions[])
{ (void)vr; (void)counters; (void)resolutions; return no_variables(c, nvr, "fmi3GetShiftFraction"); }
EXPORT fmi3Status fmi3SetIntervalDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                         const fmi3Float64 intervals[])
{ (void)vr; (void)intervals; return no_variables(c, nvr, "fmi3SetIntervalDecimal"); }
EXPORT fmi3Status fmi3SetIntervalFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                          const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{ (void)vr; (void)counters; (void)resolutions; return no_variables(c, nvr, "fmi3SetIntervalFraction"); }
EXPORT fmi3Status fmi3SetShiftDecimal(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                      const fmi3Float64 shifts[])
{ (void)vr; (void)shifts; return no_variables(c, nvr, "fmi3SetShiftDecimal"); }
EXPORT fmi3Status fmi3SetShiftFraction(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                       const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
{ (void)vr; (void)counters; (void)resolutions; return no_variables(c, nvr, "fmi3SetShiftFraction"); }
EXPORT fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance c) { UNSUPPORTED("fmi3EvaluateDiscreteStates"); }
EXPORT fmi3Status fmi3UpdateDiscreteStates(fmi3Instance c, fmi3Boolean *needUpdate, fmi3Boolean *terminate,
                                           fmi3Boolean *nominalsChanged, fmi3Boolean *valuesChanged,
                                           fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
{ (void)needUpdate; (void)terminate; (void)nominalsChanged; (void)valuesChanged; (void)nextEventTimeDefined;
  (void)nextEventTime; UNSUPPORTED("fmi3UpdateDiscreteStates"); }
EXPORT fmi3Status fmi3GetOutputDerivatives(fmi3Instance c, const fmi3ValueReference vr[], size_t nvr,
                                           const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues)
{ (void)vr; (void)nvr; (void)orders; (void)values; (void)nValues; UNSUPPORTED("fmi3GetOutputDerivatives"); }

/* model-exchange and scheduled-execution functions: exported (hosts bind every FMI 3.0 function),
 * never valid on a co-simulation instance */
EXPORT fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance c) { UNSUPPORTED("fmi3EnterContinuousTimeMode"); }
EXPORT fmi3Status fmi3CompletedIntegratorStep(fmi3Instance c, fmi3Boolean noSetPrior, fmi3Boolean *enterEventMode,
                                              fmi3Boolean *terminateSimulation)
{ (void)noSetPrior; (void)enterEventMode; (void)terminateSimulation; UNSUPPORTED("fmi3CompletedIntegratorStep"); }
EXPORT fmi3Status fmi3SetTime(fmi3Instance c, fmi3Float64 time) { (void)time; UNSUPPORTED("fmi3SetTime"); }
EXPORT fmi3Status fmi3SetContinuousStates(fmi3Instance c, const fmi3Float64 x[], size_t n)
{ (void)x; (void)n; UNSUPPORTED("fmi3SetContinuousStates"); }
EXPORT fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance c, fmi3Float64 dx[], size_t n)
{ (void)dx; (void)n; UNSUPPORTED("fmi3GetContinuousStateDerivatives"); }
EXPORT fmi3Status fmi3GetEventIndicators(fmi3Instance c, fmi3Float64 z[], size_t n)
{ (void)z; (void)n; UNSUPPORTED("fmi3GetEventIndicators"); }
EXPORT fmi3Status fmi3GetContinuousStates(fmi3Instance c, fmi3Float64 x[], size_t n)
{ (void)x; (void)n; UNSUPPORTED("fmi3GetContinuousStates"); }
EXPORT fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance c, fmi3Float64 nominals[], size_t n)
{ (void)nominals; (void)n; UNSUPPORTED("fmi3GetNominalsOfContinuousStates"); }
EXPORT fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance c, size_t *n)
{ (void)n; UNSUPPORTED("fmi3GetNumberOfEventIndicators"); }
EXPORT fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance c, size_t *n)
{ (void)n; UNSUPPORTED("fmi3GetNumberOfContinuousStates"); }
EXPORT fmi3Status fmi3ActivateModelPartition(fmi3Instance c, fmi3ValueReference clockReference,
                                             fmi3Float64 activationTime)
{ (void)clockReference; (void)activationTime; UNSUPPORTED("fmi3ActivateModelPartition"); }
