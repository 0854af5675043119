/* fmu_driver.h: what the modes of fmu_driver share. fmu_driver.c (main, `run`) loads the
 * library, looks the functions below up into `api` and dispatches to a mode; fmu_checks.c
 * (`check`) and fmu_matrix.c (`matrix`) call the FMU through `api` and pass `callbacks`, whose
 * logger records what the FMU logs. */
#ifndef FMU_DRIVER_H
#define FMU_DRIVER_H

#include <stddef.h>

#include "fmi2_abi.h"

/* Every FMI function that a mode calls, looked up by the standard's name: all must be exported
 * (the matrix calls every function that takes an instance, tests/fmi_support/standard.rs). */
#define FMU_FUNCTIONS(X)                                                                  \
    X(fmi2GetVersion) X(fmi2GetTypesPlatform) X(fmi2Instantiate) X(fmi2FreeInstance)      \
    X(fmi2SetDebugLogging) X(fmi2SetupExperiment) X(fmi2EnterInitializationMode)          \
    X(fmi2ExitInitializationMode) X(fmi2Terminate) X(fmi2Reset) X(fmi2GetReal)            \
    X(fmi2GetInteger) X(fmi2GetBoolean) X(fmi2GetString) X(fmi2SetReal) X(fmi2SetInteger) \
    X(fmi2SetBoolean) X(fmi2SetString) X(fmi2GetFMUstate) X(fmi2SetFMUstate)              \
    X(fmi2FreeFMUstate) X(fmi2SerializedFMUstateSize) X(fmi2SerializeFMUstate)            \
    X(fmi2DeSerializeFMUstate) X(fmi2GetDirectionalDerivative)                            \
    X(fmi2SetRealInputDerivatives) X(fmi2GetRealOutputDerivatives) X(fmi2DoStep)          \
    X(fmi2CancelStep) X(fmi2GetStatus) X(fmi2GetRealStatus) X(fmi2GetIntegerStatus)       \
    X(fmi2GetBooleanStatus) X(fmi2GetStringStatus)

#define FMU_FIELD(name) name##TYPE *name;
typedef struct { FMU_FUNCTIONS(FMU_FIELD) } FmuFunctions;
#undef FMU_FIELD

/* The functions of the loaded library (fmu_driver.c). */
extern FmuFunctions api;
/* The fmuResourceLocation that every fmi2Instantiate passes (main's --resources; NULL without). */
extern const char *resource_location;
/* Fills `api` through `sym` (a function of the loaded library by name); reports each missing
 * one on stderr; 1 when all were found. */
int lookup(void *(*sym)(const char *name));

/* The callbacks that the modes pass to fmi2Instantiate: their logger formats each message into
 * `last_message`, appends the ones of status >= fmi2Error to `errors` (one per line, as long as
 * they fit) and counts them in `n_errors`, and prints the ones of status >= fmi2Warning to
 * stderr unless `quiet` (set by check and matrix, whose refused calls log on purpose). */
extern const fmi2CallbackFunctions callbacks;
extern int quiet;
extern char last_message[1024]; /* the last message received, formatted */
extern char errors[16384];      /* the messages of status >= fmi2Error, each ending in '\n' */
extern size_t errors_len;       /* strlen(errors) */
extern int n_errors;            /* the messages of status >= fmi2Error (stored or not) */

/* The modes; each returns the exit status (check: var_args are the n_var_args ROLE=VR or
 * ROLE=NAME=VR; matrix: vr_args the n_vr_args NAME=VR that replace the table's). */
int run(const char *plan_path, const char *out_path);                           /* fmu_driver.c */
int check(const char *guid, fmi2ValueReference out_a, fmi2ValueReference out_b, /* fmu_checks.c */
          int n_var_args, char **var_args);
int matrix(const char *guid, const char *table_path, int n_vr_args,             /* fmu_matrix.c */
           char **vr_args);

#endif
