/* Leak check driver: N cycles of instantiate / setup / enter / exit / 10 doSteps /
 * get + serialize + deserialize + set FMU state / free, against the real shared library.
 * Usage: leak_check GUID N [nSpans elementsPerSpan]  (the last two: memory per instance) */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dlfcn.h>

typedef void *C;
typedef int S;
typedef void (*Logger)(void *, const char *, int, const char *, const char *, ...);
typedef struct { Logger logger; void *alloc; void *freem; void *stepFinished; void *env; } Callbacks;

static void logger(void *env, const char *name, int status, const char *cat, const char *fmt, ...) {
    (void)env; (void)cat;
    if (status >= 3) { va_list ap; va_start(ap, fmt); fprintf(stderr, "[%s] ", name); vfprintf(stderr, fmt, ap); fprintf(stderr, "\n"); va_end(ap); }
}

#define F(ret, name, args) typedef ret (*name##_t) args; static name##_t name;
F(C, fmi2Instantiate, (const char *, int, const char *, const char *, const Callbacks *, int, int))
F(void, fmi2FreeInstance, (C))
F(S, fmi2SetupExperiment, (C, int, double, double, int, double))
F(S, fmi2EnterInitializationMode, (C))
F(S, fmi2ExitInitializationMode, (C))
F(S, fmi2DoStep, (C, double, double, int))
F(S, fmi2SetReal, (C, const unsigned *, size_t, const double *))
F(S, fmi2SetInteger, (C, const unsigned *, size_t, const int *))
F(S, fmi2GetReal, (C, const unsigned *, size_t, double *))
F(S, fmi2GetFMUstate, (C, void **))
F(S, fmi2SetFMUstate, (C, void *))
F(S, fmi2FreeFMUstate, (C, void **))
F(S, fmi2SerializedFMUstateSize, (C, void *, size_t *))
F(S, fmi2SerializeFMUstate, (C, void *, char *, size_t))
F(S, fmi2DeSerializeFMUstate, (C, const char *, size_t, void **))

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
#define L(name) name = (name##_t)dlsym(lib, #name); if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }
    L(fmi2Instantiate) L(fmi2FreeInstance) L(fmi2SetupExperiment) L(fmi2EnterInitializationMode)
    L(fmi2ExitInitializationMode) L(fmi2DoStep) L(fmi2SetReal) L(fmi2SetInteger) L(fmi2GetReal)
    L(fmi2GetFMUstate) L(fmi2SetFMUstate) L(fmi2FreeFMUstate) L(fmi2SerializedFMUstateSize)
    L(fmi2SerializeFMUstate) L(fmi2DeSerializeFMUstate)
    const char *guid = argv[2];
    long n = atol(argv[3]);
    Callbacks cb = { logger, NULL, NULL, NULL, NULL };
    if (argc >= 7) {
        /* Memory per instance: keep `keep` instances of nSpans x elementsPerSpan alive. */
        int spans = atoi(argv[4]), eps = atoi(argv[5]); long keep = atol(argv[6]);
        unsigned vr_spans = 0, vr_eps = 3; /* bridge.nSpans, bridge.elementsPerSpan */
        C *all = calloc(keep, sizeof(C));
        long before = rss_kb();
        for (long i = 0; i < keep; i++) {
            all[i] = fmi2Instantiate("mem", 1, guid, NULL, &cb, 0, 0);
            if (!all[i]) return 2;
            CHECK(fmi2SetInteger(all[i], &vr_spans, 1, &spans));
            CHECK(fmi2SetInteger(all[i], &vr_eps, 1, &eps));
            CHECK(fmi2SetupExperiment(all[i], 0, 0, 0, 0, 0));
            CHECK(fmi2EnterInitializationMode(all[i]));
            CHECK(fmi2ExitInitializationMode(all[i]));
            CHECK(fmi2DoStep(all[i], 0.0, 0.01, 1));
        }
        long after = rss_kb();
        printf("nSpans=%d elementsPerSpan=%d: %ld instances, RSS %ld -> %ld kB, %.1f kB per instance\n",
               spans, eps, keep, before, after, (double)(after - before) / keep);
        for (long i = 0; i < keep; i++) fmi2FreeInstance(all[i]);
        free(all);
        return 0;
    }
    unsigned vrs[2] = { 49, 50 }; /* a0, vehicle.x (value reference = row of src/model/variables.rs) */
    for (long i = 0; i < n; i++) {
        C c = fmi2Instantiate("leak", 1, guid, NULL, &cb, 0, 0);
        if (!c) { fprintf(stderr, "instantiate failed\n"); return 2; }
        CHECK(fmi2SetupExperiment(c, 0, 0, 0, 0, 0));
        CHECK(fmi2EnterInitializationMode(c));
        CHECK(fmi2ExitInitializationMode(c));
        for (int k = 0; k < 10; k++) CHECK(fmi2DoStep(c, k * 0.01, 0.01, 1));
        double out[2];
        CHECK(fmi2GetReal(c, vrs, 2, out));
        void *s = NULL, *s2 = NULL; size_t size = 0;
        CHECK(fmi2GetFMUstate(c, &s));
        CHECK(fmi2SerializedFMUstateSize(c, s, &size));
        char *buf = malloc(size);
        CHECK(fmi2SerializeFMUstate(c, s, buf, size));
        CHECK(fmi2DeSerializeFMUstate(c, buf, size, &s2));
        CHECK(fmi2SetFMUstate(c, s2));
        CHECK(fmi2DoStep(c, 0.1, 0.01, 1));
        CHECK(fmi2GetFMUstate(c, &s)); /* into the existing state: buffers reused */
        CHECK(fmi2FreeFMUstate(c, &s));
        /* every other cycle the master forgets s2: fmi2FreeInstance must free it */
        if (i % 2 == 0) CHECK(fmi2FreeFMUstate(c, &s2));
        free(buf);
        fmi2FreeInstance(c);
    }
    printf("%ld cycles done\n", n);
    dlclose(lib);
    return 0;
}
