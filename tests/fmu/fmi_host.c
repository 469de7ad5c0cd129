/* A minimal FMI 2.0 co-simulation host with no Python in it, for the native FMU's test: loads an
 * FMU's binary, steps it with a rack and a drive torque from a formula, prints the chosen outputs
 * after each step as CSV (17 digits: exact) and, on stderr, the shim's step counts.
 * Arguments: binary, resources URI, GUID, steps, communication step [s], rack and drive torque
 * value references, output value references... */
#include <math.h>

#include "fmi2_host.h"

int main(int argc, char **argv)
{
    void *lib;
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    C c;
    int steps, i, k, nout;
    double dt;
    unsigned vin[2], *vout;
    double *out;
    if (argc < 9) return 2;
    lib = load_fmi2(argv[1]);
    if (!lib) return 3;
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
