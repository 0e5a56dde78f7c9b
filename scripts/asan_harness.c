/* C host for the AddressSanitizer build of the cdylib (scripts/robust.sh asan, issue 13):
 * dlopen the library, then drive SealDrag through a sliding stroke (extension, retraction),
 * FMU-state get/set/serialize/deserialize, a discarded step and its retry, misuse (NULL
 * arrays, calls out of sequence, a corrupt blob, a double free of a state), and
 * BrakeHydraulics through a pedal ramp. Every status is checked; any ASan report fails the
 * run (halt_on_error).
 *
 *   harness <libsealdrag.so> <SealDrag GUID> <BrakeHydraulics GUID>
 */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *comp;
typedef int st;
typedef void (*logger_t)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
  logger_t logger;
  void *alloc, *free, *step_finished, *env;
} callbacks;

static void logger(void *env, const char *name, int status, const char *cat, const char *msg, ...) {
  (void)env;
  (void)cat;
  if (status >= 2) fprintf(stderr, "  [%s %d] %.200s\n", name, status, msg);
}

static void *lib;
static void *sym(const char *n) {
  void *p = dlsym(lib, n);
  if (!p) {
    fprintf(stderr, "missing %s\n", n);
    exit(2);
  }
  return p;
}

#define FN(ret, name, ...) typedef ret (*name##_t)(__VA_ARGS__); static name##_t name;
FN(comp, fmi2Instantiate, const char *, int, const char *, const char *, const callbacks *, int, int)
FN(void, fmi2FreeInstance, comp)
FN(st, fmi2SetupExperiment, comp, int, double, double, int, double)
FN(st, fmi2EnterInitializationMode, comp)
FN(st, fmi2ExitInitializationMode, comp)
FN(st, fmi2Terminate, comp)
FN(st, fmi2SetReal, comp, const unsigned *, size_t, const double *)
FN(st, fmi2GetReal, comp, const unsigned *, size_t, double *)
FN(st, fmi2SetInteger, comp, const unsigned *, size_t, const int *)
FN(st, fmi2DoStep, comp, double, double, int)
FN(st, fmi2GetFMUstate, comp, void **)
FN(st, fmi2SetFMUstate, comp, void *)
FN(st, fmi2FreeFMUstate, comp, void **)
FN(st, fmi2SerializedFMUstateSize, comp, void *, size_t *)
FN(st, fmi2SerializeFMUstate, comp, void *, char *, size_t)
FN(st, fmi2DeSerializeFMUstate, comp, const char *, size_t, void **)
FN(st, fmi2GetBooleanStatus, comp, int, int *)
FN(st, fmi2GetRealStatus, comp, int, double *)

static int calls, steps, failures;
#define EXPECT(call, want)                                                          \
  do {                                                                              \
    st s_ = (call);                                                                 \
    calls++;                                                                        \
    if (s_ != (want)) {                                                             \
      fprintf(stderr, "line %d: %s = %d, want %d\n", __LINE__, #call, s_, (want)); \
      failures++;                                                                   \
    }                                                                               \
  } while (0)

static void set(comp c, unsigned vr, double x) { EXPECT(fmi2SetReal(c, &vr, 1, &x), 0); }
static void set_int(comp c, unsigned vr, int x) { EXPECT(fmi2SetInteger(c, &vr, 1, &x), 0); }

static void seal(const char *guid) {
  callbacks cb = {logger, NULL, NULL, NULL, NULL};
  comp c = fmi2Instantiate("seal", 1, guid, "file:///nonexistent", &cb, 0, 0);
  if (!c) {
    fprintf(stderr, "SealDrag: fmi2Instantiate returned NULL\n");
    exit(1);
  }
  /* vr 0 piston_velocity, 1 seal_pressure, 4 retraction, 133/134 grid (Integer) */
  set_int(c, 133, 8);
  set_int(c, 134, 4);
  EXPECT(fmi2SetupExperiment(c, 0, 0, 0.0, 0, 0), 0);
  EXPECT(fmi2EnterInitializationMode(c), 0);
  EXPECT(fmi2ExitInitializationMode(c), 0);
  set(c, 1, 2e6);
  double t = 0, h = 1e-3;
  for (int k = 0; k < 30; k++) {
    set(c, 0, k < 15 ? 4e-3 : -3e-3);
    st s = fmi2DoStep(c, t, h, 1);
    calls++;
    if (s > 1) {
      fprintf(stderr, "seal step %d: status %d\n", k, s);
      failures++;
    }
    t += h;
    steps++;
  }
  void *saved = NULL, *copy = NULL;
  EXPECT(fmi2GetFMUstate(c, &saved), 0);
  size_t n = 0;
  EXPECT(fmi2SerializedFMUstateSize(c, saved, &n), 0);
  char *buf = malloc(n);
  EXPECT(fmi2SerializeFMUstate(c, saved, buf, n), 0);
  EXPECT(fmi2SerializeFMUstate(c, saved, buf, n - 1), 3);      /* wrong size */
  EXPECT(fmi2DeSerializeFMUstate(c, buf, n, &copy), 0);
  buf[n / 2] ^= 0x10;
  void *bad = NULL;
  EXPECT(fmi2DeSerializeFMUstate(c, buf, n, &bad), 3);         /* corrupt blob */
  EXPECT(fmi2DeSerializeFMUstate(c, buf, 7, &bad), 3);         /* truncated */
  EXPECT(fmi2DeSerializeFMUstate(c, NULL, n, &bad), 3);        /* NULL bytes */
  free(buf);
  /* a step too long for the stroke (20 mm/s for 4 s = 80 mm): discard, Terminated false,
     restore, retry with h/2 (40 mm: passes) */
  set(c, 0, 0.02);
  EXPECT(fmi2DoStep(c, t, 4.0, 1), 2);
  int term = 1;
  EXPECT(fmi2GetBooleanStatus(c, 3, &term), 0);
  if (term) {
    fprintf(stderr, "Terminated after a retryable discard\n");
    failures++;
  }
  double lst = -1;
  EXPECT(fmi2GetRealStatus(c, 2, &lst), 0);
  EXPECT(fmi2DoStep(c, t, 2.0, 1), 3);                          /* StepFailed: illegal */
  double hh = 4.0;
  st passed = 2;
  for (int k = 0; k < 12 && passed > 1; k++) {
    EXPECT(fmi2SetFMUstate(c, saved), 0);
    set(c, 0, 0.02);
    hh /= 2;
    passed = fmi2DoStep(c, t, hh, 1);
    calls++;
  }
  if (passed > 1) {
    fprintf(stderr, "the retry with a halved step never passed\n");
    failures++;
  }
  steps++;
  EXPECT(fmi2SetFMUstate(c, copy), 0);                          /* the deserialized copy */
  t = 0.03;
  set(c, 0, -1e-3);
  for (int k = 0; k < 5; k++) {
    EXPECT(fmi2DoStep(c, t, h, 1), 0);
    t += h;
    steps++;
  }
  /* misuse */
  EXPECT(fmi2SetReal(c, NULL, 2, NULL), 3);
  unsigned vr = 9999;
  double x = 0;
  EXPECT(fmi2GetReal(c, &vr, 1, &x), 3);
  EXPECT(fmi2DoStep(c, t + 1, h, 1), 3);
  EXPECT(fmi2DoStep(c, t, 1e300, 1), 2);                        /* v != 0: beyond the stroke */
  EXPECT(fmi2FreeFMUstate(c, &copy), 0);
  void *again = copy;
  EXPECT(fmi2FreeFMUstate(c, &again), 0);                       /* NULL after free: no-op */
  EXPECT(fmi2Terminate(c), 0);
  EXPECT(fmi2FreeFMUstate(c, &saved), 0);
  fmi2FreeInstance(c);
}

static void hydraulics(const char *guid) {
  callbacks cb = {logger, NULL, NULL, NULL, NULL};
  comp c = fmi2Instantiate("hyd", 1, guid, "file:///nonexistent", &cb, 0, 0);
  if (!c) {
    fprintf(stderr, "BrakeHydraulics: fmi2Instantiate returned NULL\n");
    exit(1);
  }
  EXPECT(fmi2SetupExperiment(c, 0, 0, 0.0, 0, 0), 0);
  EXPECT(fmi2EnterInitializationMode(c), 0);
  EXPECT(fmi2ExitInitializationMode(c), 0);
  double t = 0;
  void *s0 = NULL;
  for (int k = 0; k < 30; k++) {
    set(c, 0, 0.02 * (k < 10 ? k / 10.0 : 1.0));
    EXPECT(fmi2DoStep(c, t, 1e-3, 1), 0);
    t += 1e-3;
    steps++;
    if (k == 15) EXPECT(fmi2GetFMUstate(c, &s0), 0);
  }
  EXPECT(fmi2SetFMUstate(c, s0), 0);
  EXPECT(fmi2FreeFMUstate(c, &s0), 0);
  EXPECT(fmi2Terminate(c), 0);
  fmi2FreeInstance(c);
}

int main(int argc, char **argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s <libsealdrag.so> <SealDrag GUID> <BrakeHydraulics GUID>\n", argv[0]);
    return 2;
  }
  lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    fprintf(stderr, "dlopen: %s\n", dlerror());
    return 2;
  }
#define LOAD(name) name = (name##_t)sym(#name)
  LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment);
  LOAD(fmi2EnterInitializationMode); LOAD(fmi2ExitInitializationMode); LOAD(fmi2Terminate);
  LOAD(fmi2SetReal); LOAD(fmi2GetReal); LOAD(fmi2SetInteger); LOAD(fmi2DoStep); LOAD(fmi2GetFMUstate);
  LOAD(fmi2SetFMUstate); LOAD(fmi2FreeFMUstate); LOAD(fmi2SerializedFMUstateSize);
  LOAD(fmi2SerializeFMUstate); LOAD(fmi2DeSerializeFMUstate); LOAD(fmi2GetBooleanStatus);
  LOAD(fmi2GetRealStatus);
  for (int i = 0; i < 3; i++) {
    seal(argv[2]);
    hydraulics(argv[3]);
  }
  fmi2FreeInstance(NULL);
  /* no dlclose: a host keeps the library; its process-wide tables stay reachable */
  printf("harness: %d calls, %d steps, %d unexpected statuses\n", calls, steps, failures);
  return failures ? 1 : 0;
}
