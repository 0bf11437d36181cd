/* StopAt: a small FMI 2.0 Co-Simulation FMU in C that ends its own run, for the masters' tests
 * (`fmu simulate`, `cosim`).
 *
 * Its time advances with each step. A step that would pass the parameter `stop_time` ends at
 * `stop_time` and returns fmi2Discard, with fmi2GetBooleanStatus(fmi2Terminated) = true and
 * fmi2GetRealStatus(fmi2LastSuccessfulTime) = stop_time: the FMU asks the master to end the
 * simulation there, as Reference-FMUs' Stair does at t = 10. A step that would pass the parameter
 * `discard_time` returns fmi2Discard without Terminated (it could not complete; the time stays).
 * After a Discard only get, status, fmi2Terminate and fmi2FreeInstance are accepted.
 *
 * Variables (value reference, name):
 *   0 stop_time     Real parameter, fixed, start 1e300
 *   1 time_reached  Real output, the FMU's time
 *   2 u             Real input, continuous
 *   3 d             Real input, discrete
 *   4 u_out         Real output = u
 *   5 d_out         Real output, discrete = d
 *   6 steps         Integer output, completed steps
 *   7 discard_time  Real parameter, fixed, start 1e300
 */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#define FMI2_DECLARE_FUNCTIONS
#include "fmi2_api.h"

#define STOP_AT_GUID "{stop-at-0001}"

typedef struct {
    fmi2CallbackFunctions callbacks;
    char name[64];
    double time, stop_time, discard_time, u, d;
    int steps;
    int failed;     /* a step returned fmi2Discard */
    int terminated; /* the FMU asks to end the simulation */
} stop_at_t;

static void say(stop_at_t *s, fmi2Status status, const char *category, const char *text, double value) {
    s->callbacks.logger(s->callbacks.componentEnvironment, s->name, status, category, text, value);
}

const char *fmi2GetTypesPlatform(void) { return "default"; }
const char *fmi2GetVersion(void) { return "2.0"; }

fmi2Component fmi2Instantiate(const char *name, fmi2Type type, const char *guid, const char *resources,
                              const fmi2CallbackFunctions *callbacks, int visible, int logging_on) {
    (void)resources; (void)visible; (void)logging_on;
    if (callbacks == NULL || callbacks->allocateMemory == NULL || callbacks->logger == NULL) return NULL;
    if (type != 1 || guid == NULL || strcmp(guid, STOP_AT_GUID) != 0) return NULL;
    stop_at_t *s = callbacks->allocateMemory(1, sizeof *s);
    if (s == NULL) return NULL;
    s->callbacks = *callbacks;
    snprintf(s->name, sizeof s->name, "%s", name);
    s->stop_time = 1e300;
    s->discard_time = 1e300;
    return s;
}

void fmi2FreeInstance(fmi2Component c) {
    stop_at_t *s = c;
    if (s != NULL) s->callbacks.freeMemory(s);
}

fmi2Status fmi2SetDebugLogging(fmi2Component c, int on, size_t n, const char *const categories[]) {
    (void)c; (void)on; (void)n; (void)categories;
    return fmi2OK;
}
fmi2Status fmi2SetupExperiment(fmi2Component c, int tolerance_defined, double tolerance, double start,
                               int stop_defined, double stop) {
    (void)tolerance_defined; (void)tolerance; (void)stop_defined; (void)stop;
    ((stop_at_t *)c)->time = start;
    return fmi2OK;
}
fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) {
    stop_at_t *s = c;
    s->time = s->u = s->d = 0;
    s->steps = s->failed = s->terminated = 0;
    s->stop_time = s->discard_time = 1e300;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, double value[]) {
    stop_at_t *s = c;
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: value[i] = s->stop_time; break;
        case 1: value[i] = s->time; break;
        case 2: case 4: value[i] = s->u; break;
        case 3: case 5: value[i] = s->d; break;
        case 7: value[i] = s->discard_time; break;
        default: return fmi2Error;
        }
    }
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const double value[]) {
    stop_at_t *s = c;
    if (s->failed) {
        say(s, fmi2Error, "logStatusError", "fmi2SetReal after a step returned fmi2Discard (t = %g)", s->time);
        return fmi2Error;
    }
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: s->stop_time = value[i]; break;
        case 2: s->u = value[i]; break;
        case 3: s->d = value[i]; break;
        case 7: s->discard_time = value[i]; break;
        default: return fmi2Error;
        }
    }
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, int value[]) {
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 6) return fmi2Error;
        value[i] = ((stop_at_t *)c)->steps;
    }
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int value[]) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, int value[]) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const int value[]) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *value[]) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const char *const value[]) {
    (void)c; (void)vr; (void)value;
    return n == 0 ? fmi2OK : fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], const fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], fmi2Real value[]) {
    (void)c; (void)vr; (void)n; (void)order; (void)value;
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, double t, double h, int no_set_prior) {
    (void)no_set_prior;
    stop_at_t *s = c;
    if (s->failed) {
        say(s, fmi2Error, "logStatusError", "fmi2DoStep after a step returned fmi2Discard (t = %g)", s->time);
        return fmi2Error;
    }
    if (t + h > s->discard_time) {
        s->failed = 1;
        say(s, fmi2Discard, "logStatusDiscard", "cannot step past discard_time = %g", s->discard_time);
        return fmi2Discard;
    }
    if (t + h > s->stop_time) {
        s->time = s->stop_time;
        s->failed = 1;
        s->terminated = 1;
        say(s, fmi2Discard, "logStatusDiscard", "stop_time = %g reached: the simulation ends", s->stop_time);
        return fmi2Discard;
    }
    s->time = t + h;
    s->steps++;
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind kind, fmi2Status *value) {
    (void)c; (void)kind; (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind kind, double *value) {
    if (kind != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = ((stop_at_t *)c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind kind, int *value) {
    (void)c; (void)kind; (void)value;
    return fmi2Discard;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind kind, int *value) {
    if (kind != fmi2Terminated) return fmi2Discard;
    *value = ((stop_at_t *)c)->terminated;
    return fmi2OK;
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind kind, fmi2String *value) {
    (void)c; (void)kind; (void)value;
    return fmi2Discard;
}
