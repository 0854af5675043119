/* fmu_matrix.c: `fmu_driver matrix LIBRARY GUID TABLE [NAME=VR...]`, the FMI 2.0 Co-Simulation
 * calling-sequence matrix of tests/fmi_call_matrix.rs run against a shipped binary through the
 * C API (fmu_driver.c loads the library and calls `matrix`; the functions and the logger are
 * those of fmu_driver.h, whose record of the messages logged with fmi2Error is what each case
 * compares).
 *
 * TABLE is tests/c/call_matrix.txt, written by tests/fmi_call_matrix.rs from the standard's
 * table (tests/fmi_support/standard.rs): the expected outcomes come from there only, this file
 * knows none. Its lines:
 *   # ...                          a comment
 *   vr NAME VALUE_REFERENCE        a variable that the calls below pass
 *   FUNCTION STATE ok              fmi2OK, and no message logged with fmi2Error
 *   FUNCTION STATE error TEXT      fmi2Error, and a message logged with fmi2Error contains TEXT
 * The table's value references are the default FMU's; NAME=VR arguments replace those of the
 * `vr` lines of the same NAME (a slot build: NAME a0 is its vehicle[1].a0, and so on; the
 * expected outcomes name no variable, so they hold for every build).
 *
 * Each case, as `run_case` in tests/fmi_call_matrix.rs: a fresh instance; an FMU state taken
 * right after instantiation and serialized; the instance driven into STATE (`drive`); FUNCTION
 * called with the valid arguments of `call` / `call_with_fixed_arguments`; the status and the
 * logged errors compared with the line; then the FMU states freed (fmi2FreeFMUstate must give
 * fmi2OK and NULL) and the instance freed. Not checked here (the C API cannot observe it): the
 * state afterwards, which the Rust matrix checks on the native library.
 *
 * Prints one `ok` / `FAIL` line per case and `N cases, M failure(s)`; returns 0 when every case
 * passed, 1 on a failure or an empty table, 2 on a malformed table. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"

/* The variables named in the table's `vr` lines, and the NAME=VR arguments that replace them. */
#define MAX_VARS 32
static struct { char name[64]; fmi2ValueReference vr; } vars[MAX_VARS];
static int n_vars = 0;
static int missing_var = 0;
static int n_overrides = 0;
static char **overrides = NULL;
static fmi2ValueReference vr(const char *name) {
    size_t len = strlen(name);
    for (int i = 0; i < n_overrides; i++)
        if (!strncmp(overrides[i], name, len) && overrides[i][len] == '=')
            return (fmi2ValueReference)strtoul(overrides[i] + len + 1, NULL, 10);
    for (int i = 0; i < n_vars; i++)
        if (!strcmp(vars[i].name, name)) return vars[i].vr;
    fprintf(stderr, "fmu_matrix: the table has no 'vr %s'\n", name);
    missing_var = 1;
    return 0;
}

/* Per case: the instance, an FMU state taken right after instantiation and its bytes, and the
 * FMU state that fmi2GetFMUstate / fmi2DeSerializeFMUstate create. */
typedef struct {
    fmi2Component c;
    fmi2FMUstate state, extra;
    fmi2Byte *bytes;
    size_t n;
} Ctx;

/* Drives a fresh instance into `to`, as `drive` does; NULL, or what went wrong. */
static const char *drive(fmi2Component c, const char *to) {
    if (!strcmp(to, "instantiated")) return NULL;
    if (api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK) return "fmi2SetupExperiment failed";
    if (api.fmi2EnterInitializationMode(c) != fmi2OK) return "fmi2EnterInitializationMode failed";
    if (!strcmp(to, "initializationMode")) return NULL;
    if (api.fmi2ExitInitializationMode(c) != fmi2OK) return "fmi2ExitInitializationMode failed";
    if (api.fmi2DoStep(c, 0.0, 0.01, fmi2True) != fmi2OK) return "fmi2DoStep(0, 0.01) failed";
    if (!strcmp(to, "stepComplete")) return NULL;
    if (!strcmp(to, "terminated"))
        return api.fmi2Terminate(c) == fmi2OK ? NULL : "fmi2Terminate failed";
    /* A wrong communication point: a master error that moves the slave to error. */
    if (!strcmp(to, "error"))
        return api.fmi2DoStep(c, 5.0, 0.01, fmi2True) == fmi2Error ? NULL : "fmi2DoStep(5, 0.01) did not fail";
    return "unknown state";
}

/* Calls `name` with the valid arguments of `call` in tests/fmi_call_matrix.rs and
 * `call_with_fixed_arguments` in tests/fmi_support/standard.rs; 0 when there is no such call. */
static int call(const char *name, Ctx *x, fmi2Status *st) {
    fmi2Component c = x->c;
    fmi2ValueReference a0 = vr("a0"), xv = vr("vehicle.x"), n_spans = vr("bridge.nSpans"),
                       continuous = vr("contact.continuous"), profile = vr("road.profileFile");
    fmi2ValueReference reals[3] = { a0, xv, vr("vehicle.v0") };
    fmi2Real r[3] = { 0, 0, 0 }, one = 1.0, half = 0.5, minus_one = -1.0;
    fmi2Integer i = 0, three = 3, order = 1;
    fmi2Boolean b = 0, yes = fmi2True;
    fmi2String s = NULL, empty = "";
    fmi2Status status = fmi2OK;
    size_t size = 0;
#define IS(f) (!strcmp(name, #f))
    if (IS(fmi2SetDebugLogging)) *st = api.fmi2SetDebugLogging(c, fmi2True, 0, NULL);
    else if (IS(fmi2SetupExperiment)) *st = api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
    else if (IS(fmi2EnterInitializationMode)) *st = api.fmi2EnterInitializationMode(c);
    else if (IS(fmi2ExitInitializationMode)) *st = api.fmi2ExitInitializationMode(c);
    else if (IS(fmi2Terminate)) *st = api.fmi2Terminate(c);
    else if (IS(fmi2Reset)) *st = api.fmi2Reset(c);
    else if (IS(fmi2GetReal)) *st = api.fmi2GetReal(c, reals, 3, r);
    else if (IS(fmi2GetInteger)) *st = api.fmi2GetInteger(c, &n_spans, 1, &i);
    else if (IS(fmi2GetBoolean)) *st = api.fmi2GetBoolean(c, &continuous, 1, &b);
    else if (IS(fmi2GetString)) *st = api.fmi2GetString(c, &profile, 1, &s);
    /* Integer, Boolean and String variables are all fixed parameters (the values are the
     * defaults): settable before fmi2ExitInitializationMode only. */
    else if (IS(fmi2SetInteger)) *st = api.fmi2SetInteger(c, &n_spans, 1, &three);
    else if (IS(fmi2SetBoolean)) *st = api.fmi2SetBoolean(c, &continuous, 1, &yes);
    else if (IS(fmi2SetString)) *st = api.fmi2SetString(c, &profile, 1, &empty);
    else if (IS(fmi2GetDirectionalDerivative)) *st = api.fmi2GetDirectionalDerivative(c, &xv, 1, &a0, 1, &one, r);
    else if (IS(fmi2SetRealInputDerivatives)) *st = api.fmi2SetRealInputDerivatives(c, &a0, 1, &order, &half);
    else if (IS(fmi2GetRealOutputDerivatives)) *st = api.fmi2GetRealOutputDerivatives(c, &xv, 1, &order, r);
    else if (IS(fmi2CancelStep)) *st = api.fmi2CancelStep(c);
    else if (IS(fmi2GetStatus)) *st = api.fmi2GetStatus(c, fmi2DoStepStatus, &status);
    else if (IS(fmi2GetRealStatus)) *st = api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, r);
    else if (IS(fmi2GetIntegerStatus)) *st = api.fmi2GetIntegerStatus(c, fmi2LastSuccessfulTime, &i);
    else if (IS(fmi2GetBooleanStatus)) *st = api.fmi2GetBooleanStatus(c, fmi2Terminated, &b);
    else if (IS(fmi2GetStringStatus)) *st = api.fmi2GetStringStatus(c, fmi2PendingStatus, &s);
    else if (IS(fmi2FreeInstance)) {
        api.fmi2FreeInstance(c); /* returns nothing; its FMU states go with it */
        x->c = NULL;
        *st = fmi2OK;
    }
    else if (IS(fmi2SetReal)) *st = api.fmi2SetReal(c, &a0, 1, &minus_one);
    else if (IS(fmi2GetFMUstate)) *st = api.fmi2GetFMUstate(c, &x->extra);
    else if (IS(fmi2SetFMUstate)) *st = api.fmi2SetFMUstate(c, x->state);
    else if (IS(fmi2FreeFMUstate)) *st = api.fmi2FreeFMUstate(c, &x->state);
    else if (IS(fmi2SerializedFMUstateSize)) *st = api.fmi2SerializedFMUstateSize(c, x->state, &size);
    else if (IS(fmi2SerializeFMUstate)) {
        fmi2Byte *buf = malloc(x->n);
        *st = api.fmi2SerializeFMUstate(c, x->state, buf, x->n);
        free(buf);
    }
    else if (IS(fmi2DeSerializeFMUstate)) *st = api.fmi2DeSerializeFMUstate(c, x->bytes, x->n, &x->extra);
    else if (IS(fmi2DoStep)) *st = api.fmi2DoStep(c, 0.01, 0.01, fmi2True);
    else return 0;
#undef IS
    return 1;
}

/* Appends one problem to `out` ("; "-separated). */
static void problem(char *out, size_t cap, const char *fmt, ...) {
    size_t n = strlen(out);
    if (n && n + 2 < cap) { strcpy(out + n, "; "); n += 2; }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(out + n, cap - n, fmt, ap);
    va_end(ap);
}

/* One case; writes what went wrong to `why` (empty: passed). */
static void run_case(const char *guid, const char *name, const char *state, int want_error,
                     const char *text, char *why, size_t cap) {
    why[0] = '\0';
    Ctx x = { NULL, NULL, NULL, NULL, 0 };
    x.c = api.fmi2Instantiate("matrix", fmi2CoSimulation, guid, resource_location, &callbacks, fmi2False, fmi2False);
    if (!x.c) { problem(why, cap, "fmi2Instantiate returned NULL"); return; }
    if (api.fmi2GetFMUstate(x.c, &x.state) != fmi2OK || api.fmi2SerializedFMUstateSize(x.c, x.state, &x.n) != fmi2OK ||
        !(x.bytes = malloc(x.n)) || api.fmi2SerializeFMUstate(x.c, x.state, x.bytes, x.n) != fmi2OK)
        problem(why, cap, "taking the FMU state after instantiation failed");
    const char *drove = why[0] ? NULL : drive(x.c, state);
    if (drove) problem(why, cap, "%s", drove);
    if (!why[0]) {
        int errors_before = n_errors;
        size_t text_from = errors_len;
        fmi2Status st = fmi2Fatal;
        if (!call(name, &x, &st)) problem(why, cap, "no call for %s", name);
        else if (strcmp(name, "fmi2FreeInstance")) { /* after fmi2FreeInstance there is no log to look at */
            fmi2Status want = want_error ? fmi2Error : fmi2OK;
            if (st != want) problem(why, cap, "status %d, expected %d", (int)st, (int)want);
            /* the messages logged by the call, without the last newline */
            int logged_len = errors_len > text_from ? (int)(errors_len - text_from - 1) : 0;
            if (want_error && !strstr(errors + text_from, text))
                problem(why, cap, "no error message containing \"%s\" (logged: %.*s)", text, logged_len,
                        errors + text_from);
            if (!want_error && n_errors != errors_before)
                problem(why, cap, "unexpected errors: %.*s", logged_len, errors + text_from);
        }
    }
    /* Cleanup: FMU states are freeable in every reachable state, then the instance. */
    if (x.c) {
        fmi2FMUstate *states[2] = { &x.state, &x.extra };
        for (int k = 0; k < 2; k++) {
            if (!*states[k]) continue;
            fmi2Status st = api.fmi2FreeFMUstate(x.c, states[k]);
            if (st != fmi2OK || *states[k]) problem(why, cap, "fmi2FreeFMUstate afterwards: status %d", (int)st);
        }
        api.fmi2FreeInstance(x.c);
    }
    free(x.bytes);
}

/* The matrix. */
int matrix(const char *guid, const char *table_path, int n_vr_args, char **vr_args) {
    quiet = 1; /* the refused calls log on purpose */
    n_overrides = n_vr_args;
    overrides = vr_args;
    FILE *table = fopen(table_path, "r");
    if (!table) { fprintf(stderr, "fmu_matrix: cannot open %s\n", table_path); return 2; }
    static char line[4096], why[8192];
    int cases = 0, failures = 0;
    long lineno = 0;
    while (fgets(line, sizeof line, table)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (line[0] == '\0' || line[0] == '#') continue;
        char name[64], state[32], status[16];
        int text_at = 0;
        unsigned vr_value = 0;
        if (sscanf(line, "vr %63s %u", name, &vr_value) == 2) {
            if (n_vars == MAX_VARS) { fprintf(stderr, "fmu_matrix: more than %d vr lines\n", MAX_VARS); return 2; }
            strcpy(vars[n_vars].name, name);
            vars[n_vars++].vr = (fmi2ValueReference)vr_value;
            continue;
        }
        if (sscanf(line, "%63s %31s %15s %n", name, state, status, &text_at) != 3 ||
            (strcmp(status, "ok") && strcmp(status, "error")) || (!strcmp(status, "ok")) != !line[text_at] ||
            (strcmp(state, "instantiated") && strcmp(state, "initializationMode") && strcmp(state, "stepComplete") &&
             strcmp(state, "terminated") && strcmp(state, "error"))) {
            fprintf(stderr, "fmu_matrix: %s:%ld: not 'FUNCTION STATE ok' or 'FUNCTION STATE error TEXT': %s\n",
                    table_path, lineno, line);
            return 2;
        }
        cases++;
        run_case(guid, name, state, !strcmp(status, "error"), line + text_at, why, sizeof why);
        if (missing_var) return 2;
        if (why[0]) {
            failures++;
            printf("FAIL %s in %s: %s\n", name, state, why);
        } else {
            printf("ok   %s in %s: %s\n", name, state, status);
        }
    }
    fclose(table);
    printf("%d cases, %d failure(s)\n", cases, failures);
    if (cases == 0) { fprintf(stderr, "fmu_matrix: no cases in %s\n", table_path); return 1; }
    return failures ? 1 : 0;
}
