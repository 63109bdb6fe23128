/* A small FMI 3.0 master for valgrind memcheck (scripts/memcheck.sh --fmi3), the FMI 3.0
 * counterpart of memcheck_driver.c.
 *
 *   memcheck_driver3 SO TOKEN RESOURCE_PATH plant|controller|wind N TIME_VR [FMI2_GUID]
 *
 * dlopen()s the FMU binary (binaries/x86_64-linux/<id>.so) and runs N cycles of
 *   fmi3InstantiateCoSimulation, fmi3EnterInitializationMode, set parameters,
 *   fmi3ExitInitializationMode, 3 x (set inputs, fmi3DoStep, get outputs and time),
 *   Int32/Int64/Boolean reads, get/set/serialize/deserialize/free FMU states, misuse calls
 *   (wrong state, unknown value reference, nValues != nValueReferences, a type without
 *   variables, NaN input, setting `time`, corrupted and truncated serialized states, step size
 *   0, unsupported functions; each fmi3Error enters Terminated, state Error, left by
 *   fmi3SetFMUState of a state saved before), a refused step (state Error) and a discarded
 *   one (StepFailed, terminateSimulation; the wind, which never discards: a step with an
 *   absurd airspeed, fmi3OK), each left by fmi3SetFMUState, an FMU state left for
 *   fmi3FreeInstance to free, terminate, reset + re-initialize, free; then every entry point
 *   that takes an instance called with the freed instance (each must return fmi3Error without
 *   reading the freed memory), and every 16th cycle also with a pointer into the middle of a
 *   live handle, with random pointers, with a live FMI 2.0 instance of the same binary
 *   (FMI2_GUID given) and with an FMU state of another instance.
 * Every cycle also calls fmi3InstantiateModelExchange (an instance for the plant, freed at once;
 * NULL for the others) and fmi3InstantiateScheduledExecution (NULL).
 * Exit code 0 when every status was the expected one.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef uint32_t fmi3ValueReference;
typedef const char *fmi3String;
typedef uint8_t fmi3Byte;
typedef bool fmi3Boolean;
typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
typedef void (*logmsg_t)(void *, fmi3Status, fmi3String, fmi3String);

static unsigned long n_log, n_err_log;
static char last_msg[4096];

static void logger(void *env, fmi3Status st, fmi3String cat, fmi3String msg) {
    (void)env; (void)cat;
    snprintf(last_msg, sizeof last_msg, "%s", msg); /* FMI 3.0: plain text, not a format */
    n_log++;
    if (st == fmi3Error) n_err_log++;
}

/* the logger of the FMI 2.0 instances (fmi2CallbackLogger; the message is not formatted) */
static void logger2(void *env, fmi3String name, int st, fmi3String cat, fmi3String msg, ...) {
    (void)env; (void)name; (void)cat;
    snprintf(last_msg, sizeof last_msg, "%s", msg);
    n_log++;
    if (st == fmi3Error) n_err_log++;
}

#define FN(ret, name, args) typedef ret(*name##_t) args; static name##_t name;
#define VRA const fmi3ValueReference *, size_t
FN(fmi3Instance, fmi3InstantiateCoSimulation, (fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, fmi3Boolean, fmi3Boolean, const fmi3ValueReference *, size_t, void *, logmsg_t, void *))
FN(fmi3Instance, fmi3InstantiateModelExchange, (fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, void *, logmsg_t))
FN(fmi3Instance, fmi3InstantiateScheduledExecution, (fmi3String, fmi3String, fmi3String, fmi3Boolean, fmi3Boolean, void *, logmsg_t, void *, void *, void *))
FN(void, fmi3FreeInstance, (fmi3Instance))
FN(fmi3Status, fmi3SetDebugLogging, (fmi3Instance, fmi3Boolean, size_t, const fmi3String *))
FN(fmi3Status, fmi3EnterInitializationMode, (fmi3Instance, fmi3Boolean, double, double, fmi3Boolean, double))
FN(fmi3Status, fmi3ExitInitializationMode, (fmi3Instance))
FN(fmi3Status, fmi3EnterEventMode, (fmi3Instance))
FN(fmi3Status, fmi3Terminate, (fmi3Instance))
FN(fmi3Status, fmi3Reset, (fmi3Instance))
FN(fmi3Status, fmi3GetFloat64, (fmi3Instance, VRA, double *, size_t))
FN(fmi3Status, fmi3SetFloat64, (fmi3Instance, VRA, const double *, size_t))
FN(fmi3Status, fmi3GetInt32, (fmi3Instance, VRA, int32_t *, size_t))
FN(fmi3Status, fmi3SetInt32, (fmi3Instance, VRA, const int32_t *, size_t))
FN(fmi3Status, fmi3GetInt64, (fmi3Instance, VRA, int64_t *, size_t))
FN(fmi3Status, fmi3SetInt64, (fmi3Instance, VRA, const int64_t *, size_t))
FN(fmi3Status, fmi3GetBoolean, (fmi3Instance, VRA, fmi3Boolean *, size_t))
FN(fmi3Status, fmi3SetBoolean, (fmi3Instance, VRA, const fmi3Boolean *, size_t))
FN(fmi3Status, fmi3GetFloat32, (fmi3Instance, VRA, float *, size_t))
FN(fmi3Status, fmi3SetUInt64, (fmi3Instance, VRA, const uint64_t *, size_t))
FN(fmi3Status, fmi3GetString, (fmi3Instance, VRA, fmi3String *, size_t))
FN(fmi3Status, fmi3SetString, (fmi3Instance, VRA, const fmi3String *, size_t))
FN(fmi3Status, fmi3GetBinary, (fmi3Instance, VRA, size_t *, const fmi3Byte **, size_t))
FN(fmi3Status, fmi3GetClock, (fmi3Instance, VRA, fmi3Boolean *))
FN(fmi3Status, fmi3GetFMUState, (fmi3Instance, fmi3FMUState *))
FN(fmi3Status, fmi3SetFMUState, (fmi3Instance, fmi3FMUState))
FN(fmi3Status, fmi3FreeFMUState, (fmi3Instance, fmi3FMUState *))
FN(fmi3Status, fmi3SerializedFMUStateSize, (fmi3Instance, fmi3FMUState, size_t *))
FN(fmi3Status, fmi3SerializeFMUState, (fmi3Instance, fmi3FMUState, fmi3Byte *, size_t))
FN(fmi3Status, fmi3DeserializeFMUState, (fmi3Instance, const fmi3Byte *, size_t, fmi3FMUState *))
FN(fmi3Status, fmi3GetDirectionalDerivative, (fmi3Instance, VRA, VRA, const double *, size_t, double *, size_t))
FN(fmi3Status, fmi3UpdateDiscreteStates, (fmi3Instance, fmi3Boolean *, fmi3Boolean *, fmi3Boolean *, fmi3Boolean *, fmi3Boolean *, double *))
FN(fmi3Status, fmi3EnterStepMode, (fmi3Instance))
FN(fmi3Status, fmi3EnterConfigurationMode, (fmi3Instance))
FN(fmi3Status, fmi3GetIntervalDecimal, (fmi3Instance, VRA, double *, int *))
FN(fmi3Status, fmi3SetTime, (fmi3Instance, double))
FN(fmi3Status, fmi3GetOutputDerivatives, (fmi3Instance, VRA, const int32_t *, double *, size_t))
FN(fmi3Status, fmi3ActivateModelPartition, (fmi3Instance, fmi3ValueReference, double))
FN(fmi3Status, fmi3DoStep, (fmi3Instance, double, double, fmi3Boolean, fmi3Boolean *, fmi3Boolean *, fmi3Boolean *, double *))
/* the FMI 2.0 face of the same binary */
typedef struct {
    void *logger, *allocateMemory, *freeMemory, *stepFinished, *componentEnvironment;
} fmi2CallbackFunctions;
FN(void *, fmi2Instantiate, (fmi3String, int, fmi3String, fmi3String, const fmi2CallbackFunctions *, int, int))
FN(void, fmi2FreeInstance, (void *))
FN(int, fmi2SetupExperiment, (void *, int, double, double, int, double))
FN(int, fmi2DoStep, (void *, double, double, int))

static void *lib;
static void *sym(const char *n) {
    void *p = dlsym(lib, n);
    if (!p) { fprintf(stderr, "missing symbol %s\n", n); exit(2); }
    return p;
}
#define LOAD(name) name = (name##_t)sym(#name)

static unsigned long failures, dead_calls;

#define EXPECT(call, want) do { fmi3Status s_ = (call); if (s_ != (want)) { failures++; \
    fprintf(stderr, "cycle %ld: %s returned %d, expected %d (%s)\n", cycle, #call, s_, want, last_msg); } } while (0)
#define CHECK(cond) do { if (!(cond)) { failures++; \
    fprintf(stderr, "cycle %ld: check failed: %s\n", cycle, #cond); } } while (0)

/* A call that must return fmi3Error; the instance is then in Terminated (state Error, FMI 3.0
 * 2.3.1), and fmi3SetFMUState(c, back), a state saved before, makes it usable again. */
#define MISUSE(call, back) do { EXPECT(call, fmi3Error); \
    EXPECT(fmi3SetFMUState(c, back), fmi3OK); } while (0)

/* Every entry point tried with an instance that is not a live FMI 3.0 instance of this
 * library (freed, inside a handle, random, an FMI 2.0 instance): each must return fmi3Error;
 * fmi3FreeInstance nothing. */
static void dead(fmi3Instance c, long cycle) {
    fmi3ValueReference vr = 0;
    double r = 0, r2 = 0;
    int32_t i32 = 0;
    int64_t i64 = 0;
    fmi3Boolean b[5] = {0};
    float f32 = 0;
    uint64_t u64 = 0;
    fmi3String str = "x";
    const fmi3Byte *bin = NULL;
    size_t size = 0;
    fmi3FMUState s = NULL;
    fmi3Byte buf[8] = {0};
    int q = 0;
    const fmi3String cats[] = {"logAll"};
    EXPECT(fmi3SetDebugLogging(c, 1, 1, cats), fmi3Error);
    EXPECT(fmi3EnterInitializationMode(c, 0, 0, 0.0, 0, 0), fmi3Error);
    EXPECT(fmi3ExitInitializationMode(c), fmi3Error);
    EXPECT(fmi3EnterEventMode(c), fmi3Error);
    EXPECT(fmi3Terminate(c), fmi3Error);
    EXPECT(fmi3Reset(c), fmi3Error);
    EXPECT(fmi3GetFloat64(c, &vr, 1, &r, 1), fmi3Error);
    EXPECT(fmi3SetFloat64(c, &vr, 1, &r, 1), fmi3Error);
    EXPECT(fmi3GetInt32(c, &vr, 1, &i32, 1), fmi3Error);
    EXPECT(fmi3SetInt32(c, &vr, 1, &i32, 1), fmi3Error);
    EXPECT(fmi3GetInt64(c, &vr, 1, &i64, 1), fmi3Error);
    EXPECT(fmi3SetInt64(c, &vr, 1, &i64, 1), fmi3Error);
    EXPECT(fmi3GetBoolean(c, &vr, 1, b, 1), fmi3Error);
    EXPECT(fmi3SetBoolean(c, &vr, 1, b, 1), fmi3Error);
    EXPECT(fmi3GetFloat32(c, &vr, 1, &f32, 1), fmi3Error);
    EXPECT(fmi3SetUInt64(c, &vr, 1, &u64, 1), fmi3Error);
    EXPECT(fmi3GetString(c, &vr, 1, &str, 1), fmi3Error);
    EXPECT(fmi3SetString(c, &vr, 1, &str, 1), fmi3Error);
    EXPECT(fmi3GetBinary(c, &vr, 1, &size, &bin, 1), fmi3Error);
    EXPECT(fmi3GetClock(c, &vr, 1, b), fmi3Error);
    EXPECT(fmi3GetFMUState(c, &s), fmi3Error);
    EXPECT(fmi3SetFMUState(c, s), fmi3Error);
    EXPECT(fmi3FreeFMUState(c, &s), fmi3Error);
    EXPECT(fmi3SerializedFMUStateSize(c, s, &size), fmi3Error);
    EXPECT(fmi3SerializeFMUState(c, s, buf, sizeof buf), fmi3Error);
    EXPECT(fmi3DeserializeFMUState(c, buf, sizeof buf, &s), fmi3Error);
    EXPECT(fmi3GetDirectionalDerivative(c, &vr, 1, &vr, 1, &r, 1, &r2, 1), fmi3Error);
    EXPECT(fmi3UpdateDiscreteStates(c, &b[0], &b[1], &b[2], &b[3], &b[4], &r), fmi3Error);
    EXPECT(fmi3EnterStepMode(c), fmi3Error);
    EXPECT(fmi3EnterConfigurationMode(c), fmi3Error);
    EXPECT(fmi3GetIntervalDecimal(c, &vr, 1, &r, &q), fmi3Error);
    EXPECT(fmi3SetTime(c, 0.0), fmi3Error);
    EXPECT(fmi3GetOutputDerivatives(c, &vr, 1, &i32, &r, 1), fmi3Error);
    EXPECT(fmi3ActivateModelPartition(c, 0, 0.0), fmi3Error);
    EXPECT(fmi3DoStep(c, 0.0, 0.01, 0, &b[0], &b[1], &b[2], &r), fmi3Error);
    fmi3FreeInstance(c);
    dead_calls += 36;
}

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: %s SO TOKEN RESOURCE_PATH plant|controller|wind N TIME_VR [FMI2_GUID]\n", argv[0]);
        return 2;
    }
    const char *token = argv[2], *res = argv[3];
    int plant = strcmp(argv[4], "plant") == 0, wind = strcmp(argv[4], "wind") == 0;
    long n = atol(argv[5]);
    const fmi3ValueReference time_vr = (fmi3ValueReference)atol(argv[6]);
    const char *guid2 = argc > 7 ? argv[7] : NULL;
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 2; }
    LOAD(fmi3InstantiateCoSimulation); LOAD(fmi3InstantiateModelExchange);
    LOAD(fmi3InstantiateScheduledExecution); LOAD(fmi3FreeInstance); LOAD(fmi3SetDebugLogging);
    LOAD(fmi3EnterInitializationMode); LOAD(fmi3ExitInitializationMode); LOAD(fmi3EnterEventMode);
    LOAD(fmi3Terminate); LOAD(fmi3Reset); LOAD(fmi3GetFloat64); LOAD(fmi3SetFloat64);
    LOAD(fmi3GetInt32); LOAD(fmi3SetInt32); LOAD(fmi3GetInt64); LOAD(fmi3SetInt64);
    LOAD(fmi3GetBoolean); LOAD(fmi3SetBoolean); LOAD(fmi3GetFloat32); LOAD(fmi3SetUInt64);
    LOAD(fmi3GetString); LOAD(fmi3SetString); LOAD(fmi3GetBinary); LOAD(fmi3GetClock);
    LOAD(fmi3GetFMUState); LOAD(fmi3SetFMUState); LOAD(fmi3FreeFMUState);
    LOAD(fmi3SerializedFMUStateSize); LOAD(fmi3SerializeFMUState); LOAD(fmi3DeserializeFMUState);
    LOAD(fmi3GetDirectionalDerivative); LOAD(fmi3UpdateDiscreteStates); LOAD(fmi3EnterStepMode);
    LOAD(fmi3EnterConfigurationMode); LOAD(fmi3GetIntervalDecimal); LOAD(fmi3SetTime);
    LOAD(fmi3GetOutputDerivatives); LOAD(fmi3ActivateModelPartition); LOAD(fmi3DoStep);
    LOAD(fmi2Instantiate); LOAD(fmi2FreeInstance); LOAD(fmi2SetupExperiment); LOAD(fmi2DoStep);

    /* value references (modelDescription/fmi3/<id>.xml: the same as FMI 2.0, plus time) */
    /* the wind: inputs z, airspeed; outputs wind_x..sigma_w; mean_wind_speed in place of the
     * mass; the Int32 seed and the Enumeration intensity; the Boolean parameter turbulence (no
     * Boolean output); airspeed = 1e300 as the absurd input it steps through */
    const fmi3ValueReference in_plant[] = {0, 1, 2, 3, 4}, in_ctrl[] = {0, 2, 12, 14};
    const fmi3ValueReference in_wind[] = {0, 1};
    const fmi3ValueReference *in = plant ? in_plant : wind ? in_wind : in_ctrl;
    size_t n_in = plant ? 5 : wind ? 2 : 4;
    /* outputs 10..46 (plant), 16..62 (controller), 2..9 (wind) */
    size_t n_out = plant ? 37 : wind ? 8 : 47;
    fmi3ValueReference out_vr[64];
    for (size_t k = 0; k < n_out; k++)
        out_vr[k] = (plant ? 10 : wind ? 2 : 16) + (fmi3ValueReference)k;
    const fmi3ValueReference mass = plant ? 47 : wind ? 13 : 123, bad_vr = 100000;
    /* Int32 seed / Enumeration control_law / Int32 seed (the wind's Enumeration: enum_vr) */
    const fmi3ValueReference int_vr = plant ? 78 : wind ? 10 : 66, enum_vr = 11;
    const fmi3ValueReference bool_vr = plant ? 85 : wind ? 15 : 63;
    const fmi3ValueReference diverge_vr = plant ? 4 : wind ? 1 : 5; /* d_ext_x / airspeed / meas_psi */
    const double diverge_x = plant ? 1e12 : 1e300;
    /* a step the model refuses (1e9 internal steps); the wind is exact for any step: h < 0 */
    const double refused_h = wind ? -1.0 : 1e6;
    double outs[64], ins[8];
    double checksum = 0;

    for (long cycle = 0; cycle < n; cycle++) {
        char name[64];
        snprintf(name, sizeof name, "mem%%d_%ld", cycle); /* a '%' in the instance name */
        /* the plant is also a Model Exchange FMU (memcheck_driver_me.c flies it); the others
           refuse */
        fmi3Instance me = fmi3InstantiateModelExchange(name, token, res, 0, 0, NULL, logger);
        CHECK(plant ? me != NULL : me == NULL);
        if (me) fmi3FreeInstance(me);
        CHECK(fmi3InstantiateScheduledExecution(name, token, res, 0, 0, NULL, logger, NULL, NULL, NULL) == NULL);
        CHECK(fmi3InstantiateCoSimulation(name, token, res, 0, 0, 1, 0, NULL, 0, NULL, logger, NULL) == NULL);
        fmi3Instance c = fmi3InstantiateCoSimulation(name, token, res, 0, cycle % 97 == 0, 0,
                                                     cycle % 2, NULL, 0, NULL,
                                                     cycle % 5 == 4 ? NULL : logger, NULL);
        if (!c) { fprintf(stderr, "instantiate failed: %s\n", last_msg); return 3; }
        fmi3Boolean ehn = 1, term = 1, early = 1;
        double last = -1, rv = 0, tv = -1;
        fmi3FMUState s0 = NULL, s1 = NULL, s2 = NULL, keep = NULL, si = NULL;
        EXPECT(fmi3GetFMUState(c, &si), fmi3OK);
        MISUSE(fmi3DoStep(c, 0.0, 0.01, 0, &ehn, &term, &early, &last), si); /* state */
        EXPECT(fmi3EnterInitializationMode(c, 0, 0, 0.0, 0, 0), fmi3OK);
        double m = 0.6 + 0.0001 * (double)(cycle % 100);
        EXPECT(fmi3SetFloat64(c, &mass, 1, &m, 1), fmi3OK);
        EXPECT(fmi3GetFMUState(c, &si), fmi3OK);                         /* in initialization */
        double nan = NAN;
        MISUSE(fmi3SetFloat64(c, &in[0], 1, &nan, 1), si);              /* NaN input */
        MISUSE(fmi3SetFloat64(c, &time_vr, 1, &m, 1), si);              /* time is read-only */
        EXPECT(fmi3ExitInitializationMode(c), fmi3OK);
        EXPECT(fmi3FreeFMUState(c, &si), fmi3OK);
        EXPECT(fmi3GetFMUState(c, &s0), fmi3OK);
        double t = 0.0, h = 0.002;
        for (int k = 0; k < 3; k++) {
            for (size_t j = 0; j < n_in; j++)
                ins[j] = plant ? (j < 4 ? 731.4 + k : 0.01 * k)
                         : wind ? (j == 0 ? 10.0 + k : 0.5 * k)
                                : 0.01 * (double)(k + (int)j);
            EXPECT(fmi3SetFloat64(c, in, n_in, ins, n_in), fmi3OK);
            EXPECT(fmi3DoStep(c, t, h, k == 1, &ehn, &term, &early, &last), fmi3OK);
            CHECK(!ehn && !term && !early && last == t + h);
            t += h;
            EXPECT(fmi3GetFloat64(c, out_vr, n_out, outs, n_out), fmi3OK);
            EXPECT(fmi3GetFloat64(c, &time_vr, 1, &tv, 1), fmi3OK);
            CHECK(tv == t);
            checksum += outs[0];
        }
        int32_t iv = 0; int64_t ev = 0; fmi3Boolean bv = 0; float fv = 0;
        EXPECT(fmi3GetFMUState(c, &s1), fmi3OK);
        if (plant || wind) {
            EXPECT(fmi3GetInt32(c, &int_vr, 1, &iv, 1), fmi3OK);
            MISUSE(fmi3GetInt64(c, &int_vr, 1, &ev, 1), s1);            /* Int32, not Int64 */
            if (wind) {
                EXPECT(fmi3GetInt64(c, &enum_vr, 1, &ev, 1), fmi3OK);
                MISUSE(fmi3GetInt32(c, &enum_vr, 1, &iv, 1), s1);       /* enumeration */
            }
        } else {
            EXPECT(fmi3GetInt64(c, &int_vr, 1, &ev, 1), fmi3OK);
            MISUSE(fmi3GetInt32(c, &int_vr, 1, &iv, 1), s1);            /* enumeration */
        }
        EXPECT(fmi3GetBoolean(c, &bool_vr, 1, &bv, 1), fmi3OK);
        EXPECT(fmi3GetFloat64(c, &bad_vr, 1, &rv, 1), fmi3Error);       /* unknown vr */
        EXPECT(fmi3GetFloat64(c, out_vr, n_out, outs, n_out), fmi3OK);  /* getters in it */
        EXPECT(fmi3DoStep(c, t, h, 0, &ehn, &term, &early, &last), fmi3Error); /* no step */
        EXPECT(fmi3SetFMUState(c, s1), fmi3OK);
        MISUSE(fmi3GetFloat64(c, out_vr, 2, outs, 1), s1);              /* nValues != nvr */
        MISUSE(fmi3GetFloat32(c, &out_vr[0], 1, &fv, 1), s1);           /* no Float32 vars */
        EXPECT(fmi3GetFloat32(c, NULL, 0, NULL, 0), fmi3OK);
        MISUSE(fmi3GetFloat64(c, NULL, 1, outs, 1), s1);                /* NULL array */
        MISUSE(fmi3DoStep(c, t, 0.0, 0, &ehn, &term, &early, &last), s1); /* h = 0 */
        MISUSE(fmi3DoStep(c, t, h, 0, NULL, &term, &early, &last), s1);   /* NULL out */
        MISUSE(fmi3EnterEventMode(c), s1);                               /* unsupported */
        MISUSE(fmi3UpdateDiscreteStates(c, &ehn, &term, &early, &bv, &bv, &rv), s1);
        MISUSE(fmi3GetDirectionalDerivative(c, in, 1, out_vr, 1, &rv, 1, &tv, 1), s1); /* d input / d output */
        EXPECT(fmi3GetFMUState(c, &s1), fmi3OK);                         /* update in place */
        size_t size = 0;
        EXPECT(fmi3SerializedFMUStateSize(c, s1, &size), fmi3OK);
        fmi3Byte *buf = malloc(size);
        EXPECT(fmi3SerializeFMUState(c, s1, buf, size), fmi3OK);
        EXPECT(fmi3DeserializeFMUState(c, buf, size, &s2), fmi3OK);
        EXPECT(fmi3DeserializeFMUState(c, buf, size, &s2), fmi3OK);      /* into the existing */
        buf[size / 2] ^= 0x5a;
        fmi3FMUState bad = NULL;
        MISUSE(fmi3DeserializeFMUState(c, buf, size, &bad), s1);        /* corrupted */
        MISUSE(fmi3DeserializeFMUState(c, buf, size - 7, &bad), s1);    /* truncated */
        free(buf);
        EXPECT(fmi3SetFMUState(c, s0), fmi3OK);
        EXPECT(fmi3SetFMUState(c, s2), fmi3OK);
        EXPECT(fmi3DoStep(c, t, h, 0, &ehn, &term, &early, &last), fmi3OK);
        EXPECT(fmi3DoStep(c, t + h, refused_h, 0, &ehn, &term, &early, &last), fmi3Error);
        EXPECT(fmi3SetFMUState(c, s1), fmi3OK);                          /* back from Error */
        EXPECT(fmi3SetFloat64(c, &diverge_vr, 1, &diverge_x, 1), fmi3OK);
        if (wind) {                                                      /* never discards */
            EXPECT(fmi3DoStep(c, t, h, 0, &ehn, &term, &early, &last), fmi3OK);
            CHECK(!term && last == t + h);
        } else {
            EXPECT(fmi3DoStep(c, t, h, 0, &ehn, &term, &early, &last), fmi3Discard); /* StepFailed */
            CHECK(term && last == t);
            EXPECT(fmi3DoStep(c, t, h, 0, &ehn, &term, &early, &last), fmi3Error);
        }
        EXPECT(fmi3SetFMUState(c, s1), fmi3OK);                          /* back from it */
        EXPECT(fmi3FreeFMUState(c, &s0), fmi3OK);
        EXPECT(fmi3FreeFMUState(c, &s2), fmi3OK);
        CHECK(s0 == NULL && s2 == NULL);
        EXPECT(fmi3GetFMUState(c, &keep), fmi3OK);                       /* left to FreeInstance */
        const fmi3String cats[] = {"logFmiCalls", "noSuchCategory"};
        MISUSE(fmi3SetDebugLogging(c, 1, 2, cats), s1);
        EXPECT(fmi3SetDebugLogging(c, 1, 1, cats), fmi3OK);
        EXPECT(fmi3Terminate(c), fmi3OK);
        EXPECT(fmi3Reset(c), fmi3OK);
        EXPECT(fmi3EnterInitializationMode(c, 1, 1e-6, 0.0, 1, 1.0), fmi3OK);
        EXPECT(fmi3ExitInitializationMode(c), fmi3OK);
        EXPECT(fmi3DoStep(c, 0.0, 0.01, 0, &ehn, &term, &early, &last), fmi3OK);
        if (cycle % 2) EXPECT(fmi3FreeFMUState(c, &s1), fmi3OK);
        if (cycle % 16 == 0) {
            dead((char *)c + 4, cycle);                                  /* inside the handle */
            unsigned long long x = 0x9e3779b97f4a7c15ULL * (unsigned long long)(cycle + 1);
            dead((fmi3Instance)(uintptr_t)(x | 1), cycle);              /* random, odd */
            dead((fmi3Instance)(uintptr_t)(x & ~7ULL), cycle);          /* random, aligned */
            /* an FMU state of another instance */
            fmi3Instance o = fmi3InstantiateCoSimulation("other", token, res, 0, 0, 0, 0, NULL, 0, NULL, logger, NULL);
            fmi3FMUState os = NULL, here = NULL;
            EXPECT(fmi3GetFMUState(o, &os), fmi3OK);
            EXPECT(fmi3GetFMUState(c, &here), fmi3OK);
            MISUSE(fmi3SetFMUState(c, os), here);
            MISUSE(fmi3FreeFMUState(c, &os), here);
            EXPECT(fmi3FreeFMUState(c, &here), fmi3OK);
            fmi3FreeInstance(o);                                          /* frees os */
            if (guid2) {                                                  /* the FMI 2.0 face */
                fmi2CallbackFunctions cb = {(void *)logger2, NULL, NULL, NULL, NULL};
                void *c2 = fmi2Instantiate("fmi2", 1, guid2, "file:///tmp", &cb, 0, 0);
                if (!c2) { failures++; fprintf(stderr, "fmi2Instantiate failed\n"); }
                else {
                    dead(c2, cycle);                                      /* refused, not freed */
                    CHECK(fmi2SetupExperiment(c2, 0, 0, 0.0, 0, 0) == 0);
                    fmi2FreeInstance(c2);
                }
            }
            EXPECT(fmi3DoStep(c, 0.01, 0.01, 0, &ehn, &term, &early, &last), fmi3OK); /* untouched */
        }
        fmi3FreeInstance(c);
        dead(c, cycle);                                                   /* freed */
        if (n >= 10 && cycle % (n / 10) == 0) fprintf(stderr, "cycle %ld/%ld\n", cycle, n);
    }
    printf("{\"fmu\": \"%s\", \"fmi\": 3, \"cycles\": %ld, \"failures\": %lu, \"log_lines\": %lu, "
           "\"error_log_lines\": %lu, \"dead_instance_calls\": %lu, \"checksum\": %.17g}\n",
           argv[4], n, failures, n_log, n_err_log, dead_calls, checksum);
    dlclose(lib);
    return failures ? 1 : 0;
}
