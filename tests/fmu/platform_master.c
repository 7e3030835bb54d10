/* A small FMI 2.0 / 3.0 Co-Simulation master of our own, for running an FMU binary of any platform: built
 * for Linux with cc, for Windows with mingw-w64 (run under Wine) and for ARM Linux with the aarch64 cross
 * compiler (run under qemu-aarch64) by tests/fmu/test_platforms_run.py, so the same calls reach every
 * binary. It loads the binary, instantiates it, sets start values, initialises, optionally restores a
 * serialized state, takes NSTEPS steps of STEP and prints after each the time and the outputs as the hex
 * bits of the doubles (exact, whatever the C library's printf), and optionally serializes the final state.
 * Doubles on the command line may be given as their bits in 16 hex digits (exact everywhere).
 *
 *   master 2|3 LIBRARY TOKEN STEP NSTEPS --out VR,VR,... [--real VR=X]... [--int VR=N]...
 *          [--load FILE --start T] [--save FILE] [--log]
 *
 * --log instantiates with logging on. Exit status 0 when every call returned OK, 1 otherwise (the FMU's log
 * goes to stderr). */
#define __USE_MINGW_ANSI_STDIO 1
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"
#include "fmi3FunctionTypes.h"

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Library;
static Library open_library(const char* path) { return LoadLibraryA(path); }
static void* symbol(Library lib, const char* name) { return (void*)GetProcAddress(lib, name); }
#else
#include <dlfcn.h>
typedef void* Library;
static Library open_library(const char* path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void* symbol(Library lib, const char* name) { return dlsym(lib, name); }
#endif

enum { kMaxValues = 64 };

struct Options {
    int fmi;
    const char* library;
    const char* token;
    double step;
    long steps;
    unsigned out[kMaxValues];
    int n_out;
    unsigned real_vr[kMaxValues];
    double real_value[kMaxValues];
    int n_real;
    unsigned int_vr[kMaxValues];
    int int_value[kMaxValues];
    int n_int;
    const char* load;
    double start;
    const char* save;
    int log;
};

static Library g_lib;

/* A double from the bits of an IEEE double as 16 hex digits ("4024000000000000" is 10.0), so the values
 * reach every binary exactly, whatever the C library's strtod; anything else is read by strtod. */
static double parse_double(const char* text) {
    if (strlen(text) == 16 && strspn(text, "0123456789abcdefABCDEF") == 16) {
        uint64_t bits = (uint64_t)strtoull(text, NULL, 16);
        double x;
        memcpy(&x, &bits, sizeof x);
        return x;
    }
    return strtod(text, NULL);
}

static void* need(const char* name) {
    void* f = symbol(g_lib, name);
    if (!f) {
        fprintf(stderr, "master: the binary does not export %s\n", name);
        exit(1);
    }
    return f;
}

static void fail(const char* what) {
    fprintf(stderr, "master: %s failed\n", what);
    exit(1);
}

static void print_row(double t, const double* values, int n) {
    uint64_t bits;
    memcpy(&bits, &t, sizeof bits);
    printf("%016llx", (unsigned long long)bits);
    for (int i = 0; i < n; ++i) {
        memcpy(&bits, &values[i], sizeof bits);
        printf(" %016llx", (unsigned long long)bits);
    }
    printf("\n");
}

static char* read_file(const char* path, size_t* size) {
    FILE* f = fopen(path, "rb");
    if (!f) fail("opening the state file");
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char* data = malloc(n > 0 ? (size_t)n : 1);
    if (!data || fread(data, 1, (size_t)n, f) != (size_t)n) fail("reading the state file");
    fclose(f);
    *size = (size_t)n;
    return data;
}

static void write_file(const char* path, const void* data, size_t size) {
    FILE* f = fopen(path, "wb");
    if (!f || fwrite(data, 1, size, f) != size) fail("writing the state file");
    fclose(f);
}

/* --- FMI 2 ------------------------------------------------------------------------------------------- */
static void logger2(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                 fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "[%s %d %s] ", name ? name : "", (int)status, category ? category : "");
    vfprintf(stderr, message, args);
    fprintf(stderr, "\n");
    va_end(args);
}

static int run2(const struct Options* o) {
    fmi2InstantiateTYPE* instantiate = (fmi2InstantiateTYPE*)need("fmi2Instantiate");
    fmi2SetupExperimentTYPE* setup = (fmi2SetupExperimentTYPE*)need("fmi2SetupExperiment");
    fmi2EnterInitializationModeTYPE* enter = (fmi2EnterInitializationModeTYPE*)need("fmi2EnterInitializationMode");
    fmi2ExitInitializationModeTYPE* leave = (fmi2ExitInitializationModeTYPE*)need("fmi2ExitInitializationMode");
    fmi2SetRealTYPE* set_real = (fmi2SetRealTYPE*)need("fmi2SetReal");
    fmi2SetIntegerTYPE* set_int = (fmi2SetIntegerTYPE*)need("fmi2SetInteger");
    fmi2GetRealTYPE* get_real = (fmi2GetRealTYPE*)need("fmi2GetReal");
    fmi2DoStepTYPE* do_step = (fmi2DoStepTYPE*)need("fmi2DoStep");
    fmi2GetFMUstateTYPE* get_state = (fmi2GetFMUstateTYPE*)need("fmi2GetFMUstate");
    fmi2SetFMUstateTYPE* set_state = (fmi2SetFMUstateTYPE*)need("fmi2SetFMUstate");
    fmi2FreeFMUstateTYPE* free_state = (fmi2FreeFMUstateTYPE*)need("fmi2FreeFMUstate");
    fmi2SerializedFMUstateSizeTYPE* state_size = (fmi2SerializedFMUstateSizeTYPE*)need("fmi2SerializedFMUstateSize");
    fmi2SerializeFMUstateTYPE* serialize = (fmi2SerializeFMUstateTYPE*)need("fmi2SerializeFMUstate");
    fmi2DeSerializeFMUstateTYPE* deserialize = (fmi2DeSerializeFMUstateTYPE*)need("fmi2DeSerializeFMUstate");
    fmi2TerminateTYPE* terminate = (fmi2TerminateTYPE*)need("fmi2Terminate");
    fmi2FreeInstanceTYPE* free_instance = (fmi2FreeInstanceTYPE*)need("fmi2FreeInstance");

    fmi2CallbackFunctions callbacks = {logger2, calloc, free, NULL, NULL};
    fmi2Component c = instantiate("master", fmi2CoSimulation, o->token, NULL, &callbacks, fmi2False, o->log ? fmi2True : fmi2False);
    if (!c) fail("fmi2Instantiate");
    for (int i = 0; i < o->n_real; ++i)
        if (set_real(c, &o->real_vr[i], 1, &o->real_value[i]) != fmi2OK) fail("fmi2SetReal");
    for (int i = 0; i < o->n_int; ++i)
        if (set_int(c, &o->int_vr[i], 1, &o->int_value[i]) != fmi2OK) fail("fmi2SetInteger");
    if (setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK) fail("fmi2SetupExperiment");
    if (enter(c) != fmi2OK || leave(c) != fmi2OK) fail("fmi2 initialization");
    if (o->load) {
        size_t size;
        char* bytes = read_file(o->load, &size);
        fmi2FMUstate s = NULL;
        if (deserialize(c, bytes, size, &s) != fmi2OK || set_state(c, s) != fmi2OK) fail("restoring the state");
        free_state(c, &s);
        free(bytes);
    }
    double values[kMaxValues];
    for (long k = 0; k < o->steps; ++k) {
        const double t = o->start + (double)k * o->step;
        if (do_step(c, t, o->step, fmi2True) != fmi2OK) fail("fmi2DoStep");
        if (get_real(c, o->out, (size_t)o->n_out, values) != fmi2OK) fail("fmi2GetReal");
        print_row(o->start + (double)(k + 1) * o->step, values, o->n_out);
    }
    if (o->save) {
        fmi2FMUstate s = NULL;
        size_t size = 0;
        if (get_state(c, &s) != fmi2OK || state_size(c, s, &size) != fmi2OK) fail("fmi2GetFMUstate");
        char* bytes = malloc(size);
        if (serialize(c, s, bytes, size) != fmi2OK) fail("fmi2SerializeFMUstate");
        write_file(o->save, bytes, size);
        free(bytes);
        free_state(c, &s);
    }
    if (terminate(c) != fmi2OK) fail("fmi2Terminate");
    free_instance(c);
    return 0;
}

/* --- FMI 3 ------------------------------------------------------------------------------------------- */
static void logger3(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[%d %s] %s\n", (int)status, category ? category : "", message ? message : "");
}

static int run3(const struct Options* o) {
    fmi3InstantiateCoSimulationTYPE* instantiate = (fmi3InstantiateCoSimulationTYPE*)need("fmi3InstantiateCoSimulation");
    fmi3EnterInitializationModeTYPE* enter = (fmi3EnterInitializationModeTYPE*)need("fmi3EnterInitializationMode");
    fmi3ExitInitializationModeTYPE* leave = (fmi3ExitInitializationModeTYPE*)need("fmi3ExitInitializationMode");
    fmi3SetFloat64TYPE* set_real = (fmi3SetFloat64TYPE*)need("fmi3SetFloat64");
    fmi3SetInt32TYPE* set_int = (fmi3SetInt32TYPE*)need("fmi3SetInt32");
    fmi3GetFloat64TYPE* get_real = (fmi3GetFloat64TYPE*)need("fmi3GetFloat64");
    fmi3DoStepTYPE* do_step = (fmi3DoStepTYPE*)need("fmi3DoStep");
    fmi3GetFMUStateTYPE* get_state = (fmi3GetFMUStateTYPE*)need("fmi3GetFMUState");
    fmi3SetFMUStateTYPE* set_state = (fmi3SetFMUStateTYPE*)need("fmi3SetFMUState");
    fmi3FreeFMUStateTYPE* free_state = (fmi3FreeFMUStateTYPE*)need("fmi3FreeFMUState");
    fmi3SerializedFMUStateSizeTYPE* state_size = (fmi3SerializedFMUStateSizeTYPE*)need("fmi3SerializedFMUStateSize");
    fmi3SerializeFMUStateTYPE* serialize = (fmi3SerializeFMUStateTYPE*)need("fmi3SerializeFMUState");
    fmi3DeserializeFMUStateTYPE* deserialize = (fmi3DeserializeFMUStateTYPE*)need("fmi3DeserializeFMUState");
    fmi3TerminateTYPE* terminate = (fmi3TerminateTYPE*)need("fmi3Terminate");
    fmi3FreeInstanceTYPE* free_instance = (fmi3FreeInstanceTYPE*)need("fmi3FreeInstance");

    fmi3Instance c = instantiate("master", o->token, NULL, fmi3False, o->log ? fmi3True : fmi3False, fmi3False, fmi3False, NULL, 0,
                                 NULL, logger3, NULL);
    if (!c) fail("fmi3InstantiateCoSimulation");
    for (int i = 0; i < o->n_real; ++i)
        if (set_real(c, &o->real_vr[i], 1, &o->real_value[i], 1) != fmi3OK) fail("fmi3SetFloat64");
    for (int i = 0; i < o->n_int; ++i)
        if (set_int(c, &o->int_vr[i], 1, &o->int_value[i], 1) != fmi3OK) fail("fmi3SetInt32");
    if (enter(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) != fmi3OK || leave(c) != fmi3OK) fail("fmi3 initialization");
    if (o->load) {
        size_t size;
        char* bytes = read_file(o->load, &size);
        fmi3FMUState s = NULL;
        if (deserialize(c, (const fmi3Byte*)bytes, size, &s) != fmi3OK || set_state(c, s) != fmi3OK)
            fail("restoring the state");
        free_state(c, &s);
        free(bytes);
    }
    double values[kMaxValues];
    for (long k = 0; k < o->steps; ++k) {
        const double t = o->start + (double)k * o->step;
        fmi3Boolean event = fmi3False, terminate_now = fmi3False, early = fmi3False;
        fmi3Float64 last = 0.0;
        if (do_step(c, t, o->step, fmi3True, &event, &terminate_now, &early, &last) != fmi3OK) fail("fmi3DoStep");
        if (get_real(c, o->out, (size_t)o->n_out, values, (size_t)o->n_out) != fmi3OK) fail("fmi3GetFloat64");
        print_row(o->start + (double)(k + 1) * o->step, values, o->n_out);
    }
    if (o->save) {
        fmi3FMUState s = NULL;
        size_t size = 0;
        if (get_state(c, &s) != fmi3OK || state_size(c, s, &size) != fmi3OK) fail("fmi3GetFMUState");
        fmi3Byte* bytes = malloc(size);
        if (serialize(c, s, bytes, size) != fmi3OK) fail("fmi3SerializeFMUState");
        write_file(o->save, bytes, size);
        free(bytes);
        free_state(c, &s);
    }
    if (terminate(c) != fmi3OK) fail("fmi3Terminate");
    free_instance(c);
    return 0;
}

/* --- arguments --------------------------------------------------------------------------------------- */
static int usage(void) {
    fprintf(stderr, "usage: master 2|3 LIBRARY TOKEN STEP NSTEPS --out VR,VR,... [--real VR=X]... "
                    "[--int VR=N]... [--load FILE --start T] [--save FILE]\n");
    return 2;
}

int main(int argc, char** argv) {
    struct Options o;
    memset(&o, 0, sizeof o);
    if (argc < 6) return usage();
    o.fmi = atoi(argv[1]);
    o.library = argv[2];
    o.token = argv[3];
    o.step = parse_double(argv[4]);
    o.steps = strtol(argv[5], NULL, 10);
    for (int i = 6; i < argc; ++i) {
        if (strcmp(argv[i], "--log") == 0) {
            o.log = 1;
            continue;
        }
        if (i + 1 >= argc) return usage();
        const char* a = argv[i];
        char* v = argv[++i];
        if (strcmp(a, "--out") == 0) {
            for (char* p = strtok(v, ","); p && o.n_out < kMaxValues; p = strtok(NULL, ","))
                o.out[o.n_out++] = (unsigned)strtoul(p, NULL, 10);
        } else if (strcmp(a, "--real") == 0 && o.n_real < kMaxValues) {
            char* eq = strchr(v, '=');
            if (!eq) return usage();
            o.real_vr[o.n_real] = (unsigned)strtoul(v, NULL, 10);
            o.real_value[o.n_real++] = parse_double(eq + 1);
        } else if (strcmp(a, "--int") == 0 && o.n_int < kMaxValues) {
            char* eq = strchr(v, '=');
            if (!eq) return usage();
            o.int_vr[o.n_int] = (unsigned)strtoul(v, NULL, 10);
            o.int_value[o.n_int++] = atoi(eq + 1);
        } else if (strcmp(a, "--load") == 0) {
            o.load = v;
        } else if (strcmp(a, "--start") == 0) {
            o.start = parse_double(v);
        } else if (strcmp(a, "--save") == 0) {
            o.save = v;
        } else {
            return usage();
        }
    }
    if ((o.fmi != 2 && o.fmi != 3) || o.n_out == 0 || o.step <= 0.0) return usage();
    g_lib = open_library(o.library);
    if (!g_lib) {
        fprintf(stderr, "master: cannot load %s\n", o.library);
        return 1;
    }
    return o.fmi == 2 ? run2(&o) : run3(&o);
}
