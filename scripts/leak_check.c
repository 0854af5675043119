/* Leak check driver: N cycles of instantiate / setup / enter / exit / 10 doSteps /
 * get + serialize + deserialize + set FMU state / free, against the real shared library.
 * Usage: leak_check LIB GUID N [nSpans elementsPerSpan keep]  (the last three: memory per instance)
 * Environment: LEAK_RESOURCES, the fmuResourceLocation URI (a folder with a build.toml: a slot
 * build); LEAK_VRS="A0,X,RULE", the value references of its input a0, an output and
 * solver.modalIntegration (default 49,50,92: the default FMU's a0, vehicle.x and rule). Nine
 * cycles in ten set the rule to "newmark" (the finite-element bridge by Newmark's rule), the
 * tenth keeps the default "auto" (the bridge's modes, from a dense eigensolve that valgrind runs
 * some 40 times slower): both paths, each many times.
 * The FMI 2.0 types and function types come from tests/c/fmi2_abi.h, generated from the
 * crate's declarations (compile with -Itests/c). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dlfcn.h>
#include "fmi2_abi.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String cat, fmi2String fmt, ...) {
    (void)env; (void)cat;
    if (status >= fmi2Error) { va_list ap; va_start(ap, fmt); fprintf(stderr, "[%s] ", name); vfprintf(stderr, fmt, ap); fprintf(stderr, "\n"); va_end(ap); }
}

/* The functions used, resolved with dlsym into pointers of the header's function types. */
#define FUNCTIONS(X) X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment) \
    X(fmi2EnterInitializationMode) X(fmi2ExitInitializationMode) X(fmi2DoStep) X(fmi2SetReal) \
    X(fmi2SetInteger) X(fmi2SetString) X(fmi2GetReal) X(fmi2GetFMUstate) X(fmi2SetFMUstate) X(fmi2FreeFMUstate) \
    X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate) X(fmi2DeSerializeFMUstate)
#define DECLARE(name) static name##TYPE *p_##name;
FUNCTIONS(DECLARE)

#define CHECK(x) do { if ((x) != fmi2OK) { fprintf(stderr, "FAILED: %s (line %d)\n", #x, __LINE__); exit(2); } } while (0)

static long rss_kb(void) {
    FILE *f = fopen("/proc/self/status", "r"); char line[256]; long kb = -1;
    while (f && fgets(line, sizeof line, f)) if (!strncmp(line, "VmRSS:", 6)) kb = atol(line + 6);
    if (f) fclose(f);
    return kb;
}

int main(int argc, char **argv) {
    if (argc < 4) { fprintf(stderr, "usage: %s LIB GUID N [nSpans elementsPerSpan keep]\n", argv[0]); return 2; }
    void *lib = dlopen(argv[1], RTLD_NOW);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
#define LOAD(name) p_##name = (name##TYPE *)dlsym(lib, #name); if (!p_##name) { fprintf(stderr, "missing %s\n", #name); return 2; }
    FUNCTIONS(LOAD)
    const char *guid = argv[2];
    long n = atol(argv[3]);
    fmi2CallbackFunctions cb = { logger, NULL, NULL, NULL, NULL };
    if (argc >= 7) {
        /* Memory per instance: keep `keep` instances of nSpans x elementsPerSpan alive. */
        int spans = atoi(argv[4]), eps = atoi(argv[5]); long keep = atol(argv[6]);
        fmi2ValueReference vr_spans = 0, vr_eps = 3; /* bridge.nSpans, bridge.elementsPerSpan */
        fmi2Component *all = calloc(keep, sizeof(fmi2Component));
        long before = rss_kb();
        for (long i = 0; i < keep; i++) {
            all[i] = p_fmi2Instantiate("mem", fmi2CoSimulation, guid, NULL, &cb, fmi2False, fmi2False);
            if (!all[i]) return 2;
            CHECK(p_fmi2SetInteger(all[i], &vr_spans, 1, &spans));
            CHECK(p_fmi2SetInteger(all[i], &vr_eps, 1, &eps));
            CHECK(p_fmi2SetupExperiment(all[i], 0, 0, 0, 0, 0));
            CHECK(p_fmi2EnterInitializationMode(all[i]));
            CHECK(p_fmi2ExitInitializationMode(all[i]));
            CHECK(p_fmi2DoStep(all[i], 0.0, 0.01, 1));
        }
        long after = rss_kb();
        printf("nSpans=%d elementsPerSpan=%d: %ld instances, RSS %ld -> %ld kB, %.1f kB per instance\n",
               spans, eps, keep, before, after, (double)(after - before) / keep);
        for (long i = 0; i < keep; i++) p_fmi2FreeInstance(all[i]);
        free(all);
        return 0;
    }
    /* a0, vehicle.x, solver.modalIntegration (value reference = row of src/model/variables.rs) */
    fmi2ValueReference vrs[2] = { 49, 50 }, vr_rule = 92;
    const char *resources = getenv("LEAK_RESOURCES"), *pair = getenv("LEAK_VRS");
    if (pair && sscanf(pair, "%u,%u,%u", &vrs[0], &vrs[1], &vr_rule) != 3) { fprintf(stderr, "LEAK_VRS: A0,X,RULE\n"); return 2; }
    fmi2String newmark = "newmark";
    for (long i = 0; i < n; i++) {
        fmi2Component c = p_fmi2Instantiate("leak", fmi2CoSimulation, guid, resources, &cb, fmi2False, fmi2False);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 2; }
        if (i % 10 != 0) CHECK(p_fmi2SetString(c, &vr_rule, 1, &newmark));
        CHECK(p_fmi2SetupExperiment(c, 0, 0, 0, 0, 0));
        CHECK(p_fmi2EnterInitializationMode(c));
        CHECK(p_fmi2ExitInitializationMode(c));
        for (int k = 0; k < 10; k++) CHECK(p_fmi2DoStep(c, k * 0.01, 0.01, 1));
        fmi2Real out[2];
        CHECK(p_fmi2GetReal(c, vrs, 2, out));
        fmi2FMUstate s = NULL, s2 = NULL; size_t size = 0;
        CHECK(p_fmi2GetFMUstate(c, &s));
        CHECK(p_fmi2SerializedFMUstateSize(c, s, &size));
        fmi2Byte *buf = malloc(size);
        CHECK(p_fmi2SerializeFMUstate(c, s, buf, size));
        CHECK(p_fmi2DeSerializeFMUstate(c, buf, size, &s2));
        CHECK(p_fmi2SetFMUstate(c, s2));
        CHECK(p_fmi2DoStep(c, 0.1, 0.01, 1));
        CHECK(p_fmi2GetFMUstate(c, &s)); /* into the existing state: buffers reused */
        CHECK(p_fmi2FreeFMUstate(c, &s));
        /* every other cycle the master forgets s2: fmi2FreeInstance must free it */
        if (i % 2 == 0) CHECK(p_fmi2FreeFMUstate(c, &s2));
        free(buf);
        p_fmi2FreeInstance(c);
    }
    printf("%ld cycles done\n", n);
    dlclose(lib);
    return 0;
}
