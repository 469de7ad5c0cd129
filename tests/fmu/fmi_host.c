/* A minimal FMI 2.0 co-simulation host with no Python in it, for the native FMU's test: loads an
 * FMU's binary, steps it with a rack and a drive torque from a formula, prints the chosen outputs
 * after each step as CSV (17 digits: exact) and, on stderr, the shim's step counts.
 * Arguments: binary, resources URI, GUID, steps, communication step [s], rack and drive torque
 * value references, output value references... */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>

typedef void *C;
typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*alloc)(size_t, size_t);
    void (*free)(void *);
    void (*step_finished)(void *, int);
    void *env;
} Callbacks;

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...)
{
    va_list ap;
    (void)env; (void)cat;
    va_start(ap, msg);
    fprintf(stderr, "[%s %d] ", name, status);
    vfprintf(stderr, msg, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

int main(int argc, char **argv)
{
    void *lib;
    C (*inst)(const char *, int, const char *, const char *, const Callbacks *, int, int);
    int (*setup)(C, int, double, double, int, double);
    int (*enter)(C), (*exitm)(C), (*term)(C);
    void (*freei)(C);
    int (*setr)(C, const unsigned *, size_t, const double *);
    int (*getr)(C, const unsigned *, size_t, double *);
    int (*dostep)(C, double, double, int);
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    C c;
    int steps, i, k, nout;
    double dt;
    unsigned vin[2], *vout;
    double *out;
    if (argc < 9) return 2;
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 3; }
    inst = dlsym(lib, "fmi2Instantiate"); setup = dlsym(lib, "fmi2SetupExperiment");
    enter = dlsym(lib, "fmi2EnterInitializationMode"); exitm = dlsym(lib, "fmi2ExitInitializationMode");
    term = dlsym(lib, "fmi2Terminate"); freei = dlsym(lib, "fmi2FreeInstance");
    setr = dlsym(lib, "fmi2SetReal"); getr = dlsym(lib, "fmi2GetReal"); dostep = dlsym(lib, "fmi2DoStep");
    steps = atoi(argv[4]); dt = atof(argv[5]);
    vin[0] = (unsigned)atoi(argv[6]); vin[1] = (unsigned)atoi(argv[7]);
    nout = argc - 8;
    vout = malloc(sizeof(unsigned) * nout); out = malloc(sizeof(double) * nout);
    for (i = 0; i < nout; i++) vout[i] = (unsigned)atoi(argv[8 + i]);
    c = inst("host", 1, argv[3], argv[2], &cb, 0, 1);
    if (!c) { fprintf(stderr, "instantiate failed\n"); return 4; }
    if (setup(c, 0, 0.0, 0.0, 0, 0.0) || enter(c) || exitm(c)) { fprintf(stderr, "init failed\n"); return 5; }
    for (k = 0; k < steps; k++) {
        double u[2] = {0.02 * sin(0.05 * k), 2000.0};
        if (setr(c, vin, 2, u)) return 6;
        if (dostep(c, k * dt, dt, 1)) { fprintf(stderr, "doStep failed at %d\n", k); return 7; }
        if (getr(c, vout, nout, out)) return 8;
        for (i = 0; i < nout; i++) printf(i ? ",%.17g" : "%.17g", out[i]);
        printf("\n");
    }
    {
        long long (*count)(void *, int) = (long long (*)(void *, int))dlsym(lib, "offhighway_native_count");
        if (count) fprintf(stderr, "steps: native %lld forwarded %lld\n", count(c, 0), count(c, 1));
    }
    term(c);
    freei(c);
    return 0;
}
