/* Probe: a tiny FMI 2.0 Co-Simulation FMU in C for the importer's tests.
 *
 * It integrates x' = u and answers each step according to the input u, so that a test can
 * make it return every status and log printf-style messages with arguments:
 *   u <  0     fmi2Error, logging "u = %g is negative"
 *   u == 7     fmi2Discard, logging one message of 5000 characters
 *   u == 13    the status code 42, which no fmi2Status has
 *   u >  100   fmi2Warning, logging "u = %g is large"
 *   u == 666   fmi2Fatal
 *   otherwise  fmi2OK
 * Variables: 0 x (Real output), 1 u (Real input), 2 n (Integer parameter),
 * 3 flag (Boolean parameter), 4 label (String parameter).
 * probe_live_instances() counts instances not yet freed.
 *
 * Compile-time switches: -DPROBE_OMIT_DO_STEP leaves out fmi2DoStep,
 * -DPROBE_TYPES_PLATFORM=\"...\" changes what fmi2GetTypesPlatform returns. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

/* The project's FMI 2.0 declarations (fmi2-sys/include): every function below is checked
 * against its declaration there. */
#define FMI2_DECLARE_FUNCTIONS
#include "fmi2_api.h"

#define PROBE_GUID "{probe-0001}"
#ifndef PROBE_TYPES_PLATFORM
#define PROBE_TYPES_PLATFORM "default"
#endif

typedef struct {
    fmi2CallbackFunctions callbacks;
    char name[64];
    double time, x, u;
    int n, flag;
    char label[64];
} probe_t;

static int live_instances = 0;

int probe_live_instances(void) { return live_instances; }

const char *fmi2GetTypesPlatform(void) { return PROBE_TYPES_PLATFORM; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(const char *name, fmi2Type type, const char *guid, const char *resources,
                            const fmi2CallbackFunctions *callbacks, int visible, int logging_on) {
    (void)visible;
    (void)logging_on;
    if (callbacks == NULL || callbacks->allocateMemory == NULL || callbacks->logger == NULL) return NULL;
    if (type != 1 || guid == NULL || strcmp(guid, PROBE_GUID) != 0) {
        callbacks->logger(callbacks->componentEnvironment, name, 3, "logStatusError",
                          "wrong GUID %s (type %d), this is Probe %s", guid ? guid : "NULL", type,
                          PROBE_GUID);
        return NULL;
    }
    if (resources == NULL || strncmp(resources, "file:///", 8) != 0) {
        callbacks->logger(callbacks->componentEnvironment, name, 3, "logStatusError", "resource location %s is not a file URI",
                          resources ? resources : "NULL");
        return NULL;
    }
    probe_t *p = callbacks->allocateMemory(1, sizeof *p);
    if (p == NULL) return NULL;
    p->callbacks = *callbacks;
    snprintf(p->name, sizeof p->name, "%s", name);
    snprintf(p->label, sizeof p->label, "start");
    live_instances++;
    callbacks->logger(callbacks->componentEnvironment, name, 0, "logAll", "instantiated %s, %d of %d", name, live_instances, 1000000);
    return p;
}

void fmi2FreeInstance(fmi2Component c) {
    probe_t *p = c;
    if (p == NULL) return;
    live_instances--;
    p->callbacks.freeMemory(p);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, int on, size_t n, const char *const categories[]) {
    (void)c; (void)on; (void)n; (void)categories;
    return 0;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, int tolerance_defined, double tolerance, double start,
                             int stop_defined, double stop) {
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    ((probe_t *)c)->time = start;
    return 0;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return 0; }
fmi2Status fmi2Terminate(fmi2Component c) {
    probe_t *p = c;
    p->callbacks.logger(p->callbacks.componentEnvironment, p->name, 0, "logAll", "terminated at t = %g", p->time);
    return 0;
}
fmi2Status fmi2Reset(fmi2Component c) {
    probe_t *p = c;
    p->time = p->x = p->u = 0;
    return 0;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double value[]) {
    probe_t *p = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) value[i] = p->x;
        else if (vr[i] == 1) value[i] = p->u;
        else {
            p->callbacks.logger(p->callbacks.componentEnvironment, p->name, 3, "logStatusError", "no Real with value reference %u", vr[i]);
            return 3;
        }
    }
    return 0;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double value[]) {
    probe_t *p = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 1) p->u = value[i];
        else if (vr[i] == 0) p->x = value[i];
        else return 3;
    }
    return 0;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 2) return 3;
        value[i] = ((probe_t *)c)->n;
    }
    return 0;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 2) return 3;
        ((probe_t *)c)->n = value[i];
    }
    return 0;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 3) return 3;
        value[i] = ((probe_t *)c)->flag;
    }
    return 0;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 3) return 3;
        ((probe_t *)c)->flag = value[i];
    }
    return 0;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 4) return 3;
        value[i] = ((probe_t *)c)->label;
    }
    return 0;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *const value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 4) return 3;
        snprintf(((probe_t *)c)->label, sizeof ((probe_t *)c)->label, "%s", value[i]);
    }
    return 0;
}

/* The probe declares no input interpolation and no output derivatives: both refuse. */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], const fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return 3;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return 3;
}

#ifndef PROBE_OMIT_DO_STEP
fmi2Status fmi2DoStep(fmi2Component c, double t, double h, int no_set_prior) {
    (void)no_set_prior;
    probe_t *p = c;
    void *env = p->callbacks.componentEnvironment;
    if (p->u < 0) {
        p->callbacks.logger(env, p->name, 3, "logStatusError", "u = %g is negative (step at t = %g)", p->u, t);
        return 3;
    }
    if (p->u == 7) {
        char long_text[5001];
        memset(long_text, 'z', 5000);
        long_text[5000] = '\0';
        p->callbacks.logger(env, p->name, 2, "logStatusDiscard", "%s|%d", long_text, 5000);
        return 2;
    }
    if (p->u == 13) return 42;
    if (p->u == 666) return 4;
    p->x += p->u * h;
    p->time = t + h;
    if (p->u > 100) {
        p->callbacks.logger(env, p->name, 1, "logStatusWarning", "u = %g is large", p->u);
        return 1;
    }
    return 0;
}
#endif

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, double *value) {
    if (kind != 2) return 2;
    *value = ((probe_t *)c)->time;
    return 0;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, int *value) {
    (void)c;
    if (kind != 3) return 2;
    *value = 0;
    return 0;
}
