/* Leak check driver: N cycles of instantiate / setup / enter / exit / 10 doSteps /
 * get + serialize + deserialize + set FMU state / free, against the real shared library.
 * Usage: leak_check GUID N [nSpans elementsPerSpan]  (the last two: memory per instance) */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dlfcn.h>

#include "fmi2_abi.h" /* tests/c/: the project's one declaration of the FMI 2 C ABI */

typedef fmi2Component C;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String cat, fmi2String fmt, ...) {
    (void)env; (void)cat;
    if (status >= fmi2Error) { va_list ap; va_start(ap, fmt); fprintf(stderr, "[%s] ", name); vfprintf(stderr, fmt, ap); fprintf(stderr, "\n"); va_end(ap); }
}

#define F(name) static name##TYPE *name##_p;
F(fmi2Instantiate) F(fmi2FreeInstance) F(fmi2SetupExperiment) F(fmi2EnterInitializationMode)
F(fmi2ExitInitializationMode) F(fmi2DoStep) F(fmi2SetReal) F(fmi2SetInteger) F(fmi2GetReal)
F(fmi2GetFMUstate) F(fmi2SetFMUstate) F(fmi2FreeFMUstate) F(fmi2SerializedFMUstateSize)
F(fmi2SerializeFMUstate) F(fmi2DeSerializeFMUstate)
#undef F

#define CHECK(x) do { if ((x) != 0) { fprintf(stderr, "FAILED: %s (line %d)\n", #x, __LINE__); exit(2); } } while (0)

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
#define L(name) *(void **)&name##_p = dlsym(lib, #name); if (!name##_p) { fprintf(stderr, "missing %s\n", #name); return 2; }
    L(fmi2Instantiate) L(fmi2FreeInstance) L(fmi2SetupExperiment) L(fmi2EnterInitializationMode)
    L(fmi2ExitInitializationMode) L(fmi2DoStep) L(fmi2SetReal) L(fmi2SetInteger) L(fmi2GetReal)
    L(fmi2GetFMUstate) L(fmi2SetFMUstate) L(fmi2FreeFMUstate) L(fmi2SerializedFMUstateSize)
    L(fmi2SerializeFMUstate) L(fmi2DeSerializeFMUstate)
    const char *guid = argv[2];
    long n = atol(argv[3]);
    fmi2CallbackFunctions cb = { logger, NULL, NULL, NULL, NULL };
    if (argc >= 7) {
        /* Memory per instance: keep `keep` instances of nSpans x elementsPerSpan alive. */
        int spans = atoi(argv[4]), eps = atoi(argv[5]); long keep = atol(argv[6]);
        fmi2ValueReference vr_spans = 0, vr_eps = 3; /* bridge.nSpans, bridge.elementsPerSpan */
        C *all = calloc(keep, sizeof(C));
        long before = rss_kb();
        for (long i = 0; i < keep; i++) {
            all[i] = fmi2Instantiate_p("mem", 1, guid, NULL, &cb, 0, 0);
            if (!all[i]) return 2;
            CHECK(fmi2SetInteger_p(all[i], &vr_spans, 1, &spans));
            CHECK(fmi2SetInteger_p(all[i], &vr_eps, 1, &eps));
            CHECK(fmi2SetupExperiment_p(all[i], 0, 0, 0, 0, 0));
            CHECK(fmi2EnterInitializationMode_p(all[i]));
            CHECK(fmi2ExitInitializationMode_p(all[i]));
            CHECK(fmi2DoStep_p(all[i], 0.0, 0.01, 1));
        }
        long after = rss_kb();
        printf("nSpans=%d elementsPerSpan=%d: %ld instances, RSS %ld -> %ld kB, %.1f kB per instance\n",
               spans, eps, keep, before, after, (double)(after - before) / keep);
        for (long i = 0; i < keep; i++) fmi2FreeInstance_p(all[i]);
        free(all);
        return 0;
    }
    fmi2ValueReference vrs[2] = { 49, 50 }; /* a0, vehicle.x (value reference = row of src/model/variables.rs) */
    for (long i = 0; i < n; i++) {
        C c = fmi2Instantiate_p("leak", 1, guid, NULL, &cb, 0, 0);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 2; }
        CHECK(fmi2SetupExperiment_p(c, 0, 0, 0, 0, 0));
        CHECK(fmi2EnterInitializationMode_p(c));
        CHECK(fmi2ExitInitializationMode_p(c));
        for (int k = 0; k < 10; k++) CHECK(fmi2DoStep_p(c, k * 0.01, 0.01, 1));
        double out[2];
        CHECK(fmi2GetReal_p(c, vrs, 2, out));
        fmi2FMUstate s = NULL, s2 = NULL; size_t size = 0;
        CHECK(fmi2GetFMUstate_p(c, &s));
        CHECK(fmi2SerializedFMUstateSize_p(c, s, &size));
        fmi2Byte *buf = malloc(size);
        CHECK(fmi2SerializeFMUstate_p(c, s, buf, size));
        CHECK(fmi2DeSerializeFMUstate_p(c, buf, size, &s2));
        CHECK(fmi2SetFMUstate_p(c, s2));
        CHECK(fmi2DoStep_p(c, 0.1, 0.01, 1));
        CHECK(fmi2GetFMUstate_p(c, &s)); /* into the existing state: buffers reused */
        CHECK(fmi2FreeFMUstate_p(c, &s));
        /* every other cycle the master forgets s2: fmi2FreeInstance must free it */
        if (i % 2 == 0) CHECK(fmi2FreeFMUstate_p(c, &s2));
        free(buf);
        fmi2FreeInstance_p(c);
    }
    printf("%ld cycles done\n", n);
    dlclose(lib);
    return 0;
}
