/* What the two C hosts of the native FMU's tests share (fmi_host.c, fmi_robust_host.c): the FMI
 * 2.0 callbacks, with a logger that prints each message on stderr, and the FMI 2.0 functions the
 * hosts call, looked up in the FMU's binary by load_fmi2.  The function types are written out here
 * (the FMI headers are not needed to build a host). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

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

static C (*inst)(const char *, int, const char *, const char *, const Callbacks *, int, int);
static int (*setup)(C, int, double, double, int, double);
static int (*enter)(C), (*exitm)(C), (*term)(C);
static void (*freei)(C);
static int (*setr)(C, const unsigned *, size_t, const double *);
static int (*getr)(C, const unsigned *, size_t, double *);
static int (*dostep)(C, double, double, int);

/* The FMU's binary opened and the functions above looked up in it; NULL (the reason on stderr)
 * when it does not open. */
static void *load_fmi2(const char *binary)
{
    void *lib = dlopen(binary, RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return NULL; }
    inst = dlsym(lib, "fmi2Instantiate"); setup = dlsym(lib, "fmi2SetupExperiment");
    enter = dlsym(lib, "fmi2EnterInitializationMode"); exitm = dlsym(lib, "fmi2ExitInitializationMode");
    term = dlsym(lib, "fmi2Terminate"); freei = dlsym(lib, "fmi2FreeInstance");
    setr = dlsym(lib, "fmi2SetReal"); getr = dlsym(lib, "fmi2GetReal"); dostep = dlsym(lib, "fmi2DoStep");
    return lib;
}
