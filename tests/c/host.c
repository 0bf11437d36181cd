/* A plain C host of an FMI 2.0 Co-Simulation FMU, as an importer written in C would drive it:
 * load the binary (dlopen() on POSIX, LoadLibrary() on Windows), resolve the functions by
 * name, instantiate with a variadic logger, run an experiment, read an output, provoke one
 * rejected call, clean up. The same source builds the Linux host and, with mingw-w64, the
 * Windows one.
 *
 * usage: host LIBRARY GUID RESOURCE_URI OMEGA_VR Y_D_VR
 *   LIBRARY       path of the FMU's shared library (binaries/linux64/<model>.so,
 *                 binaries/win64/<model>.dll)
 *   GUID          the guid of its modelDescription.xml
 *   RESOURCE_URI  file:// URI of its resources folder, or "" for none
 *   OMEGA_VR      value reference of the Real input omega (crankshaft speed, rad/s)
 *   Y_D_VR        value reference of the Real output y_d (power-unit displacement, m)
 *
 * Sets omega = 200 rad/s, runs 30 s in steps of 1 ms, prints the largest |y_d| of the last
 * 5 s as "amplitude_y_d=<value>" on stdout (17 significant digits, so that two platforms'
 * results can be compared to the last bit). Exit status 0 only if every call returned the
 * status expected of it; what went wrong goes to stderr. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2_api.h" /* fmi2-sys/include */

/* Loading a shared library: the platform's three calls behind one small interface. */
#ifdef _WIN32
#include <windows.h>
typedef HMODULE library_handle;
static library_handle library_open(const char *path) { return LoadLibraryA(path); }
static void *library_symbol(library_handle library, const char *name) {
    FARPROC address = GetProcAddress(library, name);
    void *symbol;
    memcpy(&symbol, &address, sizeof symbol); /* function pointer → object pointer, as dlsym's */
    return symbol;
}
static int library_close(library_handle library) { return FreeLibrary(library) ? 0 : -1; }
static const char *library_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
#else
#include <dlfcn.h>
typedef void *library_handle;
static library_handle library_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *library_symbol(library_handle library, const char *name) { return dlsym(library, name); }
static int library_close(library_handle library) { return dlclose(library); }
static const char *library_error(void) { return dlerror(); }
#endif

/* The functions this host calls, resolved from the library. */
struct fmu_api {
    fmi2GetTypesPlatformTYPE *GetTypesPlatform;
    fmi2GetVersionTYPE *GetVersion;
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2SetRealTYPE *SetReal;
    fmi2GetRealTYPE *GetReal;
    fmi2DoStepTYPE *DoStep;
    fmi2GetRealStatusTYPE *GetRealStatus;
};

/* What the logger saw, kept in the component environment. */
struct log_counts {
    int messages;
    int errors; /* messages logged with status fmi2Error */
};

static const char *status_name(int status) {
    static const char *const names[] = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"};
    return status >= 0 && status <= 5 ? names[status] : "?";
}

static void logger(fmi2ComponentEnvironment environment, fmi2String instance, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    struct log_counts *counts = environment;
    if (counts != NULL) {
        counts->messages++;
        if (status == fmi2Error) counts->errors++;
    }
    fprintf(stderr, "[%s] %s %s: ", instance ? instance : "(null)", status_name(status),
            category ? category : "(null)");
    va_list arguments;
    va_start(arguments, message);
    vfprintf(stderr, message ? message : "(null)", arguments);
    va_end(arguments);
    fputc('\n', stderr);
}

static int failures = 0;

/* Compares a status with the expected one; a mismatch is reported and counted. */
static int expect(const char *what, fmi2Status got, fmi2Status wanted) {
    if (got == wanted) return 1;
    fprintf(stderr, "host: %s returned fmi2%s, expected fmi2%s\n", what, status_name(got),
            status_name(wanted));
    failures++;
    return 0;
}

static int parse_vr(const char *text, fmi2ValueReference *vr) {
    char *end = NULL;
    unsigned long value = strtoul(text, &end, 10);
    if (*text == '\0' || *end != '\0' || value > 0xffffffffUL) return 0;
    *vr = (fmi2ValueReference)value;
    return 1;
}

/* Resolves one symbol; a missing one is reported and counted. */
static void *resolve(library_handle library, const char *name) {
    void *symbol = library_symbol(library, name);
    if (symbol == NULL) {
        fprintf(stderr, "host: %s not exported: %s\n", name, library_error());
        failures++;
    }
    return symbol;
}

int main(int argc, char **argv) {
    fmi2ValueReference omega_vr, y_d_vr;
    if (argc != 6 || !parse_vr(argv[4], &omega_vr) || !parse_vr(argv[5], &y_d_vr)) {
        fprintf(stderr, "usage: %s LIBRARY GUID RESOURCE_URI OMEGA_VR Y_D_VR\n", argv[0]);
        return 2;
    }
    const char *resources = argv[3][0] != '\0' ? argv[3] : NULL;

    library_handle library = library_open(argv[1]);
    if (library == NULL) {
        fprintf(stderr, "host: cannot load %s: %s\n", argv[1], library_error());
        return 1;
    }

    /* The symbol is a void *; POSIX guarantees it converts to a function pointer. */
    struct fmu_api fmu;
#define RESOLVE(field) *(void **)(&fmu.field) = resolve(library, "fmi2" #field)
    RESOLVE(GetTypesPlatform);
    RESOLVE(GetVersion);
    RESOLVE(Instantiate);
    RESOLVE(FreeInstance);
    RESOLVE(SetupExperiment);
    RESOLVE(EnterInitializationMode);
    RESOLVE(ExitInitializationMode);
    RESOLVE(Terminate);
    RESOLVE(SetReal);
    RESOLVE(GetReal);
    RESOLVE(DoStep);
    RESOLVE(GetRealStatus);
#undef RESOLVE
    if (failures > 0) {
        library_close(library);
        return 1;
    }

    if (strcmp(fmu.GetVersion(), "2.0") != 0 || strcmp(fmu.GetTypesPlatform(), "default") != 0) {
        fprintf(stderr, "host: FMI version \"%s\", types platform \"%s\"; expected \"2.0\", \"default\"\n",
                fmu.GetVersion(), fmu.GetTypesPlatform());
        library_close(library);
        return 1;
    }

    struct log_counts counts = {0, 0};
    const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, &counts};
    fmi2Component c = fmu.Instantiate("c-host", fmi2CoSimulation, argv[2], resources, &callbacks,
                                      fmi2False, fmi2False);
    if (c == NULL) {
        fprintf(stderr, "host: fmi2Instantiate returned NULL\n");
        library_close(library);
        return 1;
    }

    const double start = 0.0, stop = 30.0, h = 1e-3, window = 5.0;
    const long steps = lround((stop - start) / h);
    const long window_start = steps - lround(window / h); /* steps ending after 25 s */
    double amplitude = 0.0;
    int ran = 0;

    const fmi2Real omega = 200.0;
    if (expect("fmi2SetupExperiment", fmu.SetupExperiment(c, fmi2False, 0.0, start, fmi2True, stop), fmi2OK) &&
        expect("fmi2EnterInitializationMode", fmu.EnterInitializationMode(c), fmi2OK) &&
        expect("fmi2SetReal(omega)", fmu.SetReal(c, &omega_vr, 1, &omega), fmi2OK) &&
        expect("fmi2ExitInitializationMode", fmu.ExitInitializationMode(c), fmi2OK)) {
        ran = 1;
        for (long i = 0; i < steps; i++) {
            /* The time from the step count, so that it does not drift. */
            const double t = start + (double)i * h;
            if (!expect("fmi2DoStep", fmu.DoStep(c, t, h, fmi2True), fmi2OK)) break;
            fmi2Real y_d;
            if (!expect("fmi2GetReal(y_d)", fmu.GetReal(c, &y_d_vr, 1, &y_d), fmi2OK)) break;
            if (i >= window_start && fabs(y_d) > amplitude) amplitude = fabs(y_d);
        }
    }

    if (ran && failures == 0) {
        /* The error path: a step from a time that is not the FMU's must be rejected with
         * fmi2Error and one logged error message, and leave the instance where it was. */
        fmi2Real before, after, reached;
        expect("fmi2GetReal(y_d) before the bad step", fmu.GetReal(c, &y_d_vr, 1, &before), fmi2OK);
        const int errors_before = counts.errors;
        expect("fmi2DoStep at the wrong time", fmu.DoStep(c, stop - 10.0, h, fmi2True), fmi2Error);
        if (counts.errors != errors_before + 1) {
            fprintf(stderr, "host: the rejected fmi2DoStep logged %d error messages, expected 1\n",
                    counts.errors - errors_before);
            failures++;
        }
        expect("fmi2GetReal(y_d) after the bad step", fmu.GetReal(c, &y_d_vr, 1, &after), fmi2OK);
        if (after != before) {
            fprintf(stderr, "host: y_d changed from %.17g to %.17g by a rejected step\n", before, after);
            failures++;
        }
        if (expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)",
                   fmu.GetRealStatus(c, fmi2LastSuccessfulTime, &reached), fmi2OK) &&
            fabs(reached - stop) > 1e-9 * stop) {
            fprintf(stderr, "host: last successful time %.17g, expected %g\n", reached, stop);
            failures++;
        }
        expect("fmi2Terminate", fmu.Terminate(c), fmi2OK);
    }

    fmu.FreeInstance(c);
    if (library_close(library) != 0) {
        fprintf(stderr, "host: closing the library: %s\n", library_error());
        failures++;
    }

    printf("amplitude_y_d=%.17e\n", amplitude);
    fprintf(stderr, "host: %d messages logged, %d failures\n", counts.messages, failures);
    return failures == 0 ? 0 : 1;
}
