/* An FMI 2.0 co-simulation host with no Python in it, for the robustness test of the native FMU:
 * loads the FMU's binary, makes the fuzz campaign's bad calls on one instance (three refused
 * parameter values before initialization, an unknown value reference, doStep at time NaN and with
 * huge steps, calls out of their state) and then a good sequence on it and on a second instance
 * that made only the good calls.  Prints, one per line: "status NAME S" for each call, then
 * "out A B" for each good step of the fuzzed instance and "ref A B" of the reference (17 digits).
 * Arguments: binary, resources URI, GUID, value references of masses.m_sp, drive_torque, rack,
 * and the two outputs read. */
#include <math.h>

#include "fmi2_host.h"

static void show(const char *name, int status) { printf("status %s %d\n", name, status); fflush(stdout); }

int main(int argc, char **argv)
{
    void *lib;
    Callbacks cb = {logger, calloc, free, NULL, NULL};
    C c, ref;
    unsigned m_sp, vin[2], vout[2], bad = 0xFFFFFFFFu;
    double v, u[2] = {2000.0, 0.01}, out[2];
    int k;
    const double h = 0.01;
    if (argc < 9) return 2;
    lib = load_fmi2(argv[1]);
    if (!lib) return 3;
    m_sp = (unsigned)atoi(argv[4]);
    vin[0] = (unsigned)atoi(argv[5]); vin[1] = (unsigned)atoi(argv[6]);
    vout[0] = (unsigned)atoi(argv[7]); vout[1] = (unsigned)atoi(argv[8]);
    c = inst("fuzzed", 1, argv[3], argv[2], &cb, 0, 1);
    ref = inst("reference", 1, argv[3], argv[2], &cb, 0, 1);
    if (!c || !ref) { fprintf(stderr, "instantiate failed\n"); return 4; }
    show("setupExperiment", setup(c, 0, 0.0, 0.0, 0, 0.0));
    show("enterInitializationMode", enter(c));
    v = -1.0; show("setReal_m_sp_-1", setr(c, &m_sp, 1, &v));
    v = -2.0; show("setReal_m_sp_-2", setr(c, &m_sp, 1, &v));
    v = -3.0; show("setReal_m_sp_-3", setr(c, &m_sp, 1, &v));
    v = 0.5; show("setReal_0xFFFFFFFF", setr(c, &bad, 1, &v));
    v = 4600.0; show("setReal_m_sp_4600", setr(c, &m_sp, 1, &v));
    show("exitInitializationMode", exitm(c));
    show("enterInitializationMode_again", enter(c));
    show("doStep_t_NaN", dostep(c, NAN, h, 1));
    show("doStep_dt_1e300", dostep(c, 0.0, 1e300, 1));
    show("doStep_dt_1e5", dostep(c, 0.0, 1e5, 1));
    if (setup(ref, 0, 0.0, 0.0, 0, 0.0) || enter(ref) || setr(ref, &m_sp, 1, &v) || exitm(ref)) return 5;
    for (k = 0; k < 5; k++) {
        show("setReal_inputs", setr(c, vin, 2, u));
        show("doStep", dostep(c, k * h, h, 1));
        show("getReal", getr(c, vout, 2, out));
        printf("out %.17g %.17g\n", out[0], out[1]);
        if (setr(ref, vin, 2, u) || dostep(ref, k * h, h, 1) || getr(ref, vout, 2, out)) return 6;
        printf("ref %.17g %.17g\n", out[0], out[1]);
    }
    show("terminate", term(c));
    show("doStep_after_terminate", dostep(c, 5 * h, h, 1));
    show("setReal_after_terminate", setr(c, vin, 2, u));
    term(ref);
    freei(c);
    freei(ref);
    return 0;
}
