/* The FMI 2.0 C API as one header: the platform types of the "default" types platform, the
 * enumerations, the callback table handed to fmi2Instantiate, fmi2EventInfo, and one function
 * type per FMI 2.0 function (common, Model Exchange, Co-Simulation), named fmi2<Function>TYPE.
 * A host keeps pointers to them (fmi2DoStepTYPE *doStep); an FMU written in C defines
 * FMI2_DECLARE_FUNCTIONS before including the header, so that the compiler checks each of its
 * definitions against the declaration here.
 *
 * Written for this project from the definitions of the FMI 2.0 standard: the names, the values
 * of the enumerations and the argument lists are the standard's, since the binary interface
 * depends on them; the layout, the comments and the FMI2_DECLARE_FUNCTIONS switch are ours.
 * The same declarations in Rust are the crate fmi2-sys (src/lib.rs), whose function-pointer
 * types fmi2<Function>TYPE are pointers to the function types declared here. */
#ifndef FMI2_SYS_FMI2_API_H
#define FMI2_SYS_FMI2_API_H

#include <stddef.h>

/* ----- Platform types: the "default" types platform of FMI 2.0 ----------------------------- */

/* An instance of an FMU, as returned by fmi2Instantiate. Opaque to the host. */
typedef void *fmi2Component;
/* The host's own pointer, handed back to it in every callback. Opaque to the FMU. */
typedef void *fmi2ComponentEnvironment;
/* A saved FMU state (fmi2GetFMUstate and friends). */
typedef void *fmi2FMUstate;

typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean; /* fmi2True or fmi2False */
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

/* ----- Enumerations ------------------------------------------------------------------------- */

/* The result of every call but fmi2Instantiate and the version queries. The values are fixed
 * by the standard: hosts compare them numerically and loggers receive them as ints. */
typedef enum {
    fmi2OK = 0,      /* all well */
    fmi2Warning = 1, /* something questionable, the result is usable */
    fmi2Discard = 2, /* the call could not be completed; the instance is still usable */
    fmi2Error = 3,   /* the call failed; this instance may be unusable from now on */
    fmi2Fatal = 4,   /* every instance of this FMU is unusable from now on */
    fmi2Pending = 5  /* an asynchronous fmi2DoStep is still running */
} fmi2Status;

/* Which interface fmi2Instantiate should set up. */
typedef enum {
    fmi2ModelExchange = 0,
    fmi2CoSimulation = 1
} fmi2Type;

/* What fmi2Get*Status reports. */
typedef enum {
    fmi2DoStepStatus = 0,       /* status of an asynchronous fmi2DoStep */
    fmi2PendingStatus = 1,      /* text saying what a pending step is doing */
    fmi2LastSuccessfulTime = 2, /* time reached by the last (partly) completed step */
    fmi2Terminated = 3          /* whether the FMU wants the simulation to end */
} fmi2StatusKind;

/* ----- Callbacks from the FMU to the host --------------------------------------------------- */

/* Receives the FMU's messages; `message` is a printf format whose arguments follow. */
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment environment, fmi2String instanceName,
                                   fmi2Status status, fmi2String category, fmi2String message,
                                   ...);
/* calloc-like: `count` zero-initialised objects of `size` bytes each. */
typedef void *(*fmi2CallbackAllocateMemory)(size_t count, size_t size);
typedef void (*fmi2CallbackFreeMemory)(void *object);
/* Called when an asynchronous fmi2DoStep ends (may be NULL when steps are synchronous). */
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment environment, fmi2Status status);

/* Handed to fmi2Instantiate by address; the FMU may keep the pointer, so it must outlive the
 * instance. The member order is part of the binary interface. */
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* Filled by fmi2NewDiscreteStates (Model Exchange). The member order is part of the binary
 * interface. */
typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;           /* call fmi2NewDiscreteStates again */
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;   /* read the continuous states again */
    fmi2Boolean nextEventTimeDefined;              /* nextEventTime is the next time event */
    fmi2Real nextEventTime;
} fmi2EventInfo;

/* ----- Functions common to Model Exchange and Co-Simulation --------------------------------- */

/* Inquiries: both return static strings ("default" and "2.0" for this version). */
typedef const char *fmi2GetTypesPlatformTYPE(void);
typedef const char *fmi2GetVersionTYPE(void);

/* Switches debug logging on or off, for all categories (nCategories = 0) or the listed ones. */
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component c, fmi2Boolean loggingOn,
                                            size_t nCategories, const fmi2String categories[]);

/* Creation and destruction of an instance. Instantiate returns NULL on failure. The resource
 * location is a URI (file:///...) of the FMU's unpacked resources folder, or NULL. */
typedef fmi2Component fmi2InstantiateTYPE(fmi2String instanceName, fmi2Type fmuType,
                                           fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                           const fmi2CallbackFunctions *functions,
                                           fmi2Boolean visible, fmi2Boolean loggingOn);
typedef void fmi2FreeInstanceTYPE(fmi2Component c);

/* Initialisation, termination, reset. */
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component c, fmi2Boolean toleranceDefined,
                                            fmi2Real tolerance, fmi2Real startTime,
                                            fmi2Boolean stopTimeDefined, fmi2Real stopTime);
typedef fmi2Status fmi2EnterInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2ExitInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2TerminateTYPE(fmi2Component c);
typedef fmi2Status fmi2ResetTYPE(fmi2Component c);

/* Reading variables: nvr value references in, nvr values out. */
typedef fmi2Status fmi2GetRealTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    fmi2Real value[]);
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       fmi2Integer value[]);
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       fmi2Boolean value[]);
typedef fmi2Status fmi2GetStringTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      fmi2String value[]);

/* Writing variables. */
typedef fmi2Status fmi2SetRealTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                    const fmi2Real value[]);
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer value[]);
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Boolean value[]);
typedef fmi2Status fmi2SetStringTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2String value[]);

/* Saving and restoring the whole state of an instance, in memory or as bytes. */
typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component c, fmi2FMUstate *state);
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component c, fmi2FMUstate state);
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component c, fmi2FMUstate *state);
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component c, fmi2FMUstate state,
                                                   size_t *size);
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component c, fmi2FMUstate state,
                                              fmi2Byte bytes[], size_t size);
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component c, const fmi2Byte bytes[],
                                                size_t size, fmi2FMUstate *state);

/* Partial derivatives of the unknowns vUnknown_ref with respect to the knowns vKnown_ref,
 * multiplied by the seed vector dvKnown. */
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(fmi2Component c,
                                                     const fmi2ValueReference vUnknown_ref[],
                                                     size_t nUnknown,
                                                     const fmi2ValueReference vKnown_ref[],
                                                     size_t nKnown, const fmi2Real dvKnown[],
                                                     fmi2Real dvUnknown[]);

/* ----- Functions of Model Exchange --------------------------------------------------------- */

/* Mode changes: event mode (event iteration), continuous-time mode (integration). */
typedef fmi2Status fmi2EnterEventModeTYPE(fmi2Component c);
typedef fmi2Status fmi2NewDiscreteStatesTYPE(fmi2Component c, fmi2EventInfo *fmi2eventInfo);
typedef fmi2Status fmi2EnterContinuousTimeModeTYPE(fmi2Component c);
/* After each completed integrator step: does the FMU need an event (step event), or an end? */
typedef fmi2Status fmi2CompletedIntegratorStepTYPE(fmi2Component c,
                                                   fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode,
                                                   fmi2Boolean *terminateSimulation);

/* Time and continuous states in, derivatives and event indicators out. */
typedef fmi2Status fmi2SetTimeTYPE(fmi2Component c, fmi2Real time);
typedef fmi2Status fmi2SetContinuousStatesTYPE(fmi2Component c, const fmi2Real x[], size_t nx);
typedef fmi2Status fmi2GetDerivativesTYPE(fmi2Component c, fmi2Real derivatives[], size_t nx);
typedef fmi2Status fmi2GetEventIndicatorsTYPE(fmi2Component c, fmi2Real eventIndicators[],
                                              size_t ni);
typedef fmi2Status fmi2GetContinuousStatesTYPE(fmi2Component c, fmi2Real x[], size_t nx);
typedef fmi2Status fmi2GetNominalsOfContinuousStatesTYPE(fmi2Component c, fmi2Real x_nominal[],
                                                         size_t nx);

/* ----- Functions of Co-Simulation ----------------------------------------------------------- */

/* Time derivatives of Real inputs for the coming step (order 1, 2, ...), and of outputs. */
typedef fmi2Status fmi2SetRealInputDerivativesTYPE(fmi2Component c,
                                                    const fmi2ValueReference vr[], size_t nvr,
                                                    const fmi2Integer order[],
                                                    const fmi2Real value[]);
typedef fmi2Status fmi2GetRealOutputDerivativesTYPE(fmi2Component c,
                                                     const fmi2ValueReference vr[], size_t nvr,
                                                     const fmi2Integer order[],
                                                     fmi2Real value[]);

/* Advances the instance from currentCommunicationPoint (which must be its current time) by
 * communicationStepSize. With noSetFMUStatePriorToCurrentPoint true the host promises not to
 * roll back to a state before this point. */
typedef fmi2Status fmi2DoStepTYPE(fmi2Component c, fmi2Real currentCommunicationPoint,
                                   fmi2Real communicationStepSize,
                                   fmi2Boolean noSetFMUStatePriorToCurrentPoint);
typedef fmi2Status fmi2CancelStepTYPE(fmi2Component c);

/* Status inquiries after fmi2DoStep, one per value type. */
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component c, const fmi2StatusKind kind,
                                      fmi2Status *value);
typedef fmi2Status fmi2GetRealStatusTYPE(fmi2Component c, const fmi2StatusKind kind,
                                          fmi2Real *value);
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component c, const fmi2StatusKind kind,
                                             fmi2Integer *value);
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component c, const fmi2StatusKind kind,
                                             fmi2Boolean *value);
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component c, const fmi2StatusKind kind,
                                            fmi2String *value);

/* ----- The functions themselves, for an FMU written in C ----------------------------------- */

/* Declared only on request, so that a host may name its own pointers after the functions. An
 * FMU defines FMI2_DECLARE_FUNCTIONS and gets every definition checked against these; it may
 * leave out the functions of the kind it does not implement. */
#ifdef FMI2_DECLARE_FUNCTIONS
fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
fmi2GetVersionTYPE fmi2GetVersion;
fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
fmi2InstantiateTYPE fmi2Instantiate;
fmi2FreeInstanceTYPE fmi2FreeInstance;
fmi2SetupExperimentTYPE fmi2SetupExperiment;
fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
fmi2TerminateTYPE fmi2Terminate;
fmi2ResetTYPE fmi2Reset;
fmi2GetRealTYPE fmi2GetReal;
fmi2GetIntegerTYPE fmi2GetInteger;
fmi2GetBooleanTYPE fmi2GetBoolean;
fmi2GetStringTYPE fmi2GetString;
fmi2SetRealTYPE fmi2SetReal;
fmi2SetIntegerTYPE fmi2SetInteger;
fmi2SetBooleanTYPE fmi2SetBoolean;
fmi2SetStringTYPE fmi2SetString;
fmi2GetFMUstateTYPE fmi2GetFMUstate;
fmi2SetFMUstateTYPE fmi2SetFMUstate;
fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
fmi2EnterEventModeTYPE fmi2EnterEventMode;
fmi2NewDiscreteStatesTYPE fmi2NewDiscreteStates;
fmi2EnterContinuousTimeModeTYPE fmi2EnterContinuousTimeMode;
fmi2CompletedIntegratorStepTYPE fmi2CompletedIntegratorStep;
fmi2SetTimeTYPE fmi2SetTime;
fmi2SetContinuousStatesTYPE fmi2SetContinuousStates;
fmi2GetDerivativesTYPE fmi2GetDerivatives;
fmi2GetEventIndicatorsTYPE fmi2GetEventIndicators;
fmi2GetContinuousStatesTYPE fmi2GetContinuousStates;
fmi2GetNominalsOfContinuousStatesTYPE fmi2GetNominalsOfContinuousStates;
fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
fmi2DoStepTYPE fmi2DoStep;
fmi2CancelStepTYPE fmi2CancelStep;
fmi2GetStatusTYPE fmi2GetStatus;
fmi2GetRealStatusTYPE fmi2GetRealStatus;
fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
fmi2GetStringStatusTYPE fmi2GetStringStatus;
#endif /* FMI2_DECLARE_FUNCTIONS */

#endif /* FMI2_SYS_FMI2_API_H */
