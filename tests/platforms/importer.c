/*
 * A minimal FMI 2.0 co-simulation importer in plain C, built from this one file for every
 * platform the FMUs carry (tests/test_platforms.py): with gcc for linux64 (dlopen), with
 * mingw-w64 for win64 (LoadLibrary, run under wine) and with aarch64-linux-gnu-gcc for
 * aarch64-linux (dlopen, run under qemu-aarch64), so every platform's binaries of each FMU fly
 * the same loop and their outputs can be compared bit for bit.
 *
 *   importer fly CONFIG PLANT_LIB CONTROLLER_LIB OUT.bin
 *       the closed loop of docs/scenario-format.md (Gauss-Seidel, exact clock); writes one row
 *       of doubles per communication point: time, then every output listed in CONFIG
 *   importer misuse CONFIG ROLE LIB
 *       state machine and misuse essentials on one FMU (ROLE = plant or controller):
 *       wrong GUID, calls in the wrong state, FMU state get/set and serialize/deserialize
 *       round trips; prints one line per check (bit patterns in hex), exit 1 on a failure
 *
 * CONFIG is a text file written by the test from modelDescription.xml and the scenario, one
 * item per line (reals as the hex bit pattern of the double, so no decimal conversion of
 * either C runtime is involved):
 *   guid ROLE GUID
 *   steps N                 and  step HEXBITS   start HEXBITS
 *   real ROLE VR HEXBITS    int ROLE VR VALUE    bool ROLE VR 0|1     (start values)
 *   p2c PLANT_VR CONTROLLER_VR                   c2p CONTROLLER_VR PLANT_VR   (wiring)
 *   out ROLE real|bool VR   (the recorded outputs, in this order)
 * ROLE is 0 (plant) or 1 (controller).
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE lib_t;
static lib_t lib_open(const char *p) { return LoadLibraryA(p); }
static void *lib_sym(lib_t l, const char *n) { return (void *)GetProcAddress(l, n); }
static void lib_close(lib_t l) { FreeLibrary(l); }
#else
#include <dlfcn.h>
typedef void *lib_t;
static lib_t lib_open(const char *p) { return dlopen(p, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(lib_t l, const char *n) { return dlsym(l, n); }
static void lib_close(lib_t l) { dlclose(l); }
#endif

/* The FMI 2.0 types this program needs (fmi2TypesPlatform.h, fmi2FunctionTypes.h). */
typedef void *fmi2Component;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2VR;
typedef int fmi2Boolean;
typedef unsigned char fmi2Byte;
enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending };
enum { fmi2ModelExchange, fmi2CoSimulation };
typedef void (*logger_t)(void *, const char *, int, const char *, const char *, ...);
typedef struct {
    logger_t logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, int);
    void *componentEnvironment;
} fmi2Callbacks;

typedef struct {
    lib_t lib;
    fmi2Component (*instantiate)(const char *, int, const char *, const char *,
                                 const fmi2Callbacks *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    int (*setup)(fmi2Component, fmi2Boolean, double, double, fmi2Boolean, double);
    int (*enter_init)(fmi2Component);
    int (*exit_init)(fmi2Component);
    int (*terminate)(fmi2Component);
    int (*reset)(fmi2Component);
    int (*get_real)(fmi2Component, const fmi2VR *, size_t, double *);
    int (*set_real)(fmi2Component, const fmi2VR *, size_t, const double *);
    int (*get_int)(fmi2Component, const fmi2VR *, size_t, int *);
    int (*set_int)(fmi2Component, const fmi2VR *, size_t, const int *);
    int (*get_bool)(fmi2Component, const fmi2VR *, size_t, fmi2Boolean *);
    int (*set_bool)(fmi2Component, const fmi2VR *, size_t, const fmi2Boolean *);
    int (*do_step)(fmi2Component, double, double, fmi2Boolean);
    int (*get_state)(fmi2Component, fmi2FMUstate *);
    int (*set_state)(fmi2Component, fmi2FMUstate);
    int (*free_state)(fmi2Component, fmi2FMUstate *);
    int (*ser_size)(fmi2Component, fmi2FMUstate, size_t *);
    int (*serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
    int (*deserialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
} Fmu;

#define MAXV 512
typedef struct {
    char guid[2][128];
    long steps;
    double step, start;
    int n_real[2], n_int[2], n_bool[2];
    fmi2VR real_vr[2][MAXV], int_vr[2][MAXV], bool_vr[2][MAXV];
    double real_val[2][MAXV];
    int int_val[2][MAXV], bool_val[2][MAXV];
    int n_p2c, n_c2p;
    fmi2VR p2c_from[64], p2c_to[64], c2p_from[64], c2p_to[64];
    int n_out[2], n_out_real[2], n_out_bool[2];
    fmi2VR out_real[2][MAXV], out_bool[2][MAXV];
} Config;

static int failures = 0;

static void die(const char *msg, const char *arg) {
    fprintf(stderr, "importer: %s%s\n", msg, arg ? arg : "");
    exit(2);
}

static double from_hex(const char *s) {
    uint64_t u = strtoull(s, NULL, 16);
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

static uint64_t bits(double d) {
    uint64_t u;
    memcpy(&u, &d, sizeof u);
    return u;
}

static void read_config(const char *path, Config *c) {
    FILE *f = fopen(path, "r");
    char line[512], a[128], b[128], d[128], e[128];
    if (!f) die("cannot open ", path);
    memset(c, 0, sizeof *c);
    while (fgets(line, sizeof line, f)) {
        int n = sscanf(line, "%127s %127s %127s %127s %127s", a, b, d, e, e);
        int r = n > 1 ? atoi(b) & 1 : 0;
        if (n <= 0) continue;
        if (!strcmp(a, "guid") && n >= 3) {
            memcpy(c->guid[r], d, strlen(d) + 1); /* both 128 bytes */
        } else if (!strcmp(a, "steps")) {
            c->steps = atol(b);
        } else if (!strcmp(a, "step")) {
            c->step = from_hex(b);
        } else if (!strcmp(a, "start")) {
            c->start = from_hex(b);
        } else if (!strcmp(a, "real") && n >= 4) {
            c->real_vr[r][c->n_real[r]] = (fmi2VR)strtoul(d, NULL, 10);
            c->real_val[r][c->n_real[r]++] = from_hex(e);
        } else if (!strcmp(a, "int") && n >= 4) {
            c->int_vr[r][c->n_int[r]] = (fmi2VR)strtoul(d, NULL, 10);
            c->int_val[r][c->n_int[r]++] = atoi(e);
        } else if (!strcmp(a, "bool") && n >= 4) {
            c->bool_vr[r][c->n_bool[r]] = (fmi2VR)strtoul(d, NULL, 10);
            c->bool_val[r][c->n_bool[r]++] = atoi(e);
        } else if (!strcmp(a, "p2c") && n >= 3) {
            c->p2c_from[c->n_p2c] = (fmi2VR)strtoul(b, NULL, 10);
            c->p2c_to[c->n_p2c++] = (fmi2VR)strtoul(d, NULL, 10);
        } else if (!strcmp(a, "c2p") && n >= 3) {
            c->c2p_from[c->n_c2p] = (fmi2VR)strtoul(b, NULL, 10);
            c->c2p_to[c->n_c2p++] = (fmi2VR)strtoul(d, NULL, 10);
        } else if (!strcmp(a, "out") && n >= 4) {
            if (!strcmp(d, "real"))
                c->out_real[r][c->n_out_real[r]++] = (fmi2VR)strtoul(e, NULL, 10);
            else
                c->out_bool[r][c->n_out_bool[r]++] = (fmi2VR)strtoul(e, NULL, 10);
            c->n_out[r]++;
        } else {
            die("bad config line: ", line);
        }
        if (c->n_real[r] >= MAXV || c->n_int[r] >= MAXV || c->n_bool[r] >= MAXV ||
            c->n_out_real[r] >= MAXV || c->n_out_bool[r] >= MAXV || c->n_p2c >= 64 ||
            c->n_c2p >= 64)
            die("config too large: ", path);
    }
    fclose(f);
}

static void *need(lib_t l, const char *name) {
    void *p = lib_sym(l, name);
    if (!p) die("missing export ", name);
    return p;
}

static void load(Fmu *m, const char *path) {
    m->lib = lib_open(path);
    if (!m->lib) die("cannot load ", path);
    *(void **)&m->instantiate = need(m->lib, "fmi2Instantiate");
    *(void **)&m->free_instance = need(m->lib, "fmi2FreeInstance");
    *(void **)&m->setup = need(m->lib, "fmi2SetupExperiment");
    *(void **)&m->enter_init = need(m->lib, "fmi2EnterInitializationMode");
    *(void **)&m->exit_init = need(m->lib, "fmi2ExitInitializationMode");
    *(void **)&m->terminate = need(m->lib, "fmi2Terminate");
    *(void **)&m->reset = need(m->lib, "fmi2Reset");
    *(void **)&m->get_real = need(m->lib, "fmi2GetReal");
    *(void **)&m->set_real = need(m->lib, "fmi2SetReal");
    *(void **)&m->get_int = need(m->lib, "fmi2GetInteger");
    *(void **)&m->set_int = need(m->lib, "fmi2SetInteger");
    *(void **)&m->get_bool = need(m->lib, "fmi2GetBoolean");
    *(void **)&m->set_bool = need(m->lib, "fmi2SetBoolean");
    *(void **)&m->do_step = need(m->lib, "fmi2DoStep");
    *(void **)&m->get_state = need(m->lib, "fmi2GetFMUstate");
    *(void **)&m->set_state = need(m->lib, "fmi2SetFMUstate");
    *(void **)&m->free_state = need(m->lib, "fmi2FreeFMUstate");
    *(void **)&m->ser_size = need(m->lib, "fmi2SerializedFMUstateSize");
    *(void **)&m->serialize = need(m->lib, "fmi2SerializeFMUstate");
    *(void **)&m->deserialize = need(m->lib, "fmi2DeSerializeFMUstate");
}

static int quiet = 0;
static void logger(void *env, const char *name, int status, const char *cat, const char *fmt,
                   ...) {
    va_list ap;
    (void)env;
    if (quiet) return;
    fprintf(stderr, "[%s %d %s] ", name ? name : "?", status, cat ? cat : "?");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static const fmi2Callbacks callbacks = {logger, calloc, free, NULL, NULL};

static void ok(int status, const char *what) {
    if (status != fmi2OK) {
        fprintf(stderr, "importer: %s returned %d\n", what, status);
        exit(1);
    }
}

static fmi2Component instantiate(Fmu *m, const char *name, const char *guid) {
    fmi2Component c = m->instantiate(name, fmi2CoSimulation, guid, NULL, &callbacks, 0, 0);
    if (!c) die("fmi2Instantiate returned NULL for ", name);
    return c;
}

static void set_starts(Fmu *m, fmi2Component c, const Config *g, int r) {
    if (g->n_real[r]) ok(m->set_real(c, g->real_vr[r], g->n_real[r], g->real_val[r]), "fmi2SetReal");
    if (g->n_int[r]) ok(m->set_int(c, g->int_vr[r], g->n_int[r], g->int_val[r]), "fmi2SetInteger");
    if (g->n_bool[r]) ok(m->set_bool(c, g->bool_vr[r], g->n_bool[r], g->bool_val[r]), "fmi2SetBoolean");
}

/* Append the outputs of role r to row (reals, then booleans as 0/1, in config order). */
static double *record(Fmu *m, fmi2Component c, const Config *g, int r, double *row) {
    fmi2Boolean b[MAXV];
    int i;
    if (g->n_out_real[r]) ok(m->get_real(c, g->out_real[r], g->n_out_real[r], row), "fmi2GetReal");
    row += g->n_out_real[r];
    if (g->n_out_bool[r]) ok(m->get_bool(c, g->out_bool[r], g->n_out_bool[r], b), "fmi2GetBoolean");
    for (i = 0; i < g->n_out_bool[r]; i++) *row++ = b[i] ? 1.0 : 0.0;
    return row;
}

static int fly(const Config *g, const char *plib, const char *clib, const char *out) {
    Fmu p, q;
    fmi2Component pc, cc;
    double meas[64], omega[64], *row;
    size_t width = 1 + (size_t)g->n_out[0] + (size_t)g->n_out[1];
    double t0 = g->start, h = g->step, stop = g->start + (double)g->steps * g->step;
    long k;
    FILE *f = fopen(out, "wb");
    if (!f) die("cannot write ", out);
    row = malloc(width * sizeof *row);
    load(&p, plib);
    load(&q, clib);
    /* 1. instantiate, setup experiment; 2. start values; 3. enter initialization */
    pc = instantiate(&p, "plant", g->guid[0]);
    cc = instantiate(&q, "controller", g->guid[1]);
    ok(p.setup(pc, 0, 0.0, t0, 1, stop), "plant fmi2SetupExperiment");
    ok(q.setup(cc, 0, 0.0, t0, 1, stop), "controller fmi2SetupExperiment");
    set_starts(&p, pc, g, 0);
    set_starts(&q, cc, g, 1);
    ok(p.enter_init(pc), "plant fmi2EnterInitializationMode");
    ok(q.enter_init(cc), "controller fmi2EnterInitializationMode");
    /* 4. plant outputs -> controller; 5. exit initialization; 6. commands -> plant */
    ok(p.get_real(pc, g->p2c_from, g->n_p2c, meas), "plant fmi2GetReal");
    ok(q.set_real(cc, g->p2c_to, g->n_p2c, meas), "controller fmi2SetReal");
    ok(p.exit_init(pc), "plant fmi2ExitInitializationMode");
    ok(q.exit_init(cc), "controller fmi2ExitInitializationMode");
    ok(q.get_real(cc, g->c2p_from, g->n_c2p, omega), "controller fmi2GetReal");
    ok(p.set_real(pc, g->c2p_to, g->n_c2p, omega), "plant fmi2SetReal");
    /* 7. row 0 */
    row[0] = t0;
    record(&q, cc, g, 1, record(&p, pc, g, 0, row + 1));
    fwrite(row, sizeof *row, width, f);
    for (k = 0; k < g->steps; k++) {
        double t = t0 + (double)k * h; /* t_k = start_time + k step, never accumulated */
        ok(p.do_step(pc, t, h, 1), "plant fmi2DoStep");
        ok(p.get_real(pc, g->p2c_from, g->n_p2c, meas), "plant fmi2GetReal");
        ok(q.set_real(cc, g->p2c_to, g->n_p2c, meas), "controller fmi2SetReal");
        ok(q.do_step(cc, t, h, 1), "controller fmi2DoStep");
        ok(q.get_real(cc, g->c2p_from, g->n_c2p, omega), "controller fmi2GetReal");
        ok(p.set_real(pc, g->c2p_to, g->n_c2p, omega), "plant fmi2SetReal");
        row[0] = t0 + (double)(k + 1) * h;
        record(&q, cc, g, 1, record(&p, pc, g, 0, row + 1));
        fwrite(row, sizeof *row, width, f);
    }
    ok(p.terminate(pc), "plant fmi2Terminate");
    ok(q.terminate(cc), "controller fmi2Terminate");
    p.free_instance(pc);
    q.free_instance(cc);
    lib_close(p.lib);
    lib_close(q.lib);
    free(row);
    if (fclose(f) != 0) die("cannot write ", out);
    printf("flew %ld steps, %zu columns\n", g->steps, width);
    return 0;
}

static void check(int cond, const char *what) {
    printf("%s %s\n", cond ? "ok" : "FAILED", what);
    if (!cond) failures++;
}

/* Step n times from t and print the outputs' bit patterns' checksum (FNV-1a). */
static uint64_t run_and_hash(Fmu *m, fmi2Component c, const Config *g, int r, double *t, int n) {
    double row[2 * MAXV];
    uint64_t hsh = 1469598103934665603ULL;
    int i, j, w = g->n_out[r];
    for (i = 0; i < n; i++) {
        ok(m->do_step(c, *t, g->step, 1), "fmi2DoStep");
        *t += g->step;
        record(m, c, g, r, row);
        for (j = 0; j < w; j++) {
            hsh ^= bits(row[j]);
            hsh *= 1099511628211ULL;
        }
    }
    return hsh;
}

static int misuse(const Config *g, int r, const char *lib) {
    Fmu m;
    fmi2Component c, c2;
    fmi2FMUstate s = NULL, s2 = NULL;
    double t, t_saved, x;
    size_t size = 0;
    fmi2Byte *buf;
    uint64_t h1, h2, h3;
    int n = 200;
    fmi2VR vr0 = g->out_real[r][0];
    load(&m, lib);

    /* wrong GUID: fmi2Instantiate refuses with NULL */
    quiet = 1;
    c = m.instantiate("wrong", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", NULL,
                      &callbacks, 0, 0);
    check(c == NULL, "wrong GUID: fmi2Instantiate returns NULL");
    /* model exchange: the plant offers it (an instance, freed at once), the controller not */
    c = m.instantiate("me", fmi2ModelExchange, g->guid[r], NULL, &callbacks, 0, 0);
    if (r == 0) {
        check(c != NULL, "model-exchange type: the plant's fmi2Instantiate returns an instance");
        if (c) m.free_instance(c);
    } else {
        check(c == NULL, "model-exchange type: the controller's fmi2Instantiate returns NULL");
    }

    /* calls in the wrong state: fmi2Error, and the instance is in the error state (FMI 2.0
     * 2.1.3): only getters, fmi2SetDebugLogging, the FMU-state functions, fmi2Reset and
     * fmi2FreeInstance remain; fmi2Reset (or fmi2SetFMUstate of a state saved before) makes it
     * usable again */
    c = instantiate(&m, "misuse", g->guid[r]);
    check(m.do_step(c, 0.0, g->step, 1) == fmi2Error, "fmi2DoStep in state Instantiated: fmi2Error");
    check(m.setup(c, 0, 0.0, g->start, 0, 0.0) == fmi2Error,
          "after an fmi2Error: fmi2SetupExperiment refused (error state)");
    quiet = 0;
    ok(m.reset(c), "fmi2Reset after an fmi2Error");
    quiet = 1;
    check(m.exit_init(c) == fmi2Error, "fmi2ExitInitializationMode in state Instantiated: fmi2Error");
    quiet = 0;
    ok(m.reset(c), "fmi2Reset");
    quiet = 1;
    check(m.get_real(c, NULL, 1, &x) == fmi2Error, "fmi2GetReal with a NULL array: fmi2Error");
    quiet = 0;
    ok(m.reset(c), "fmi2Reset");
    ok(m.setup(c, 0, 0.0, g->start, 0, 0.0), "fmi2SetupExperiment");
    set_starts(&m, c, g, r);
    ok(m.enter_init(c), "fmi2EnterInitializationMode");
    quiet = 1;
    check(m.do_step(c, g->start, g->step, 1) == fmi2Error,
          "fmi2DoStep in state InitializationMode: fmi2Error");
    quiet = 0;
    ok(m.reset(c), "fmi2Reset");
    ok(m.setup(c, 0, 0.0, g->start, 0, 0.0), "fmi2SetupExperiment");
    set_starts(&m, c, g, r);
    ok(m.enter_init(c), "fmi2EnterInitializationMode");
    ok(m.exit_init(c), "fmi2ExitInitializationMode");
    ok(m.get_state(c, &s), "fmi2GetFMUstate (before the misuse)");
    quiet = 1;
    check(m.enter_init(c) == fmi2Error, "fmi2EnterInitializationMode in state StepComplete: fmi2Error");
    quiet = 0;
    ok(m.set_state(c, s), "fmi2SetFMUstate of the state before the error");
    quiet = 1;
    check(m.do_step(c, g->start + 1.0, g->step, 1) == fmi2Error,
          "fmi2DoStep off the last communication point: fmi2Error");
    quiet = 0;
    ok(m.set_state(c, s), "fmi2SetFMUstate of the state before the error");
    ok(m.free_state(c, &s), "fmi2FreeFMUstate");
    s = NULL;
    t = g->start;
    run_and_hash(&m, c, g, r, &t, n);

    /* FMU state: get, step on, set back, the same steps give the same bits */
    ok(m.get_state(c, &s), "fmi2GetFMUstate");
    t_saved = t;
    h1 = run_and_hash(&m, c, g, r, &t, n);
    ok(m.set_state(c, s), "fmi2SetFMUstate");
    t = t_saved;
    h2 = run_and_hash(&m, c, g, r, &t, n);
    check(h1 == h2, "fmi2GetFMUstate/fmi2SetFMUstate: the steps after it repeat bit for bit");

    /* serialize, deserialize into a second instance, the same steps give the same bits */
    ok(m.ser_size(c, s, &size), "fmi2SerializedFMUstateSize");
    buf = malloc(size);
    ok(m.serialize(c, s, buf, size), "fmi2SerializeFMUstate");
    c2 = instantiate(&m, "second", g->guid[r]);
    ok(m.deserialize(c2, buf, size, &s2), "fmi2DeSerializeFMUstate");
    ok(m.set_state(c2, s2), "fmi2SetFMUstate (deserialized, fresh instance)");
    t = t_saved;
    h3 = run_and_hash(&m, c2, g, r, &t, n);
    check(h3 == h1, "serialize/deserialize into a fresh instance: the steps after it repeat bit for bit");
    printf("state: %zu bytes, outputs hash %016llx\n", size, (unsigned long long)h1);

    /* a corrupted buffer is refused */
    buf[size / 2] ^= 0x5a;
    quiet = 1;
    m.free_state(c2, &s2);
    s2 = NULL;
    check(m.deserialize(c2, buf, size, &s2) == fmi2Error, "corrupted serialized state: fmi2Error");
    check(m.deserialize(c2, buf, size / 2, &s2) == fmi2Error, "truncated serialized state: fmi2Error");
    quiet = 0;
    ok(m.free_state(c, &s), "fmi2FreeFMUstate");

    /* fmi2Reset, then a fresh initialization flies the same first steps as a new instance */
    ok(m.reset(c), "fmi2Reset");
    ok(m.setup(c, 0, 0.0, g->start, 0, 0.0), "fmi2SetupExperiment after fmi2Reset");
    set_starts(&m, c, g, r);
    ok(m.enter_init(c), "fmi2EnterInitializationMode");
    ok(m.exit_init(c), "fmi2ExitInitializationMode");
    t = g->start;
    h1 = run_and_hash(&m, c, g, r, &t, n);
    m.free_instance(c2);
    c2 = instantiate(&m, "third", g->guid[r]);
    ok(m.setup(c2, 0, 0.0, g->start, 0, 0.0), "fmi2SetupExperiment");
    set_starts(&m, c2, g, r);
    ok(m.enter_init(c2), "fmi2EnterInitializationMode");
    ok(m.exit_init(c2), "fmi2ExitInitializationMode");
    t = g->start;
    h2 = run_and_hash(&m, c2, g, r, &t, n);
    check(h1 == h2, "fmi2Reset: a new initialization repeats a fresh instance bit for bit");
    ok(m.get_real(c2, &vr0, 1, &x), "fmi2GetReal");
    printf("first output after %d steps: %016llx\n", n, (unsigned long long)bits(x));

    free(buf);
    m.free_instance(c);
    m.free_instance(c2);
    lib_close(m.lib);
    printf("%d failed\n", failures);
    return failures ? 1 : 0;
}

int main(int argc, char **argv) {
    static Config g;
    if (argc == 6 && !strcmp(argv[1], "fly")) {
        read_config(argv[2], &g);
        return fly(&g, argv[3], argv[4], argv[5]);
    }
    if (argc == 5 && !strcmp(argv[1], "misuse")) {
        read_config(argv[2], &g);
        return misuse(&g, !strcmp(argv[3], "controller"), argv[4]);
    }
    fprintf(stderr, "usage: importer fly CONFIG PLANT_LIB CONTROLLER_LIB OUT.bin\n"
                    "       importer misuse CONFIG plant|controller LIB\n");
    return 2;
}
