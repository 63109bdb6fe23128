/* A small Model Exchange master for valgrind memcheck (scripts/memcheck.sh), FMI 2.0 and 3.0.
 *
 *   memcheck_driver_me 2 SO GUID RESOURCE_URI N
 *   memcheck_driver_me 3 SO TOKEN RESOURCE_PATH N
 *
 * dlopen()s the plant's binary and runs N cycles of
 *   instantiate (Model Exchange), enter initialization mode, parameters (z0 = 0.2 m, rotors
 *   off, disturbances off, position noise on: sensor samples are time events), exit to event
 *   mode, the initial event iteration, continuous-time mode; explicit-Euler integration
 *   (h = 1 ms: derivatives, time, states, event indicators, completed integrator step) with
 *   event handling at a sign change of an event indicator, at the next time event and when
 *   the completed step asks for one (enter event mode, the event update until no new
 *   discrete states are needed, the states read back when they changed, continuous-time
 *   mode); 20 steps per cycle and, every 16th cycle, the whole drop to the touchdown (the
 *   update sets z = 0); get/set/serialize/deserialize/free FMU states in event mode and in
 *   continuous-time mode; misuse (wrong nx / ni, NaN states, NaN and before-start time,
 *   NULL arrays, a call the state does not allow: each Error, state Error, left by
 *   restoring a state saved before); an FMU state left for FreeInstance; terminate, reset,
 *   a second initialization; free; then every ME entry point on the freed instance (Error,
 *   no read of freed memory: valgrind counts any).
 * Exit code 0 when every status was the expected one; prints one JSON line.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { OK = 0, DISCARD = 2, ERROR = 3 };
#define NX 16
#define NZ 3
#define IZ 10
#define IVZ 11

typedef void *comp_t;
typedef void *state_t;
typedef int st_t;

static unsigned long n_log, n_err_log, failures, dead_calls, events, landings, steps;
static char last_msg[4096];
static int V; /* 2 or 3 */

/* FMI 2.0: fmi2CallbackLogger (a format string); FMI 3.0: plain text */
static void logger2(void *env, const char *name, int st, const char *cat, const char *fmt, ...) {
    (void)env; (void)name; (void)cat;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_msg, sizeof last_msg, fmt, ap);
    va_end(ap);
    n_log++;
    if (st == ERROR) n_err_log++;
}
static void logger3(void *env, int st, const char *cat, const char *msg) {
    (void)env; (void)cat;
    snprintf(last_msg, sizeof last_msg, "%s", msg);
    n_log++;
    if (st == ERROR) n_err_log++;
}

typedef struct {
    void (*logger)(void *, const char *, int, const char *, const char *, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} cb2_t;
typedef struct {
    int newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined;
    double nextEventTime;
} info2_t;

static void *lib;
static void *sym(const char *n) {
    void *p = dlsym(lib, n);
    if (!p) { fprintf(stderr, "missing symbol %s\n", n); exit(2); }
    return p;
}

/* the entry points, by their FMI 2.0 or FMI 3.0 name */
static comp_t (*inst2)(const char *, int, const char *, const char *, const cb2_t *, int, int);
static comp_t (*inst3)(const char *, const char *, const char *, bool, bool, void *,
                       void (*)(void *, int, const char *, const char *));
static void (*free_inst)(comp_t);
static st_t (*setup2)(comp_t, int, double, double, int, double);
static st_t (*enter_init2)(comp_t);
static st_t (*enter_init3)(comp_t, bool, double, double, bool, double);
static st_t (*exit_init)(comp_t), (*terminate_)(comp_t), (*reset_)(comp_t);
static st_t (*enter_event)(comp_t), (*enter_ct)(comp_t);
static st_t (*nds2)(comp_t, info2_t *);
static st_t (*uds3)(comp_t, bool *, bool *, bool *, bool *, bool *, double *);
static st_t (*completed2)(comp_t, int, int *, int *);
static st_t (*completed3)(comp_t, bool, bool *, bool *);
static st_t (*set_time)(comp_t, double);
static st_t (*set_x)(comp_t, const double *, size_t);
static st_t (*get_dx)(comp_t, double *, size_t), (*get_z)(comp_t, double *, size_t);
static st_t (*get_x)(comp_t, double *, size_t), (*get_nom)(comp_t, double *, size_t);
static st_t (*set_real)(comp_t, const unsigned *, size_t, const double *);
static st_t (*set_f64)(comp_t, const uint32_t *, size_t, const double *, size_t);
static st_t (*set_bool2)(comp_t, const unsigned *, size_t, const int *);
static st_t (*set_bool3)(comp_t, const uint32_t *, size_t, const bool *, size_t);
static st_t (*get_fmustate)(comp_t, state_t *), (*set_fmustate)(comp_t, state_t);
static st_t (*free_fmustate)(comp_t, state_t *);
static st_t (*ser_size)(comp_t, state_t, size_t *);
static st_t (*ser)(comp_t, state_t, unsigned char *, size_t);
static st_t (*deser)(comp_t, const unsigned char *, size_t, state_t *);
static st_t (*debug_logging)(comp_t, int, size_t, const char *const *);
static st_t (*debug_logging3)(comp_t, bool, size_t, const char *const *);
static st_t (*n_states3)(comp_t, size_t *), (*n_ind3)(comp_t, size_t *);

#define EXPECT(call, want) do { st_t s_ = (call); if (s_ != (want)) { failures++; \
    fprintf(stderr, "cycle %ld line %d: %s returned %d, expected %d (%s)\n", cycle, __LINE__, \
            #call, s_, want, last_msg); } } while (0)
/* a call that must return Error; the instance is then in state Error and restoring
 * `back` (saved before) makes it usable again */
#define MISUSE(call, back) do { EXPECT(call, ERROR); EXPECT(set_fmustate(c, back), OK); } while (0)

static st_t update(comp_t c, int *need, int *values, int *next_def, double *next_t) {
    if (V == 2) {
        info2_t e = {0, 0, 0, 0, 0, 0.0};   /* written by the FMU on success only */
        st_t s = nds2(c, &e);
        *need = e.newDiscreteStatesNeeded; *values = e.valuesOfContinuousStatesChanged;
        *next_def = e.nextEventTimeDefined; *next_t = e.nextEventTime;
        return s;
    }
    bool a = false, b = false, n = false, v = false, d = false;
    st_t s = uds3(c, &a, &b, &n, &v, &d, next_t);
    *need = a; *values = v; *next_def = d;
    return s;
}

static st_t completed(comp_t c, int *enter) {
    if (V == 2) {
        int e = 0, t = 0;
        st_t s = completed2(c, 1, &e, &t);
        *enter = e;
        return s;
    }
    bool e = false, t = false;
    st_t s = completed3(c, true, &e, &t);
    *enter = e;
    return s;
}

static comp_t instantiate(const char *name, const char *id, const char *res, cb2_t *cb) {
    if (V == 2) return inst2(name, 0 /* fmi2ModelExchange */, id, res, cb, 0, 0);
    comp_t c = inst3(name, id, res, false, true, NULL, logger3);
    if (c) { /* the status categories only (FMI 3.0: loggingOn = false would hear nothing) */
        const char *cats[] = {"logStatusWarning", "logStatusDiscard", "logStatusError"};
        debug_logging3(c, false, 0, NULL);
        debug_logging3(c, true, 3, cats);
    }
    return c;
}

static st_t enter_init(comp_t c, double start) {
    if (V == 2) {
        st_t s = setup2(c, 0, 0.0, start, 0, 0.0);
        return s != OK ? s : enter_init2(c);
    }
    return enter_init3(c, false, 0.0, start, false, 0.0);
}

static st_t set_r(comp_t c, unsigned vr, double x) {
    return V == 2 ? set_real(c, &vr, 1, &x) : set_f64(c, (const uint32_t *)&vr, 1, &x, 1);
}
static st_t set_b(comp_t c, unsigned vr, int x) {
    bool b = x;
    return V == 2 ? set_bool2(c, &vr, 1, &x) : set_bool3(c, (const uint32_t *)&vr, 1, &b, 1);
}

/* the event iteration: the update until no new discrete states are needed */
static void iterate(comp_t c, long cycle, double *x, int *next_def, double *next_t) {
    for (int k = 0; k < 50; k++) {
        int need = 0, values = 0;
        EXPECT(update(c, &need, &values, next_def, next_t), OK);
        if (values) { EXPECT(get_x(c, x, NX), OK); if (x[IZ] == 0.0) landings++; }
        if (!need) return;
    }
    failures++;
    fprintf(stderr, "cycle %ld: no convergence of the event iteration\n", cycle);
}

/* explicit Euler for `n` steps from t; returns the time reached */
static double integrate(comp_t c, long cycle, double t, int n, int *next_def, double *next_t) {
    double x[NX], dx[NX], z[NZ], zn[NZ];
    EXPECT(get_x(c, x, NX), OK);
    EXPECT(get_z(c, z, NZ), OK);
    for (int k = 0; k < n; k++) {
        double h = 1e-3;
        if (*next_def && *next_t - t < h) h = *next_t - t;
        EXPECT(get_dx(c, dx, NX), OK);
        for (int j = 0; j < NX; j++) x[j] += h * dx[j];
        t += h;
        steps++;
        EXPECT(set_time(c, t), OK);
        EXPECT(set_x(c, x, NX), OK);
        EXPECT(get_z(c, zn, NZ), OK);
        int enter = 0;
        EXPECT(completed(c, &enter), OK);
        int crossed = 0;
        for (int j = 0; j < NZ; j++) crossed |= (z[j] > 0) != (zn[j] > 0);
        if (crossed || enter || (*next_def && t >= *next_t)) {
            events++;
            EXPECT(enter_event(c), OK);
            iterate(c, cycle, x, next_def, next_t);
            EXPECT(enter_ct(c), OK);
            EXPECT(get_z(c, zn, NZ), OK);
        }
        memcpy(z, zn, sizeof z);
    }
    return t;
}

/* every ME entry point with a component that is not a live instance: Error */
static void dead(comp_t c, long cycle) {
    double a[NX] = {0};
    EXPECT(enter_event(c), ERROR);
    EXPECT(enter_ct(c), ERROR);
    int need, values, next_def; double next_t;
    EXPECT(update(c, &need, &values, &next_def, &next_t), ERROR);
    int enter;
    EXPECT(completed(c, &enter), ERROR);
    EXPECT(set_time(c, 0.0), ERROR);
    EXPECT(set_x(c, a, NX), ERROR);
    EXPECT(get_dx(c, a, NX), ERROR);
    EXPECT(get_z(c, a, NZ), ERROR);
    EXPECT(get_x(c, a, NX), ERROR);
    EXPECT(get_nom(c, a, NX), ERROR);
    dead_calls += 10;
    if (V == 3) {
        size_t n;
        EXPECT(n_states3(c, &n), ERROR);
        EXPECT(n_ind3(c, &n), ERROR);
        dead_calls += 2;
    }
    free_inst(c);
}

int main(int argc, char **argv) {
    if (argc < 6) { fprintf(stderr, "usage: %s 2|3 SO GUID|TOKEN RESOURCE N\n", argv[0]); return 2; }
    V = atoi(argv[1]);
    const char *id = argv[3], *res = argv[4];
    long n = atol(argv[5]);
    lib = dlopen(argv[2], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
#define L(var, name) *(void **)&var = sym(name)
    if (V == 2) {
        L(inst2, "fmi2Instantiate"); L(free_inst, "fmi2FreeInstance");
        L(setup2, "fmi2SetupExperiment"); L(enter_init2, "fmi2EnterInitializationMode");
        L(exit_init, "fmi2ExitInitializationMode"); L(terminate_, "fmi2Terminate");
        L(reset_, "fmi2Reset"); L(enter_event, "fmi2EnterEventMode");
        L(enter_ct, "fmi2EnterContinuousTimeMode"); L(nds2, "fmi2NewDiscreteStates");
        L(completed2, "fmi2CompletedIntegratorStep"); L(set_time, "fmi2SetTime");
        L(set_x, "fmi2SetContinuousStates"); L(get_dx, "fmi2GetDerivatives");
        L(get_z, "fmi2GetEventIndicators"); L(get_x, "fmi2GetContinuousStates");
        L(get_nom, "fmi2GetNominalsOfContinuousStates"); L(set_real, "fmi2SetReal");
        L(set_bool2, "fmi2SetBoolean"); L(get_fmustate, "fmi2GetFMUstate");
        L(set_fmustate, "fmi2SetFMUstate"); L(free_fmustate, "fmi2FreeFMUstate");
        L(ser_size, "fmi2SerializedFMUstateSize"); L(ser, "fmi2SerializeFMUstate");
        L(deser, "fmi2DeSerializeFMUstate"); L(debug_logging, "fmi2SetDebugLogging");
    } else {
        L(inst3, "fmi3InstantiateModelExchange"); L(free_inst, "fmi3FreeInstance");
        L(enter_init3, "fmi3EnterInitializationMode");
        L(exit_init, "fmi3ExitInitializationMode"); L(terminate_, "fmi3Terminate");
        L(reset_, "fmi3Reset"); L(enter_event, "fmi3EnterEventMode");
        L(enter_ct, "fmi3EnterContinuousTimeMode"); L(uds3, "fmi3UpdateDiscreteStates");
        L(completed3, "fmi3CompletedIntegratorStep"); L(set_time, "fmi3SetTime");
        L(set_x, "fmi3SetContinuousStates"); L(get_dx, "fmi3GetContinuousStateDerivatives");
        L(get_z, "fmi3GetEventIndicators"); L(get_x, "fmi3GetContinuousStates");
        L(get_nom, "fmi3GetNominalsOfContinuousStates"); L(set_f64, "fmi3SetFloat64");
        L(set_bool3, "fmi3SetBoolean"); L(get_fmustate, "fmi3GetFMUState");
        L(set_fmustate, "fmi3SetFMUState"); L(free_fmustate, "fmi3FreeFMUState");
        L(ser_size, "fmi3SerializedFMUStateSize"); L(ser, "fmi3SerializeFMUState");
        L(deser, "fmi3DeserializeFMUState"); L(debug_logging3, "fmi3SetDebugLogging");
        L(n_states3, "fmi3GetNumberOfContinuousStates");
        L(n_ind3, "fmi3GetNumberOfEventIndicators");
    }
    cb2_t cb = {logger2, NULL, NULL, NULL, NULL};
    /* value references (modelDescription/QuadrotorPlant.xml, the same in both versions) */
    const unsigned omega[4] = {0, 1, 2, 3}, z0 = 61, disturbances = 71, noise_std_pos = 79;
    double checksum = 0;

    for (long cycle = 0; cycle < n; cycle++) {
        char name[64];
        snprintf(name, sizeof name, "me%%d_%ld", cycle); /* a '%' in the instance name */
        comp_t c = instantiate(name, id, res, &cb);
        if (!c) { fprintf(stderr, "instantiate failed: %s\n", last_msg); return 3; }
        state_t s0 = NULL, s1 = NULL, s2 = NULL, keep = NULL, si = NULL;
        double x[NX], nom[NX], big[NX + 8] = {0}, t = 0.0, next_t = 0.0;
        int next_def = 0;
        EXPECT(get_fmustate(c, &si), OK);
        MISUSE(enter_event(c), si);                                  /* wrong state */
        MISUSE(get_dx(c, big, NX), si);                              /* before init */
        EXPECT(get_nom(c, nom, NX), V == 2 ? OK : ERROR);            /* 2.0: instantiated */
        if (V == 3) EXPECT(set_fmustate(c, si), OK);
        EXPECT(enter_init(c, 0.0), OK);
        EXPECT(set_r(c, z0, 0.2), OK);
        for (int k = 0; k < 4; k++) EXPECT(set_r(c, omega[k], 0.0), OK);
        EXPECT(set_b(c, disturbances, 0), OK);
        EXPECT(set_r(c, noise_std_pos, 0.01), OK);
        EXPECT(get_x(c, x, NX), OK);                                 /* in initialization */
        EXPECT(exit_init(c), OK);
        iterate(c, cycle, x, &next_def, &next_t);
        EXPECT(get_fmustate(c, &s0), OK);                            /* in event mode */
        MISUSE(set_x(c, x, NX), s0);                                 /* not in event mode */
        if (V == 3) MISUSE(enter_event(c), s0);                      /* 3.0: not from event mode */
        EXPECT(enter_ct(c), OK);
        EXPECT(get_fmustate(c, &s1), OK);                            /* continuous-time mode */
        MISUSE(set_x(c, big, NX - 1), s1);                           /* wrong nx */
        MISUSE(get_z(c, big, NZ + 1), s1);                           /* wrong ni */
        MISUSE(get_dx(c, NULL, NX), s1);                             /* NULL array */
        big[IZ] = NAN;
        MISUSE(set_x(c, big, NX), s1);                               /* NaN state */
        big[IZ] = 0.0;
        MISUSE(set_time(c, NAN), s1);                                /* NaN time */
        MISUSE(set_time(c, -1.0), s1);                               /* before the start */
        int d1 = 0, d2 = 0, d3 = 0; double d4 = 0.0;
        MISUSE(update(c, &d1, &d2, &d3, &d4), s1);                  /* not in CT mode */
        EXPECT(get_nom(c, nom, NX), OK);
        checksum += nom[0];
        t = integrate(c, cycle, t, cycle % 16 == 0 ? 260 : 20, &next_def, &next_t);
        EXPECT(get_x(c, x, NX), OK);
        checksum += x[IZ];
        /* FMU states: in place, serialized, deserialized, restored */
        EXPECT(get_fmustate(c, &s1), OK);
        size_t size = 0;
        EXPECT(ser_size(c, s1, &size), OK);
        unsigned char *buf = malloc(size);
        EXPECT(ser(c, s1, buf, size), OK);
        EXPECT(deser(c, buf, size, &s2), OK);
        EXPECT(deser(c, buf, size, &s2), OK);                        /* into the existing */
        buf[size / 2] ^= 0x5a;
        state_t bad = NULL;
        MISUSE(deser(c, buf, size, &bad), s1);                       /* corrupted */
        free(buf);
        EXPECT(set_fmustate(c, s0), OK);                             /* back to event mode */
        EXPECT(enter_ct(c), OK);
        EXPECT(set_fmustate(c, s2), OK);                             /* forward again */
        t = integrate(c, cycle, t, 5, &next_def, &next_t);
        EXPECT(free_fmustate(c, &s0), OK);
        EXPECT(free_fmustate(c, &s2), OK);
        EXPECT(get_fmustate(c, &keep), OK);                          /* left to FreeInstance */
        EXPECT(terminate_(c), OK);
        EXPECT(get_dx(c, big, NX), OK);                              /* getters in Terminated */
        EXPECT(reset_(c), OK);
        EXPECT(enter_init(c, 0.5), OK);
        EXPECT(exit_init(c), OK);
        iterate(c, cycle, x, &next_def, &next_t);
        EXPECT(enter_ct(c), OK);
        MISUSE(set_time(c, 0.25), s1);                               /* before start 0.5 */
        EXPECT(set_fmustate(c, s1), OK);
        if (cycle % 2) EXPECT(free_fmustate(c, &s1), OK);
        EXPECT(free_fmustate(c, &si), OK);
        if (cycle % 16 == 0) {
            dead((char *)c + 4, cycle);                              /* inside the handle */
            unsigned long long r = 0x9e3779b97f4a7c15ULL * (unsigned long long)(cycle + 1);
            dead((comp_t)(uintptr_t)(r | 1), cycle);                 /* random, odd */
            EXPECT(get_x(c, x, NX), OK);                             /* untouched */
        }
        free_inst(c);
        dead(c, cycle);                                              /* freed */
        if (n >= 10 && cycle % (n / 10) == 0) fprintf(stderr, "cycle %ld/%ld\n", cycle, n);
    }
    printf("{\"fmi\": %d, \"cycles\": %ld, \"failures\": %lu, \"steps\": %lu, \"events\": %lu, "
           "\"landings\": %lu, \"log_lines\": %lu, \"error_log_lines\": %lu, "
           "\"dead_component_calls\": %lu, \"checksum\": %.17g}\n",
           V, n, failures, steps, events, landings, n_log, n_err_log, dead_calls, checksum);
    dlclose(lib);
    return failures ? 1 : 0;
}
