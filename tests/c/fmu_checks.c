/* fmu_checks.c: `fmu_driver check LIBRARY GUID VR VR [ROLE=VR | ROLE=NAME=VR...]`, call-sequence
 * and bad-input checks against a shipped binary through the C API (fmu_driver.c loads the
 * library and calls `check`; the functions and the logger are those of fmu_driver.h).
 *
 * The expectations are written here, one per check (there is no table, unlike for `matrix`),
 * after the Rust tests whose cases the checks mirror: tests/fmi_bad_input.rs and a few
 * sequences of tests/fmi_call_matrix.rs (see below). VR VR: two output value references
 * compared bit for bit after a step replayed from a restored FMU state. The checks name the
 * variables they use by the default FMU's names (their roles: a0, vehicle.m1, bridge.E, ...);
 * ROLE=VR gives the value reference of the variable of that name, ROLE=NAME=VR says that in
 * this build the role is the variable NAME (a slot build: vehicle[1].a0 for a0, vehicle[1].m1
 * for vehicle.m1), whose name the expected messages then contain.
 *
 * Prints one `ok` / `FAIL` line per check and `N checks, M failure(s)`; returns 0 when every
 * check passed, 1 otherwise; exits with 1 when an instance cannot even be set up, and with 2
 * when a ROLE that a check uses is missing. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_driver.h"

/* The cases of tests/fmi_bad_input.rs (and a few sequences of tests/fmi_call_matrix.rs) that
 * the C API can express, each named after what it proves. A call that must fail must return
 * fmi2Error and, where the Rust test checks the message, the message logged during the call
 * must contain the words given; reaching the summary line proves that nothing aborted. */
static int failures = 0, checks = 0;
#define EXPECT(cond, text)                                                             \
    do {                                                                               \
        checks++;                                                                      \
        if (cond) printf("ok   %s\n", text);                                           \
        else { printf("FAIL %s (line %d)\n", text, __LINE__); failures++; }            \
    } while (0)

/* The call returned fmi2Error and the message logged during it contains w1 and w2 (or NULL). */
#define REFUSED(call, w1, w2) (last_message[0] = '\0', refused_with((call), (w1), (w2)))
static int refused_with(fmi2Status st, const char *w1, const char *w2) {
    return st == fmi2Error && strstr(last_message, w1) && (!w2 || strstr(last_message, w2));
}

/* The variables, from the ROLE=VR and ROLE=NAME=VR arguments of `check`. */
static int n_var_args = 0;
static char **var_args = NULL;
/* The argument of `role` (what follows "ROLE="); exits with 2 when there is none. */
static const char *role_arg(const char *role) {
    size_t n = strlen(role);
    for (int i = 0; i < n_var_args; i++)
        if (!strncmp(var_args[i], role, n) && var_args[i][n] == '=') return var_args[i] + n + 1;
    fprintf(stderr, "fmu_driver: check needs the argument %s=VR or %s=NAME=VR\n", role, role);
    exit(2);
}
static fmi2ValueReference var(const char *role) {
    const char *a = role_arg(role), *eq = strrchr(a, '=');
    return (fmi2ValueReference)strtoul(eq ? eq + 1 : a, NULL, 10);
}
/* The build's name of `role`: NAME of ROLE=NAME=VR, else the role itself. */
static const char *name_of(const char *role) {
    static char names[16][128];
    static int next = 0;
    const char *a = role_arg(role), *eq = strrchr(a, '=');
    if (!eq) return role;
    char *out = names[next++ % 16];
    snprintf(out, sizeof names[0], "%.*s", (int)(eq - a), a);
    return out;
}
/* `format` with each %s the build's name of `role` (an expected message), in rotating buffers. */
static const char *said(const char *format, const char *role) {
    static char texts[16][256];
    static int next = 0;
    char *out = texts[next++ % 16];
    snprintf(out, sizeof texts[0], format, name_of(role), name_of(role));
    return out;
}
#define BAD_VR 9999u /* not in the model description */

/* A new instance; the run stops when there is none (a wrong GUID or resource location). */
static fmi2Component fresh(const char *guid) {
    fmi2Component c = api.fmi2Instantiate("check", fmi2CoSimulation, guid, resource_location, &callbacks, fmi2False,
                                          fmi2False);
    if (!c) {
        fprintf(stderr, "fmu_driver: fmi2Instantiate returned NULL: %s\n", last_message);
        exit(1);
    }
    return c;
}

/* Set up from t = 0 and in initialization mode (`in_init`), and initialized (`ready`); the
 * run stops when that fails (nothing else could be checked). */
static fmi2Component in_init(const char *guid) {
    fmi2Component c = fresh(guid);
    if (api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK ||
        api.fmi2EnterInitializationMode(c) != fmi2OK) {
        fprintf(stderr, "fmu_driver: instantiate / setup / enter initialization failed: %s\n", last_message);
        exit(1);
    }
    return c;
}
static fmi2Component ready(const char *guid) {
    fmi2Component c = in_init(guid);
    if (api.fmi2ExitInitializationMode(c) != fmi2OK) {
        fprintf(stderr, "fmu_driver: fmi2ExitInitializationMode failed: %s\n", last_message);
        exit(1);
    }
    return c;
}
/* One check on a fresh instance `c` made by `make` (fresh, in_init, ready), freed after it. */
#define ON(make, cond, text)                                                           \
    do {                                                                               \
        fmi2Component c = make(guid);                                                  \
        EXPECT(cond, text);                                                            \
        api.fmi2FreeInstance(c);                                                       \
    } while (0)

static void check_instantiation(const char *guid) {
    EXPECT(!strcmp(api.fmi2GetVersion(), "2.0"), "fmi2GetVersion is \"2.0\"");
    EXPECT(!strcmp(api.fmi2GetTypesPlatform(), "default"), "fmi2GetTypesPlatform is \"default\"");
    /* Refused: NULL, and the message says why. */
#define NOT_INSTANTIATED(name, type, g, word)                                                  \
    (last_message[0] = '\0', api.fmi2Instantiate(name, type, g, resource_location, &callbacks, 0, 0) == NULL && \
                             strstr(last_message, word))
    const char *no_name = "instanceName is NULL or empty";
    EXPECT(NOT_INSTANTIATED("x", fmi2CoSimulation, "{wrong}", "GUID mismatch"), "wrong GUID: NULL, logged");
    EXPECT(NOT_INSTANTIATED("x", fmi2ModelExchange, guid, "fmi2ModelExchange is not supported"),
           "Model Exchange: NULL, logged");
    EXPECT(NOT_INSTANTIATED("x", 7, guid, "fmuType 7"), "fmuType 7: NULL, logged");
    EXPECT(NOT_INSTANTIATED("", fmi2CoSimulation, guid, no_name), "empty instance name: NULL, logged");
    EXPECT(NOT_INSTANTIATED(NULL, fmi2CoSimulation, guid, no_name), "NULL instance name: NULL, logged");
    EXPECT(NOT_INSTANTIATED("x", fmi2CoSimulation, NULL, "fmuGUID is NULL"), "NULL GUID: NULL, logged");
#undef NOT_INSTANTIATED
    /* No callbacks struct, or one without a logger: errors are logged nowhere, nothing crashes. */
    const fmi2CallbackFunctions no_logger = { NULL, NULL, NULL, NULL, NULL };
    const fmi2CallbackFunctions *without[2] = { NULL, &no_logger };
    for (int k = 0; k < 2; k++) {
        fmi2Component c = api.fmi2Instantiate("x", fmi2CoSimulation, guid, resource_location, without[k], 0, 0);
        int ok = c && api.fmi2DoStep(c, 0.0, 0.01, fmi2True) == fmi2Error && api.fmi2Reset(c) == fmi2OK &&
                 api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
                 api.fmi2EnterInitializationMode(c) == fmi2OK && api.fmi2ExitInitializationMode(c) == fmi2OK &&
                 api.fmi2DoStep(c, 0.0, 0.01, fmi2True) == fmi2OK;
        EXPECT(ok, k == 0 ? "NULL callbacks: a refused call, then a run, without a crash"
                          : "callbacks with logger = NULL: a refused call, then a run, without a crash");
        api.fmi2FreeInstance(c);
    }
}

static void check_call_order(const char *guid) {
    fmi2ValueReference a0 = var("a0");
    fmi2Real v = 1.0;
    /* A step before initialization is not allowed and puts the instance in the error state,
     * where only a few calls remain allowed (FMI 2.0.4, 4.2.4). */
    ON(fresh, REFUSED(api.fmi2DoStep(c, 0.0, 1e-3, fmi2True), "fmi2DoStep is not allowed in state instantiated", NULL),
       "fmi2DoStep in state instantiated: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2ExitInitializationMode(c), "not allowed in state instantiated", NULL),
       "fmi2ExitInitializationMode before Enter: fmi2Error, logged");
    ON(ready, api.fmi2DoStep(c, 0.0, 0.01, fmi2True) == fmi2OK &&
                  REFUSED(api.fmi2DoStep(c, 1e-3, 0.01, fmi2True), "does not match the instance time", NULL),
       "fmi2DoStep at a communication point other than the instance time: fmi2Error, logged");
    ON(ready, api.fmi2Terminate(c) == fmi2OK &&
                  REFUSED(api.fmi2Terminate(c), "fmi2Terminate is not allowed in state terminated", NULL),
       "fmi2Terminate twice: the second is refused, logged");
    ON(ready, api.fmi2Terminate(c) == fmi2OK &&
                  REFUSED(api.fmi2SetReal(c, &a0, 1, &v), "fmi2SetReal is not allowed in state terminated", NULL),
       "fmi2SetReal of the input after fmi2Terminate: fmi2Error, logged");
    /* After a master error: fmi2Terminate is refused, fmi2Reset recovers for a whole new run. */
    ON(ready, api.fmi2DoStep(c, 1.0, 0.01, fmi2True) == fmi2Error &&
                  REFUSED(api.fmi2Terminate(c), "fmi2Terminate is not allowed in state error", NULL) &&
                  api.fmi2Reset(c) == fmi2OK &&
                  api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
                  api.fmi2EnterInitializationMode(c) == fmi2OK && api.fmi2ExitInitializationMode(c) == fmi2OK &&
                  api.fmi2DoStep(c, 0.0, 0.01, fmi2True) == fmi2OK && api.fmi2Terminate(c) == fmi2OK,
       "fmi2Terminate after an error is refused; fmi2Reset recovers a whole run");
    /* A stop time, and a step past it. */
    ON(fresh, api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 0.05) == fmi2OK &&
                  api.fmi2EnterInitializationMode(c) == fmi2OK && api.fmi2ExitInitializationMode(c) == fmi2OK &&
                  REFUSED(api.fmi2DoStep(c, 0.0, 0.1, fmi2True), "goes past stopTime = 0.05", NULL),
       "fmi2DoStep past the stop time: fmi2Error, logged");
}

/* NULL arrays with n > 0 (each on a fresh initialized instance): fmi2Error, and the message
 * names the function and the argument; n = 0 with NULL arrays is valid. */
static void check_null_arrays(const char *guid) {
    fmi2ValueReference a0 = var("a0"), n_spans = var("bridge.nSpans"), profile = var("road.profileFile"),
                       x = var("vehicle.x");
    fmi2Real r[2] = { 0, 0 }, one = 1.0;
    fmi2Integer order = 1;
    fmi2Boolean b = fmi2True;
    fmi2FMUstate s = NULL;
#define NULL_ARRAY(call, function, what, text) \
    ON(ready, REFUSED(call, function, what " is NULL"), text ": fmi2Error, logged")
    NULL_ARRAY(api.fmi2GetReal(c, NULL, 2, r), "fmi2GetReal", "vr", "fmi2GetReal with vr = NULL, nvr = 2");
    NULL_ARRAY(api.fmi2GetReal(c, &a0, 1, NULL), "fmi2GetReal", "value", "fmi2GetReal with value = NULL");
    NULL_ARRAY(api.fmi2GetInteger(c, &n_spans, 1, NULL), "fmi2GetInteger", "value", "fmi2GetInteger with value = NULL");
    NULL_ARRAY(api.fmi2GetBoolean(c, NULL, 1, &b), "fmi2GetBoolean", "vr", "fmi2GetBoolean with vr = NULL");
    NULL_ARRAY(api.fmi2GetString(c, &profile, 1, NULL), "fmi2GetString", "value", "fmi2GetString with value = NULL");
    NULL_ARRAY(api.fmi2SetReal(c, &a0, 1, NULL), "fmi2SetReal", "value", "fmi2SetReal with value = NULL");
    NULL_ARRAY(api.fmi2SetReal(c, NULL, 1, &one), "fmi2SetReal", "vr", "fmi2SetReal with vr = NULL");
    NULL_ARRAY(api.fmi2SetInteger(c, &n_spans, 3, NULL), "fmi2SetInteger", "value",
               "fmi2SetInteger with value = NULL, nvr = 3");
    NULL_ARRAY(api.fmi2SetBoolean(c, NULL, 1, &b), "fmi2SetBoolean", "vr", "fmi2SetBoolean with vr = NULL");
    NULL_ARRAY(api.fmi2SetString(c, &profile, 1, NULL), "fmi2SetString", "value", "fmi2SetString with value = NULL");
    NULL_ARRAY(api.fmi2SetDebugLogging(c, fmi2True, 2, NULL), "fmi2SetDebugLogging", "categories",
               "fmi2SetDebugLogging with categories = NULL, nCategories = 2");
    NULL_ARRAY(api.fmi2SetRealInputDerivatives(c, &a0, 1, NULL, &one), "fmi2SetRealInputDerivatives", "order",
               "fmi2SetRealInputDerivatives with order = NULL");
    NULL_ARRAY(api.fmi2GetRealOutputDerivatives(c, &x, 1, &order, NULL), "fmi2GetRealOutputDerivatives", "value",
               "fmi2GetRealOutputDerivatives with value = NULL");
    NULL_ARRAY(api.fmi2GetFMUstate(c, NULL), "fmi2GetFMUstate", "FMUstate out-pointer",
               "fmi2GetFMUstate with FMUstate = NULL");
    NULL_ARRAY(api.fmi2DeSerializeFMUstate(c, NULL, 100, &s), "fmi2DeSerializeFMUstate", "serializedState",
               "fmi2DeSerializeFMUstate with serializedState = NULL, size = 100");
    NULL_ARRAY(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, NULL), "fmi2GetRealStatus", "value",
               "fmi2GetRealStatus with value = NULL");
#undef NULL_ARRAY
    ON(ready, api.fmi2GetReal(c, NULL, 0, NULL) == fmi2OK && api.fmi2SetReal(c, NULL, 0, NULL) == fmi2OK &&
                  api.fmi2SetDebugLogging(c, fmi2True, 0, NULL) == fmi2OK,
       "nvr = 0 with NULL arrays (fmi2GetReal, fmi2SetReal, fmi2SetDebugLogging): fmi2OK");
    /* A NULL entry in an array of strings, and an unknown log category. */
    const fmi2String null_string = NULL, cats[2] = { "logEvents", NULL }, nonsense = "logNonsense";
    ON(fresh, REFUSED(api.fmi2SetString(c, &profile, 1, &null_string), "fmi2SetString", "is NULL"),
       "fmi2SetString of a NULL string: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SetDebugLogging(c, fmi2True, 2, cats), "a category is NULL", NULL),
       "fmi2SetDebugLogging with a NULL category: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SetDebugLogging(c, fmi2True, 1, &nonsense), "unknown log category \"logNonsense\"", NULL),
       "fmi2SetDebugLogging of an unknown category: fmi2Error, logged");
}

/* The parameter set just before (`set`: that call's status) is accepted by its setter and
 * refused by fmi2ExitInitializationMode, with its name and value and the allowed range. */
static int exit_refuses(fmi2Component c, fmi2Status set, const char *name_and_value) {
    return set == fmi2OK &&
           REFUSED(api.fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode", name_and_value) &&
           strstr(last_message, "allowed");
}

/* Unknown value references, wrong types, non-finite and out-of-range values, bad steps. */
static void check_values(const char *guid) {
    fmi2ValueReference a0 = var("a0"), m1 = var("vehicle.m1"), m2 = var("vehicle.m2"), e = var("bridge.E"),
                       dt = var("solver.dt"), zeta = var("bridge.dampingRatio"), n_spans = var("bridge.nSpans"),
                       per_span = var("bridge.elementsPerSpan"), profile = var("road.profileFile"), bad = BAD_VR;
    fmi2Real r = 0.0, nan = strtod("nan", NULL), inf = strtod("inf", NULL), minus_one = -1.0, zero = 0.0, one = 1.0;
    fmi2Integer i = 1, n0 = 0, n1000 = 1000, order = 1;
    fmi2Boolean b = fmi2True;
    fmi2String s = NULL;
    ON(fresh, REFUSED(api.fmi2SetReal(c, &bad, 1, &r), "fmi2SetReal", "unknown value reference 9999"),
       "fmi2SetReal of an unknown value reference: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SetInteger(c, &bad, 1, &i), "fmi2SetInteger", "unknown value reference 9999"),
       "fmi2SetInteger of an unknown value reference: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2GetReal(c, &n_spans, 1, &r), "variable bridge.nSpans is of type Integer, not Real", NULL),
       "fmi2GetReal of an Integer variable: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2SetBoolean(c, &m1, 1, &b), said("variable %s is of type Real, not Boolean", "vehicle.m1"), NULL),
       "fmi2SetBoolean of a Real variable: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2GetString(c, &a0, 1, &s), said("variable %s is of type Real, not String", "a0"), NULL),
       "fmi2GetString of a Real variable: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2GetInteger(c, &profile, 1, &i), "road.profileFile is of type String, not Integer", NULL),
       "fmi2GetInteger of a String variable: fmi2Error, logged");

    /* Non-finite values are refused by fmi2SetReal itself. */
    ON(fresh, REFUSED(api.fmi2SetReal(c, &m1, 1, &nan), said("variable %s = NaN is not finite", "vehicle.m1"), NULL),
       "fmi2SetReal of a parameter to NaN: fmi2Error, logged");
    ON(in_init, REFUSED(api.fmi2SetReal(c, &e, 1, &inf), "variable bridge.E = inf is not finite", NULL),
       "fmi2SetReal of a parameter to +inf in initialization mode: fmi2Error, logged");
    fmi2Real minus_inf = -inf;
    ON(fresh, REFUSED(api.fmi2SetReal(c, &dt, 1, &minus_inf), "variable solver.dt = -inf is not finite", NULL),
       "fmi2SetReal of a parameter to -inf: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SetReal(c, &a0, 1, &nan), said("variable %s = NaN is not finite", "a0"), NULL) &&
                  REFUSED(api.fmi2DoStep(c, 0.0, 0.01, fmi2True), "fmi2DoStep is not allowed in state error", NULL),
       "the input a0 = NaN before fmi2DoStep: fmi2SetReal refused, logged, and no step is made with it");
    ON(ready, REFUSED(api.fmi2SetRealInputDerivatives(c, &a0, 1, &order, &inf), said("der(%s) = inf is not finite", "a0"), NULL),
       "fmi2SetRealInputDerivatives of +inf: fmi2Error, logged");

    /* Finite but out of range. */
    ON(in_init, exit_refuses(c, api.fmi2SetReal(c, &m2, 1, &minus_one), said("%s = -1", "vehicle.m2")),
       "a negative mass (vehicle.m2 = -1): fmi2ExitInitializationMode refuses it, logged");
    ON(in_init, exit_refuses(c, api.fmi2SetReal(c, &dt, 1, &zero), "solver.dt = 0"),
       "a zero time step (solver.dt = 0): fmi2ExitInitializationMode refuses it, logged");
    ON(in_init, exit_refuses(c, api.fmi2SetReal(c, &zeta, 1, &one), "bridge.dampingRatio = 1"),
       "a damping ratio of 1: fmi2ExitInitializationMode refuses it, logged");
    ON(in_init, exit_refuses(c, api.fmi2SetInteger(c, &n_spans, 1, &n0), "bridge.nSpans = 0"),
       "zero spans (bridge.nSpans = 0): fmi2ExitInitializationMode refuses it, logged");
    ON(in_init, api.fmi2SetInteger(c, &n_spans, 1, &n1000) == fmi2OK &&
                    api.fmi2SetInteger(c, &per_span, 1, &n1000) == fmi2OK &&
                    REFUSED(api.fmi2ExitInitializationMode(c), "bridge.nSpans = 1000", "at most 250000 elements"),
       "1000 spans x 1000 elements (each allowed alone): fmi2ExitInitializationMode refuses them, logged");
    ON(fresh, api.fmi2SetReal(c, &m1, 1, &zero) == fmi2OK &&
                  api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK &&
                  api.fmi2EnterInitializationMode(c) == fmi2OK && exit_refuses(c, fmi2OK, said("%s = 0", "vehicle.m1")),
       "a zero mass set while instantiated: fmi2EnterInitializationMode accepts it, "
       "fmi2ExitInitializationMode refuses it, logged");

    /* Bad experiment and step arguments. */
    ON(fresh, REFUSED(api.fmi2SetupExperiment(c, fmi2False, 0.0, nan, fmi2False, 0.0), "startTime = NaN", NULL),
       "fmi2SetupExperiment with startTime = NaN: fmi2Error, logged");
    ON(fresh, REFUSED(api.fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, -1.0), "stopTime = -1", NULL),
       "fmi2SetupExperiment with stopTime < startTime: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2DoStep(c, 0.0, -1e-3, fmi2True), "communicationStepSize = -0.001", NULL),
       "fmi2DoStep with a negative step: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2DoStep(c, 0.0, 0.0, fmi2True), "communicationStepSize = 0", NULL),
       "fmi2DoStep with a zero step: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2DoStep(c, 0.0, nan, fmi2True), "communicationStepSize = NaN", NULL),
       "fmi2DoStep with a NaN step: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2DoStep(c, 0.0, inf, fmi2True), "communicationStepSize = inf", NULL),
       "fmi2DoStep with an infinite step: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2DoStep(c, 0.0, 1e300, fmi2True), "1e9 substeps", NULL),
       "fmi2DoStep with a step of 1e300 s (more than 1e9 substeps): fmi2Error, logged");
    ON(ready, api.fmi2DoStep(c, 0.0, 0.01, fmi2True) == fmi2OK &&
                  REFUSED(api.fmi2DoStep(c, nan, 0.01, fmi2True), "currentCommunicationPoint = NaN", NULL),
       "fmi2DoStep at currentCommunicationPoint = NaN: fmi2Error, logged");
}

/* FMU-state pointers that are NULL or not the FMU's. */
static void check_fmu_state_pointers(const char *guid) {
    size_t size = 0;
    fmi2FMUstate s = NULL;
    uint64_t fake[64]; /* aligned and readable, but not an FMU state */
    memset(fake, 0, sizeof fake);
    fmi2Byte small[10];
    ON(ready, REFUSED(api.fmi2SetFMUstate(c, NULL), "fmi2SetFMUstate", "FMUstate is NULL"),
       "fmi2SetFMUstate(NULL): fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SerializedFMUstateSize(c, NULL, &size), "fmi2SerializedFMUstateSize", "FMUstate is NULL"),
       "fmi2SerializedFMUstateSize of a NULL FMU state: fmi2Error, logged");
    ON(ready, REFUSED(api.fmi2SetFMUstate(c, (fmi2FMUstate)fake), "not created by this FMU", NULL),
       "fmi2SetFMUstate of memory that is not an FMU state: fmi2Error, logged");
    ON(ready, api.fmi2GetFMUstate(c, &s) == fmi2OK &&
                  REFUSED(api.fmi2SerializedFMUstateSize(c, s, NULL), "size is NULL", NULL),
       "fmi2SerializedFMUstateSize with size = NULL: fmi2Error, logged");
    s = NULL;
    ON(ready, api.fmi2GetFMUstate(c, &s) == fmi2OK &&
                  REFUSED(api.fmi2SerializeFMUstate(c, s, small, sizeof small), "size = 10 is smaller", NULL),
       "fmi2SerializeFMUstate into a buffer too small: fmi2Error, logged");
    s = NULL;
    ON(ready, api.fmi2FreeFMUstate(c, NULL) == fmi2OK && api.fmi2FreeFMUstate(c, &s) == fmi2OK && s == NULL,
       "fmi2FreeFMUstate of NULL and of a NULL FMU state: fmi2OK, nothing to do");
}

/* Bytes that are not a serialized FMU state: every one fmi2Error, no FMU state returned, logged. */
static int garbage_refused(fmi2Component c, const fmi2Byte *bytes, size_t n) {
    fmi2FMUstate s = NULL;
    return REFUSED(api.fmi2DeSerializeFMUstate(c, bytes, n, &s), "fmi2DeSerializeFMUstate", NULL) && s == NULL;
}

/* Serialized FMU states: a bit-identical replay in another instance, and damaged bytes. */
static void check_fmu_states(const char *guid, fmi2ValueReference out_a, fmi2ValueReference out_b) {
    fmi2Component c = ready(guid);
    int ok = 1;
    for (int k = 0; k < 20 && ok; k++) ok = api.fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True) == fmi2OK;
    EXPECT(ok, "20 steps of 1 ms: fmi2OK");
    fmi2FMUstate s = NULL, s2 = NULL;
    size_t size = 0;
    EXPECT(api.fmi2GetFMUstate(c, &s) == fmi2OK && api.fmi2SerializedFMUstateSize(c, s, &size) == fmi2OK && size > 0,
           "fmi2GetFMUstate and fmi2SerializedFMUstateSize");
    fmi2Byte *buf = malloc(size + 1), *bad = malloc(size + 1);
    EXPECT(api.fmi2SerializeFMUstate(c, s, buf, size) == fmi2OK, "fmi2SerializeFMUstate");
    EXPECT(garbage_refused(c, buf, size - 1), "fmi2DeSerializeFMUstate of a truncated buffer: fmi2Error, logged");
    api.fmi2FreeInstance(c); /* with the FMU state s */

    /* Damaged bytes, on one instance (deserializing is allowed in the error state that the
     * first refusal leaves): every truncation, one byte flipped at every position, and one
     * byte too many. */
    c = ready(guid);
    int refused = 1;
    size_t n_cases = 0;
    for (size_t n = 0; n < size; n++, n_cases++) refused &= garbage_refused(c, buf, n);
    for (size_t i = 0; i < size; i++, n_cases++) {
        memcpy(bad, buf, size);
        bad[i] ^= (fmi2Byte)0x5a;
        refused &= garbage_refused(c, bad, size);
    }
    memcpy(bad, buf, size);
    bad[size] = 0;
    refused &= garbage_refused(c, bad, size + 1);
    n_cases++;
    char text[160];
    snprintf(text, sizeof text,
             "fmi2DeSerializeFMUstate of %lu damaged states (truncated, a byte flipped, a byte too many): "
             "fmi2Error, logged", (unsigned long)n_cases);
    EXPECT(refused, text);
    s2 = NULL;
    EXPECT(api.fmi2DeSerializeFMUstate(c, buf, size, &s2) == fmi2OK && api.fmi2SetFMUstate(c, s2) == fmi2OK &&
               api.fmi2FreeFMUstate(c, &s2) == fmi2OK && api.fmi2DoStep(c, 20e-3, 1e-3, fmi2True) == fmi2OK,
           "after them the instance still restores the intact state and steps on");
    api.fmi2FreeInstance(c);

    /* The intact bytes in another instance: a step replayed from the restored state gives the
     * same bits. */
    c = ready(guid);
    s2 = NULL;
    EXPECT(api.fmi2DeSerializeFMUstate(c, buf, size, &s2) == fmi2OK && api.fmi2SetFMUstate(c, s2) == fmi2OK,
           "fmi2DeSerializeFMUstate + fmi2SetFMUstate in another instance");
    fmi2Real t_last = -1.0;
    EXPECT(api.fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_last) == fmi2OK,
           "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
    fmi2ValueReference out[2] = { out_a, out_b }; /* compared bit for bit */
    fmi2Real y1[2] = { 0, 0 }, y2[2] = { 1, 1 };
    ok = api.fmi2DoStep(c, t_last, 1e-3, fmi2False) == fmi2OK && api.fmi2GetReal(c, out, 2, y1) == fmi2OK;
    ok = ok && api.fmi2SetFMUstate(c, s2) == fmi2OK && api.fmi2DoStep(c, t_last, 1e-3, fmi2False) == fmi2OK &&
         api.fmi2GetReal(c, out, 2, y2) == fmi2OK;
    EXPECT(ok && !memcmp(y1, y2, sizeof y1), "a step replayed from a restored state gives the same bits");
    EXPECT(api.fmi2FreeFMUstate(c, &s2) == fmi2OK && s2 == NULL, "fmi2FreeFMUstate sets the pointer to NULL");
    EXPECT(api.fmi2Terminate(c) == fmi2OK, "fmi2Terminate");
    EXPECT(REFUSED(api.fmi2DoStep(c, t_last, 1e-3, fmi2True), "fmi2DoStep is not allowed in state terminated", NULL),
           "fmi2DoStep after fmi2Terminate: fmi2Error, logged");
    EXPECT(api.fmi2Reset(c) == fmi2OK, "fmi2Reset from the error state");
    api.fmi2FreeInstance(c);
    free(buf);
    free(bad);
}

int check(const char *guid, fmi2ValueReference out_a, fmi2ValueReference out_b, int n_vars, char **vars) {
    n_var_args = n_vars;
    var_args = vars;
    quiet = 1;
    check_instantiation(guid);
    check_call_order(guid);
    check_null_arrays(guid);
    check_values(guid);
    check_fmu_state_pointers(guid);
    check_fmu_states(guid, out_a, out_b);
    printf("%d checks, %d failure(s)\n", checks, failures);
    return failures ? 1 : 0;
}
