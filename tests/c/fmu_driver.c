/* fmu_driver: a minimal FMI 2.0 Co-Simulation master in C, one source for every platform the
 * FMU ships (dlopen on Linux, LoadLibrary on Windows), so that each shipped binary can be run
 * natively, under qemu-user and under Wine without Python. Used by
 * tests/python/test_cross_binaries.py; built from this file (main: the arguments, loading the
 * library, the function table and the logger of fmu_driver.h; the mode `run`), fmu_checks.c
 * (`check`) and fmu_matrix.c (`matrix`).
 *
 *   fmu_driver [--resources URI] MODE LIBRARY ...
 *   fmu_driver run    LIBRARY PLAN OUT    replays the plan, writes the outputs after each step
 *   fmu_driver check  LIBRARY GUID VR VR [ROLE=VR | ROLE=NAME=VR...]
 *                                         call-sequence and bad-input checks (exit status 0 =
 *                                         pass); VR VR: two output value references compared
 *                                         bit for bit after a step replayed from a restored FMU
 *                                         state; ROLE=VR, ROLE=NAME=VR: the model description's
 *                                         variables that the checks use, by the default FMU's
 *                                         names (see fmu_checks.c)
 *   fmu_driver matrix LIBRARY GUID TABLE [NAME=VR...]
 *                                         the calling-sequence matrix of tests/fmi_call_matrix.rs:
 *                                         TABLE is tests/c/call_matrix.txt, which that test
 *                                         writes from the standard's table; see fmu_matrix.c.
 *                                         NAME=VR: value references that replace the table's
 *                                         `vr` lines (a build whose variables differ)
 *
 * --resources URI: the fmuResourceLocation that every fmi2Instantiate of the mode passes (the
 * `file:` URI of the FMU's unpacked resources folder; a slot build reads its
 * resources/build.toml from there); without it, NULL (the default FMU needs none).
 *
 * check and matrix print one `ok` / `FAIL` line per check and a summary line: check
 * `N checks, M failure(s)`, matrix `N cases, M failure(s)`.
 *
 * PLAN is a text file written by the Python test from a scenario (scenarios/NAME.toml), one
 * command per line; every real number is the 16 hex digits of its IEEE-754 bit pattern, so
 * that no decimal conversion (whose rounding differs between C runtimes: glibc, msvcrt) can
 * make two platforms disagree:
 *   guid GUID
 *   outputs N VR...           the value references written after each step, in that order
 *   real VR BITS | integer VR INT | boolean VR 0/1 | string VR TEXT
 *                             fmi2Set* of one value (start values; between steps, inputs); TEXT
 *                             is one token, taken as it is (no whitespace in it)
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

#include "fmu_driver.h"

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

/* ---- what the modes share: the function table and the logger (fmu_driver.h) -------------- */

FmuFunctions api;
const char *resource_location = NULL;

/* Looks every function of FMU_FUNCTIONS up, by the standard's name. */
int lookup(void *(*sym)(const char *name)) {
    int missing = 0;
#define LOOKUP(name)                                                                   \
    if (!(*(void **)&api.name = sym(#name))) {                                         \
        fprintf(stderr, "fmu_driver: the library does not export %s\n", #name);        \
        missing++;                                                                     \
    }
    FMU_FUNCTIONS(LOOKUP)
#undef LOOKUP
    return missing == 0;
}

/* The logger of `callbacks`, and what it records: see fmu_driver.h. */
int quiet = 0;
char last_message[1024];
char errors[16384];
size_t errors_len = 0;
int n_errors = 0;
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list ap;
    va_start(ap, message);
    vsnprintf(last_message, sizeof last_message, message, ap);
    va_end(ap);
    if (status >= fmi2Error) {
        n_errors++;
        size_t n = strlen(last_message);
        if (errors_len + n + 2 <= sizeof errors) {
            memcpy(errors + errors_len, last_message, n);
            errors_len += n;
            errors[errors_len++] = '\n';
            errors[errors_len] = '\0';
        }
    }
    if (quiet || status < fmi2Warning) return;
    fprintf(stderr, "[%s] %s: %s\n", name ? name : "?", category ? category : "?", last_message);
}
const fmi2CallbackFunctions callbacks = { logger, NULL, NULL, NULL, NULL };

/* ---- run: replays a plan, writes the outputs after each step ----------------------------- */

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

int run(const char *plan_path, const char *out_path) {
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
            c = api.fmi2Instantiate("driver", fmi2CoSimulation, tok[1], resource_location, &callbacks, fmi2False, fmi2False);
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
        } else if (!strcmp(what, "string")) {
            NEED(3);
            fmi2ValueReference vr = (fmi2ValueReference)strtoul(tok[1], NULL, 10);
            fmi2String v = tok[2];
            st = api.fmi2SetString(c, &vr, 1, &v);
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

/* ---- main -------------------------------------------------------------------------------- */

static Library loaded;
static void *loaded_sym(const char *name) { return lib_sym(loaded, name); }

int main(int argc, char **argv) {
    if (argc > 2 && !strcmp(argv[1], "--resources")) {
        resource_location = argv[2];
        argv[2] = argv[0];
        argv += 2;
        argc -= 2;
    }
    const char *mode = argc > 1 ? argv[1] : "";
    int is_run = argc == 5 && !strcmp(mode, "run"), is_check = argc >= 6 && !strcmp(mode, "check"),
        is_matrix = argc >= 5 && !strcmp(mode, "matrix");
    if (!is_run && !is_check && !is_matrix) {
        fprintf(stderr, "usage: %s [--resources URI] MODE ..., MODE: run LIBRARY PLAN OUT | "
                        "check LIBRARY GUID VR VR [ROLE=VR | ROLE=NAME=VR...] | "
                        "matrix LIBRARY GUID TABLE [NAME=VR...]\n", argv[0]);
        return 2;
    }
    loaded = lib_open(argv[2]);
    if (!loaded) { lib_error(argv[2]); return 2; }
    if (!lookup(loaded_sym)) return 2;
    int rc;
    if (is_run) {
        rc = run(argv[3], argv[4]);
    } else if (is_check) {
        rc = check(argv[3], (fmi2ValueReference)strtoul(argv[4], NULL, 10),
                   (fmi2ValueReference)strtoul(argv[5], NULL, 10), argc - 6, argv + 6);
    } else {
        rc = matrix(argv[3], argv[4], argc - 5, argv + 5);
    }
    lib_close(loaded);
    return rc;
}
