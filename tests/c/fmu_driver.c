/* fmu_driver: a minimal FMI 2.0 Co-Simulation master in C, one source for every platform the
 * FMU ships (dlopen on Linux, LoadLibrary on Windows), so that each shipped binary can be run
 * natively, under qemu-user and under Wine without Python. Used by
 * tests/python/test_cross_binaries.py.
 *
 *   fmu_driver run   LIBRARY PLAN OUT   replays the plan, writes the outputs after each step
 *   fmu_driver check LIBRARY GUID VR VR call-sequence and bad-input checks (exit status 0 = pass);
 *                                      VR VR: two output value references compared bit for bit
 *                                      after a step replayed from a restored FMU state
 *
 * PLAN is a text file written by the Python test from a scenario (scenarios/NAME.toml), one
 * command per line; every real number is the 16 hex digits of its IEEE-754 bit pattern, so
 * that no decimal conversion (whose rounding differs between C runtimes: glibc, msvcrt) can
 * make two platforms disagree:
 *   guid GUID
 *   outputs N VR...           the value references written after each step, in that order
 *   real VR BITS | integer VR INT | boolean VR 0/1     start values
 *   init T0                   fmi2SetupExperiment(t0 = T0), enter + exit initialization mode
 *   step VR_A0 T H A0 [SLOPE] fmi2SetReal(a0), [fmi2SetRealInputDerivatives(order 1, SLOPE)],
 *                             fmi2DoStep(T, H, fmi2True)
 * OUT gets one line per communication point (after init, then after each step): the N outputs
 * as 16-hex-digit bit patterns separated by spaces. */
#include <inttypes.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_abi.h"

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library lib_open(const char *path) { return LoadLibraryA(path); }
static void *lib_sym(Library l, const char *name) { return (void *)GetProcAddress(l, name); }
static void lib_close(Library l) { FreeLibrary(l); }
static void lib_error(const char *path) {
    fprintf(stderr, "fmu_driver: LoadLibrary(%s) failed, GetLastError() = %lu\n", path,
            (unsigned long)GetLastError());
}
#else
#include <dlfcn.h>
typedef void *Library;
static Library lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(Library l, const char *name) { return dlsym(l, name); }
static void lib_close(Library l) { dlclose(l); }
static void lib_error(const char *path) { fprintf(stderr, "fmu_driver: dlopen(%s): %s\n", path, dlerror()); }
#endif

/* The functions this master calls, looked up by the standard's names. */
static struct {
    fmi2GetVersionTYPE *fmi2GetVersion;
    fmi2GetTypesPlatformTYPE *fmi2GetTypesPlatform;
    fmi2InstantiateTYPE *fmi2Instantiate;
    fmi2FreeInstanceTYPE *fmi2FreeInstance;
    fmi2SetupExperimentTYPE *fmi2SetupExperiment;
    fmi2EnterInitializationModeTYPE *fmi2EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *fmi2ExitInitializationMode;
    fmi2TerminateTYPE *fmi2Terminate;
    fmi2ResetTYPE *fmi2Reset;
    fmi2GetRealTYPE *fmi2GetReal;
    fmi2SetRealTYPE *fmi2SetReal;
    fmi2SetIntegerTYPE *fmi2SetInteger;
    fmi2SetBooleanTYPE *fmi2SetBoolean;
    fmi2SetRealInputDerivativesTYPE *fmi2SetRealInputDerivatives;
    fmi2DoStepTYPE *fmi2DoStep;
    fmi2GetFMUstateTYPE *fmi2GetFMUstate;
    fmi2SetFMUstateTYPE *fmi2SetFMUstate;
    fmi2FreeFMUstateTYPE *fmi2FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *fmi2SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *fmi2SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *fmi2DeSerializeFMUstate;
    fmi2GetRealStatusTYPE *fmi2GetRealStatus;
} api;

static int load(Library l) {
    int missing = 0;
#define LOOKUP(name)                                                                   \
    if (!(*(void **)&api.name = lib_sym(l, #name))) {                                  \
        fprintf(stderr, "fmu_driver: the library does not export %s\n", #name);        \
        missing++;                                                                     \
    }
    LOOKUP(fmi2GetVersion) LOOKUP(fmi2GetTypesPlatform) LOOKUP(fmi2Instantiate)
    LOOKUP(fmi2FreeInstance) LOOKUP(fmi2SetupExperiment) LOOKUP(fmi2EnterInitializationMode)
    LOOKUP(fmi2ExitInitializationMode) LOOKUP(fmi2Terminate) LOOKUP(fmi2Reset)
    LOOKUP(fmi2GetReal) LOOKUP(fmi2SetReal) LOOKUP(fmi2SetInteger) LOOKUP(fmi2SetBoolean)
    LOOKUP(fmi2SetRealInputDerivatives) LOOKUP(fmi2DoStep) LOOKUP(fmi2GetFMUstate)
    LOOKUP(fmi2SetFMUstate) LOOKUP(fmi2FreeFMUstate) LOOKUP(fmi2SerializedFMUstateSize)
    LOOKUP(fmi2SerializeFMUstate) LOOKUP(fmi2DeSerializeFMUstate) LOOKUP(fmi2GetRealStatus)
#undef LOOKUP
    return missing == 0;
}

/* Messages of status >= fmi2Warning go to stderr; `quiet` silences the ones that the bad-input
 * checks provoke on purpose. */
static int quiet = 0;
static int logged = 0; /* messages received since the last reset */
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    logged++;
    if (quiet || status < fmi2Warning) return;
    va_list ap;
    va_start(ap, message);
    fprintf(stderr, "[%s] %s: ", name ? name : "?", category ? category : "?");
    vfprintf(stderr, message, ap);
    fputc('\n', stderr);
    va_end(ap);
}
static const fmi2CallbackFunctions callbacks = { logger, NULL, NULL, NULL, NULL };

static double from_bits(const char *hex) {
    char *end;
    uint64_t u = strtoull(hex, &end, 16);
    if (*end != '\0' || strlen(hex) != 16) {
        fprintf(stderr, "fmu_driver: %s is not 16 hex digits\n", hex);
        exit(2);
    }
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static void put_bits(FILE *f, double d) {
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    fprintf(f, "%016" PRIx64, u);
}

#define MAX_TOKENS 1024
/* Splits line into whitespace-separated tokens (in place); returns their number. */
static int split(char *line, char **tok) {
    int n = 0;
    for (char *p = strtok(line, " \t\r\n"); p && n < MAX_TOKENS; p = strtok(NULL, " \t\r\n")) tok[n++] = p;
    return n;
}

static int run(const char *plan_path, const char *out_path) {
    FILE *plan = fopen(plan_path, "r");
    if (!plan) { fprintf(stderr, "fmu_driver: cannot open %s\n", plan_path); return 2; }
    FILE *out = fopen(out_path, "w");
    if (!out) { fprintf(stderr, "fmu_driver: cannot write %s\n", out_path); return 2; }
    static char line[65536];
    char *tok[MAX_TOKENS];
    fmi2Component c = NULL;
    fmi2ValueReference out_vr[MAX_TOKENS];
    fmi2Real y[MAX_TOKENS];
    size_t n_out = 0;
    long lineno = 0, steps = 0;
    while (fgets(line, sizeof line, plan)) {
        lineno++;
        int n = split(line, tok);
        if (n == 0) continue;
        fmi2Status st = fmi2OK;
        const char *what = tok[0];
#define NEED(k) if (n != (k)) { fprintf(stderr, "fmu_driver: %s:%ld: '%s' takes %d fields\n", plan_path, lineno, what, (k) - 1); return 2; }
        if (!strcmp(what, "guid")) {
            NEED(2);
            c = api.fmi2Instantiate("driver", fmi2CoSimulation, tok[1], NULL, &callbacks, fmi2False, fmi2False);
            if (!c) { fprintf(stderr, "fmu_driver: fmi2Instantiate returned NULL\n"); return 1; }
            continue;
        }
        if (!c) { fprintf(stderr, "fmu_driver: %s:%ld: 'guid' must come first\n", plan_path, lineno); return 2; }
        if (!strcmp(what, "outputs")) {
            n_out = (size_t)strtoul(tok[1], NULL, 10);
            NEED((int)n_out + 2);
            for (size_t i = 0; i < n_out; i++) out_vr[i] = (fmi2ValueReference)strtoul(tok[i + 2], NULL, 10);
        } else if (!strcmp(what, "real")) {
            NEED(3);
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok[1], NULL, 10);
            fmi2Real v = from_bits(tok[2]);
            st = api.fmi2SetReal(c, &vr, 1, &v);
        } else if (!strcmp(what, "integer")) {
            NEED(3);
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok[1], NULL, 10);
            fmi2Integer v = (fmi2Integer)strtol(tok[2], NULL, 10);
            st = api.fmi2SetInteger(c, &vr, 1, &v);
        } else if (!strcmp(what, "boolean")) {
            NEED(3);
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok[1], NULL, 10);
            fmi2Boolean v = strcmp(tok[2], "0") ? fmi2True : fmi2False;
            st = api.fmi2SetBoolean(c, &vr, 1, &v);
        } else if (!strcmp(what, "init") || !strcmp(what, "step")) {
            if (!strcmp(what, "init")) {
                NEED(2);
                fmi2Real t0 = from_bits(tok[1]);
                if ((st = api.fmi2SetupExperiment(c, fmi2False, 0.0, t0, fmi2False, 0.0)) == fmi2OK &&
                    (st = api.fmi2EnterInitializationMode(c)) == fmi2OK)
                    st = api.fmi2ExitInitializationMode(c);
            } else {
                if (n != 5 && n != 6) { fprintf(stderr, "fmu_driver: %s:%ld: 'step' takes 4 or 5 fields\n", plan_path, lineno); return 2; }
                fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok[1], NULL, 10);
                fmi2Real t = from_bits(tok[2]), h = from_bits(tok[3]), a0 = from_bits(tok[4]);
                st = api.fmi2SetReal(c, &vr, 1, &a0);
                if (st == fmi2OK && n == 6) {
                    fmi2Integer order = 1;
                    fmi2Real slope = from_bits(tok[5]);
                    st = api.fmi2SetRealInputDerivatives(c, &vr, 1, &order, &slope);
                }
                if (st == fmi2OK) st = api.fmi2DoStep(c, t, h, fmi2True);
                steps++;
            }
            if (st == fmi2OK) st = api.fmi2GetReal(c, out_vr, n_out, y);
            if (st == fmi2OK) {
                for (size_t i = 0; i < n_out; i++) {
                    if (i) fputc(' ', out);
                    put_bits(out, y[i]);
                }
                fputc('\n', out);
            }
        } else {
            fprintf(stderr, "fmu_driver: %s:%ld: unknown command '%s'\n", plan_path, lineno, what);
            return 2;
        }
#undef NEED
        if (st != fmi2OK) {
            fprintf(stderr, "fmu_driver: %s:%ld: '%s' returned status %d\n", plan_path, lineno, what, (int)st);
            return 1;
        }
    }
    if (c) {
        if (api.fmi2Terminate(c) != fmi2OK) { fprintf(stderr, "fmu_driver: fmi2Terminate failed\n"); return 1; }
        api.fmi2FreeInstance(c);
    }
    fclose(plan);
    if (fclose(out) != 0) { fprintf(stderr, "fmu_driver: writing %s failed\n", out_path); return 2; }
    fprintf(stderr, "fmu_driver: %ld steps\n", steps);
    return 0;
}

/* ---- check: call-sequence and bad-input cases, against the binary itself ---------------- */

static int failures = 0;
#define EXPECT(cond, text)                                                             \
    do {                                                                               \
        if (cond) printf("ok   %s\n", text);                                           \
        else { printf("FAIL %s (line %d)\n", text, __LINE__); failures++; }            \
    } while (0)

static fmi2Component fresh(const char *guid) {
    return api.fmi2Instantiate("check", fmi2CoSimulation, guid, NULL, &callbacks, fmi2False, fmi2False);
}

static int check(const char *guid, fmi2ValueReference out_a, fmi2ValueReference out_b) {
    quiet = 1;
    EXPECT(!strcmp(api.fmi2GetVersion(), "2.0"), "fmi2GetVersion is \"2.0\"");
    EXPECT(!strcmp(api.fmi2GetTypesPlatform(), "default"), "fmi2GetTypesPlatform is \"default\"");

    /* Instantiation refused: wrong GUID, Model Exchange, empty name, no callbacks. */
    EXPECT(api.fmi2Instantiate("x", fmi2CoSimulation, "{wrong}", NULL, &callbacks, 0, 0) == NULL, "wrong GUID: NULL");
    EXPECT(api.fmi2Instantiate("x", fmi2ModelExchange, guid, NULL, &callbacks, 0, 0) == NULL, "Model Exchange: NULL");
    EXPECT(api.fmi2Instantiate("", fmi2CoSimulation, guid, NULL, &callbacks, 0, 0) == NULL, "empty instance name: NULL");
    EXPECT(api.fmi2Instantiate("x", fmi2CoSimulation, NULL, NULL, &callbacks, 0, 0) == NULL, "NULL GUID: NULL");

    fmi2Component c = fresh(guid);
    EXPECT(c != NULL, "fmi2Instantiate with the right GUID");
    if (!c) return 1;
    /* Calling sequence: a step before initialization is not allowed, and puts the instance
     * in the error state, where only a few calls remain allowed (FMI 2.0.4, 4.2.4). */
    logged = 0;
    EXPECT(api.fmi2DoStep(c, 0.0, 1e-3, fmi2True) == fmi2Error, "fmi2DoStep in state instantiated: fmi2Error");
    EXPECT(logged > 0, "... and the logger is told why");
    api.fmi2FreeInstance(c);

    c = fresh(guid);
    EXPECT(api.fmi2ExitInitializationMode(c) == fmi2Error, "fmi2ExitInitializationMode before Enter: fmi2Error");
    api.fmi2FreeInstance(c);

    /* Bad input on a healthy instance. */
    c = fresh(guid);
    fmi2ValueReference bad_vr = 999999;
    fmi2Real v = 0.0;
    EXPECT(api.fmi2SetReal(c, &bad_vr, 1, &v) == fmi2Error, "fmi2SetReal of an unknown value reference: fmi2Error");
    api.fmi2FreeInstance(c);
    c = fresh(guid);
    EXPECT(api.fmi2GetReal(c, NULL, 1, &v) == fmi2Error, "fmi2GetReal with vr = NULL, nvr = 1: fmi2Error");
    api.fmi2FreeInstance(c);
    c = fresh(guid);
    EXPECT(api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, -1.0) == fmi2Error, "stopTime < startTime: fmi2Error");
    api.fmi2FreeInstance(c);
    c = fresh(guid);
    EXPECT(api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
               api.fmi2EnterInitializationMode(c) == fmi2OK && api.fmi2ExitInitializationMode(c) == fmi2OK,
           "setup / enter / exit initialization: fmi2OK");
    EXPECT(api.fmi2DoStep(c, 0.0, -1e-3, fmi2True) == fmi2Error, "fmi2DoStep with a negative step: fmi2Error");
    api.fmi2FreeInstance(c);

    /* FMU state: get, serialize, deserialize, set; the replayed step gives identical bits. */
    c = fresh(guid);
    api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    api.fmi2EnterInitializationMode(c);
    api.fmi2ExitInitializationMode(c);
    int ok = 1;
    for (int k = 0; k < 20 && ok; k++) ok = api.fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True) == fmi2OK;
    EXPECT(ok, "20 steps of 1 ms: fmi2OK");
    fmi2FMUstate s = NULL, s2 = NULL;
    size_t size = 0;
    EXPECT(api.fmi2GetFMUstate(c, &s) == fmi2OK && api.fmi2SerializedFMUstateSize(c, s, &size) == fmi2OK && size > 0,
           "fmi2GetFMUstate and fmi2SerializedFMUstateSize");
    fmi2Byte *buf = malloc(size ? size : 1);
    EXPECT(api.fmi2SerializeFMUstate(c, s, buf, size) == fmi2OK, "fmi2SerializeFMUstate");
    EXPECT(api.fmi2DeSerializeFMUstate(c, buf, size - 1, &s2) == fmi2Error, "fmi2DeSerializeFMUstate of a truncated buffer: fmi2Error");
    /* the failed call put the instance in the error state: start again from the bytes */
    api.fmi2FreeInstance(c);
    c = fresh(guid);
    api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    api.fmi2EnterInitializationMode(c);
    api.fmi2ExitInitializationMode(c);
    s2 = NULL;
    EXPECT(api.fmi2DeSerializeFMUstate(c, buf, size, &s2) == fmi2OK && api.fmi2SetFMUstate(c, s2) == fmi2OK,
           "fmi2DeSerializeFMUstate + fmi2SetFMUstate in another instance");
    fmi2Real t_last = -1.0;
    EXPECT(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_last) == fmi2OK, "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
    fmi2ValueReference out[2] = { out_a, out_b }; /* compared bit for bit */
    fmi2Real y1[2] = { 0, 0 }, y2[2] = { 1, 1 };
    ok = api.fmi2DoStep(c, t_last, 1e-3, fmi2False) == fmi2OK && api.fmi2GetReal(c, out, 2, y1) == fmi2OK;
    ok = ok && api.fmi2SetFMUstate(c, s2) == fmi2OK && api.fmi2DoStep(c, t_last, 1e-3, fmi2False) == fmi2OK &&
         api.fmi2GetReal(c, out, 2, y2) == fmi2OK;
    EXPECT(ok && !memcmp(y1, y2, sizeof y1), "a step replayed from a restored state gives the same bits");
    EXPECT(api.fmi2FreeFMUstate(c, &s2) == fmi2OK && s2 == NULL, "fmi2FreeFMUstate sets the pointer to NULL");
    EXPECT(api.fmi2Terminate(c) == fmi2OK, "fmi2Terminate");
    EXPECT(api.fmi2DoStep(c, t_last, 1e-3, fmi2True) == fmi2Error, "fmi2DoStep after fmi2Terminate: fmi2Error");
    EXPECT(api.fmi2Reset(c) == fmi2OK, "fmi2Reset from the error state");
    api.fmi2FreeInstance(c);
    free(buf);
    /* the state s belonged to the first instance, freed with it */
    printf("%d failure(s)\n", failures);
    return failures ? 1 : 0;
}

int main(int argc, char **argv) {
    int is_run = argc == 5 && !strcmp(argv[1], "run"), is_check = argc == 6 && !strcmp(argv[1], "check");
    if (!is_run && !is_check) {
        fprintf(stderr, "usage: %s run LIBRARY PLAN OUT | %s check LIBRARY GUID VR VR\n", argv[0], argv[0]);
        return 2;
    }
    Library l = lib_open(argv[2]);
    if (!l) { lib_error(argv[2]); return 2; }
    if (!load(l)) return 2;
    int rc = is_run ? run(argv[3], argv[4])
                    : check(argv[3], (fmi2ValueReference)strtoul(argv[4], NULL, 10),
                            (fmi2ValueReference)strtoul(argv[5], NULL, 10));
    lib_close(l);
    return rc;
}
