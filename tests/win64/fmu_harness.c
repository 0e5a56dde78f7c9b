/* A minimal FMI 2.0 co-simulation host, the same source for linux64 (gcc, dlopen) and win64
 * (mingw-w64, LoadLibrary; run under wine). It loads one FMU binary and runs the commands of a
 * script read from stdin, printing every requested output with 17 significant digits, so the
 * outputs of the two platforms' binaries can be compared (python_tests/test_win64.py).
 *
 *   fmu_harness BINARY < script
 *
 * Script lines (the test writes them from the FMU's modelDescription.xml):
 *   instantiate GUID RESOURCE_URI    fmi2Instantiate (co-simulation, not visible, logging off)
 *   real VR VALUE                    fmi2SetReal of one variable
 *   bool VR 0|1                      fmi2SetBoolean of one variable
 *   init START                       fmi2SetupExperiment + Enter/ExitInitializationMode
 *   step T H                         fmi2DoStep(T, H); any status but fmi2OK stops the run
 *   print VR...                      fmi2GetReal, one line of values
 *   printb VR...                     fmi2GetBoolean, one line of 0/1
 *   end                              fmi2Terminate + fmi2FreeInstance
 * Exit status: 0 when every call returned fmi2OK, 1 on a failed call, 2 on a bad script. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE lib_t;
static lib_t lib_open(const char *p) { return LoadLibraryA(p); }
static void *lib_sym(lib_t l, const char *n) { return (void *)GetProcAddress(l, n); }
#else
#include <dlfcn.h>
typedef void *lib_t;
static lib_t lib_open(const char *p) { return dlopen(p, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(lib_t l, const char *n) { return dlsym(l, n); }
#endif

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending */
typedef struct {
    void (*logger)(void *, const char *, fmi2Status, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef fmi2Component (*instantiate_t)(const char *, int, const char *, const char *,
                                       const fmi2CallbackFunctions *, int, int);
typedef fmi2Status (*setup_t)(fmi2Component, int, double, double, int, double);
typedef fmi2Status (*comp_t)(fmi2Component);
typedef void (*free_t)(fmi2Component);
typedef fmi2Status (*set_real_t)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
typedef fmi2Status (*get_real_t)(fmi2Component, const fmi2ValueReference *, size_t, double *);
typedef fmi2Status (*set_bool_t)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
typedef fmi2Status (*get_bool_t)(fmi2Component, const fmi2ValueReference *, size_t, int *);
typedef fmi2Status (*do_step_t)(fmi2Component, double, double, int);

static void logger(void *env, const char *name, fmi2Status status, const char *category,
                   const char *message, ...) {
    (void)env;
    fprintf(stderr, "[%s] status %d %s: %s\n", name ? name : "", status, category ? category : "",
            message ? message : "");
}

static void *need(lib_t l, const char *n) {
    void *f = lib_sym(l, n);
    if (!f) {
        fprintf(stderr, "harness: %s not exported\n", n);
        exit(1);
    }
    return f;
}

static void check(fmi2Status s, const char *what) {
    if (s != 0) {
        fprintf(stderr, "harness: %s returned status %d\n", what, s);
        exit(1);
    }
}

#define MAX_PRINT 64

/* The value references after a print command, at most MAX_PRINT. */
static size_t read_vrs(const char *p, fmi2ValueReference *vrs) {
    size_t n = 0;
    char *end;
    for (;;) {
        unsigned long v = strtoul(p, &end, 10);
        if (end == p || n == MAX_PRINT) break;
        vrs[n++] = (fmi2ValueReference)v;
        p = end;
    }
    return n;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s BINARY < script\n", argv[0]);
        return 2;
    }
    lib_t l = lib_open(argv[1]);
    if (!l) {
        fprintf(stderr, "harness: cannot load %s\n", argv[1]);
        return 1;
    }
    instantiate_t instantiate = (instantiate_t)need(l, "fmi2Instantiate");
    setup_t setup = (setup_t)need(l, "fmi2SetupExperiment");
    comp_t enter_init = (comp_t)need(l, "fmi2EnterInitializationMode");
    comp_t exit_init = (comp_t)need(l, "fmi2ExitInitializationMode");
    comp_t terminate = (comp_t)need(l, "fmi2Terminate");
    free_t free_instance = (free_t)need(l, "fmi2FreeInstance");
    set_real_t set_real = (set_real_t)need(l, "fmi2SetReal");
    get_real_t get_real = (get_real_t)need(l, "fmi2GetReal");
    set_bool_t set_bool = (set_bool_t)need(l, "fmi2SetBoolean");
    get_bool_t get_bool = (get_bool_t)need(l, "fmi2GetBoolean");
    do_step_t do_step = (do_step_t)need(l, "fmi2DoStep");

    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = NULL;
    char line[4096];
    while (fgets(line, sizeof line, stdin)) {
        char cmd[32];
        if (sscanf(line, "%31s", cmd) != 1 || cmd[0] == '#') continue;
        if (strcmp(cmd, "instantiate") == 0) {
            char guid[128], uri[2048];
            if (sscanf(line, "%*s %127s %2047s", guid, uri) != 2) return 2;
            c = instantiate("harness", 1 /* fmi2CoSimulation */, guid, uri, &cb, 0, 0);
            if (!c) {
                fprintf(stderr, "harness: fmi2Instantiate returned NULL\n");
                return 1;
            }
            continue;
        }
        if (!c) return 2;
        if (strcmp(cmd, "real") == 0) {
            fmi2ValueReference vr;
            double v;
            if (sscanf(line, "%*s %u %lf", &vr, &v) != 2) return 2;
            check(set_real(c, &vr, 1, &v), "fmi2SetReal");
        } else if (strcmp(cmd, "bool") == 0) {
            fmi2ValueReference vr;
            int v;
            if (sscanf(line, "%*s %u %d", &vr, &v) != 2) return 2;
            check(set_bool(c, &vr, 1, &v), "fmi2SetBoolean");
        } else if (strcmp(cmd, "init") == 0) {
            double t0;
            if (sscanf(line, "%*s %lf", &t0) != 1) return 2;
            check(setup(c, 0, 0.0, t0, 0, 0.0), "fmi2SetupExperiment");
            check(enter_init(c), "fmi2EnterInitializationMode");
            check(exit_init(c), "fmi2ExitInitializationMode");
        } else if (strcmp(cmd, "step") == 0) {
            double t, h;
            if (sscanf(line, "%*s %lf %lf", &t, &h) != 2) return 2;
            check(do_step(c, t, h, 1), "fmi2DoStep");
        } else if (strcmp(cmd, "print") == 0 || strcmp(cmd, "printb") == 0) {
            fmi2ValueReference vrs[MAX_PRINT];
            size_t n = read_vrs(line + strlen(cmd), vrs);
            if (cmd[5] == 'b') {
                int vals[MAX_PRINT];
                check(get_bool(c, vrs, n, vals), "fmi2GetBoolean");
                for (size_t i = 0; i < n; i++) printf(i ? " %d" : "%d", vals[i] ? 1 : 0);
            } else {
                double vals[MAX_PRINT];
                check(get_real(c, vrs, n, vals), "fmi2GetReal");
                for (size_t i = 0; i < n; i++) printf(i ? " %.17g" : "%.17g", vals[i]);
            }
            printf("\n");
        } else if (strcmp(cmd, "end") == 0) {
            check(terminate(c), "fmi2Terminate");
            free_instance(c);
            c = NULL;
        } else {
            fprintf(stderr, "harness: unknown command %s\n", cmd);
            return 2;
        }
    }
    return 0;
}
