/* fmi2_abi.h: the FMI 2.0 C interface of the VehicleBridge FMU (the content of the
 * standard's fmi2TypesPlatform.h, fmi2FunctionTypes.h and fmi2Functions.h, with the
 * standard's names).
 *
 * GENERATED from the crate's declarations (src/fmi2/types.rs, src/fmi2/exports.rs) by
 * `cargo run --bin gen_c_header -- tests/c/fmi2_abi.h`: do not edit.
 * tests/fmi2_c_header.rs fails when this file is stale. */
#ifndef FMI2_ABI_H
#define FMI2_ABI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define fmi2TypesPlatform "default"
#define fmi2Version "2.0"

/* The instance pointer returned by `fmi2Instantiate`. */
typedef void* fmi2Component;

/* The importer's pointer passed back to the callbacks. */
typedef void* fmi2ComponentEnvironment;

/* A pointer to an FMU-state snapshot. */
typedef void* fmi2FMUstate;

/* A value reference (`unsigned int`). */
typedef unsigned int fmi2ValueReference;

/* A Real value (`double`). */
typedef double fmi2Real;

/* An Integer value (`int`). */
typedef int fmi2Integer;

/* A Boolean value (`int`: `fmi2True` or `fmi2False`). */
typedef int fmi2Boolean;

/* One character of a string (`char`). */
typedef char fmi2Char;

/* A NUL-terminated string (`const char*`). */
typedef const fmi2Char* fmi2String;

/* One byte of a serialized FMU state (`char`). */
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

/* The status every call returns. */
typedef enum {
    fmi2OK = 0,
    fmi2Warning = 1,
    fmi2Discard = 2,
    fmi2Error = 3,
    fmi2Fatal = 4,
    fmi2Pending = 5
} fmi2Status;

/* The interface type asked for at instantiation (passed as `int`: an out-of-range
 * value is an error, not undefined behaviour).
 */
typedef enum {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1
} fmi2Type;

/* The status asked for by the `fmi2Get*Status` functions (passed as `int`). */
typedef enum {
    fmi2DoStepStatus = 0,
    fmi2PendingStatus = 1,
    fmi2LastSuccessfulTime = 2,
    fmi2Terminated = 3
} fmi2StatusKind;

/* The logger, `void (*)(fmi2ComponentEnvironment, fmi2String instanceName, fmi2Status,
 * fmi2String category, fmi2String message, ...)`: a C-variadic function whose message is
 * a printf format, so this FMU always passes `"%s"` and the text.
 */
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/* Memory allocation, `calloc`-like (never called by this FMU). */
typedef void* (*fmi2CallbackAllocateMemory)(size_t, size_t);

/* Memory release (never called by this FMU). */
typedef void (*fmi2CallbackFreeMemory)(void*);

/* Completion of an asynchronous step (never called: no asynchronous steps). */
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

/* The importer's callbacks, given to `fmi2Instantiate` (copied by the FMU). This FMU
 * never uses the memory functions (`canNotUseMemoryManagementFunctions = true`) nor
 * `stepFinished` (no asynchronous steps).
 */
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* `fmi2GetTypesPlatform`: `"default"`. */
typedef fmi2String fmi2GetTypesPlatformTYPE(void);
fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;

/* `fmi2GetVersion`: `"2.0"`. */
typedef fmi2String fmi2GetVersionTYPE(void);
fmi2GetVersionTYPE fmi2GetVersion;

/* `fmi2SetDebugLogging`: the categories of the modelDescription's `LogCategories`. */
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String* categories);
fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;

/* `fmi2Instantiate`: NULL for a wrong GUID, an empty name or fmuType ModelExchange
 * (`visible` is ignored: there is no user interface).
 */
typedef fmi2Component fmi2InstantiateTYPE(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID, fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions, fmi2Boolean visible, fmi2Boolean loggingOn);
fmi2InstantiateTYPE fmi2Instantiate;

/* `fmi2FreeInstance`: also frees the FMU states the importer did not free. */
typedef void fmi2FreeInstanceTYPE(fmi2Component c);
fmi2FreeInstanceTYPE fmi2FreeInstance;

/* `fmi2SetupExperiment` (the tolerance is not used). */
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime);
fmi2SetupExperimentTYPE fmi2SetupExperiment;

/* `fmi2EnterInitializationMode`. */
typedef fmi2Status fmi2EnterInitializationModeTYPE(fmi2Component c);
fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;

/* `fmi2ExitInitializationMode`: builds the simulation and validates the parameters. */
typedef fmi2Status fmi2ExitInitializationModeTYPE(fmi2Component c);
fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;

/* `fmi2Terminate`. */
typedef fmi2Status fmi2TerminateTYPE(fmi2Component c);
fmi2TerminateTYPE fmi2Terminate;

/* `fmi2Reset`: back to `instantiated` with the start values. */
typedef fmi2Status fmi2ResetTYPE(fmi2Component c);
fmi2ResetTYPE fmi2Reset;

/* `fmi2GetReal`: parameters, the input and the outputs. */
typedef fmi2Status fmi2GetRealTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, fmi2Real* value);
fmi2GetRealTYPE fmi2GetReal;

/* `fmi2GetInteger`. */
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, fmi2Integer* value);
fmi2GetIntegerTYPE fmi2GetInteger;

/* `fmi2GetBoolean`. */
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, fmi2Boolean* value);
fmi2GetBooleanTYPE fmi2GetBoolean;

/* `fmi2GetString`: the strings stay valid until the next `fmi2GetString` on the instance. */
typedef fmi2Status fmi2GetStringTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, fmi2String* value);
fmi2GetStringTYPE fmi2GetString;

/* `fmi2SetReal`: parameters before initialization ends, the input `a0` until terminated. */
typedef fmi2Status fmi2SetRealTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2Real* value);
fmi2SetRealTYPE fmi2SetReal;

/* `fmi2SetInteger`. */
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2Integer* value);
fmi2SetIntegerTYPE fmi2SetInteger;

/* `fmi2SetBoolean`: any non-zero value is true. */
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2Boolean* value);
fmi2SetBooleanTYPE fmi2SetBoolean;

/* `fmi2SetString` (the strings are copied). */
typedef fmi2Status fmi2SetStringTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2String* value);
fmi2SetStringTYPE fmi2SetString;

/* `fmi2GetFMUstate`: a new state if `*FMUstate` is NULL, else the given one overwritten. */
typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component c, fmi2FMUstate* FMUstate);
fmi2GetFMUstateTYPE fmi2GetFMUstate;

/* `fmi2SetFMUstate`: continues from the state (its phase included). */
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component c, fmi2FMUstate FMUstate);
fmi2SetFMUstateTYPE fmi2SetFMUstate;

/* `fmi2FreeFMUstate`: sets `*FMUstate` to NULL. */
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component c, fmi2FMUstate* FMUstate);
fmi2FreeFMUstateTYPE fmi2FreeFMUstate;

/* `fmi2SerializedFMUstateSize`. */
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component c, fmi2FMUstate FMUstate, size_t* size);
fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;

/* `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`. */
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte* serializedState, size_t size);
fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;

/* `fmi2DeSerializeFMUstate`: bytes from another build (GUID) or altered are refused. */
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component c, const fmi2Byte* serializedState, size_t size, fmi2FMUstate* FMUstate);
fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;

/* `fmi2GetDirectionalDerivative`: fmi2Error (providesDirectionalDerivative = false). */
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(fmi2Component c, const fmi2ValueReference* vUnknown_ref, size_t nUnknown, const fmi2ValueReference* vKnown_ref, size_t nKnown, const fmi2Real* dvKnown, fmi2Real* dvUnknown);
fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;

/* `fmi2SetRealInputDerivatives`: order 1 of `a0`, for the next step. */
typedef fmi2Status fmi2SetRealInputDerivativesTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2Integer* order, const fmi2Real* value);
fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;

/* `fmi2GetRealOutputDerivatives`: orders 1 and 2 of the displacement outputs. */
typedef fmi2Status fmi2GetRealOutputDerivativesTYPE(fmi2Component c, const fmi2ValueReference* vr, size_t nvr, const fmi2Integer* order, fmi2Real* value);
fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;

/* `fmi2DoStep` (synchronous: never returns `fmi2Pending`). */
typedef fmi2Status fmi2DoStepTYPE(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint);
fmi2DoStepTYPE fmi2DoStep;

/* `fmi2CancelStep`: fmi2Error (no asynchronous steps). */
typedef fmi2Status fmi2CancelStepTYPE(fmi2Component c);
fmi2CancelStepTYPE fmi2CancelStep;

/* `fmi2GetStatus`: fmi2Error (no asynchronous steps, so no fmi2DoStepStatus). */
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component c, fmi2StatusKind s, fmi2Status* value);
fmi2GetStatusTYPE fmi2GetStatus;

/* `fmi2GetRealStatus`: fmi2LastSuccessfulTime. */
typedef fmi2Status fmi2GetRealStatusTYPE(fmi2Component c, fmi2StatusKind s, fmi2Real* value);
fmi2GetRealStatusTYPE fmi2GetRealStatus;

/* `fmi2GetIntegerStatus`: no Integer status kinds (fmi2Error). */
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component c, fmi2StatusKind s, fmi2Integer* value);
fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;

/* `fmi2GetBooleanStatus`: fmi2Terminated = false (the slave never asks to stop). */
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component c, fmi2StatusKind s, fmi2Boolean* value);
fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;

/* `fmi2GetStringStatus`: no pending step, so no fmi2PendingStatus (fmi2Error). */
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component c, fmi2StatusKind s, fmi2String* value);
fmi2GetStringStatusTYPE fmi2GetStringStatus;

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* FMI2_ABI_H */
