/* A small FMI 3.0 Co-Simulation FMU for the master's tests: one input and one output of every FMI 3 type,
 * Float64 arrays (fixed dimensions and one sized by a structural parameter) and a terminate request.
 *
 *   x' = gain * f64_in (exact over a step)   f64_out = x        f32_out = 3 * f32_in (in float32)
 *   int32_out = int32_in + number of steps   every other <type>_out = <type>_in   bool_out = not bool_in
 *   arr_out[i][j] = (i + 1) * arr_in[j]  (2 x 3)          y[k] = (k + 1) * x  (k < n, n = 3)
 *   the step ending at or after terminate_at sets terminateSimulation
 *   a step over return_early_at ends there with earlyReturn (though the importer did not allow it)
 *
 * The model description is written by tests/cosim/fmus/build.py; the FMI functions this model has no use
 * for are generated stubs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"

enum {
    F64_IN = 1, F64_OUT = 2, TERMINATE_AT = 3, GAIN = 4, ARR_IN = 5, ARR_OUT = 6, Y = 7, RETURN_EARLY_AT = 8,
    F32_IN = 10, F32_OUT = 11, I8_IN = 12, I8_OUT = 13, U8_IN = 14, U8_OUT = 15, I16_IN = 16, I16_OUT = 17,
    U16_IN = 18, U16_OUT = 19, I32_IN = 20, I32_OUT = 21, U32_IN = 22, U32_OUT = 23, I64_IN = 24, I64_OUT = 25,
    U64_IN = 26, U64_OUT = 27, BOOL_IN = 28, BOOL_OUT = 29, STR_IN = 30, STR_OUT = 31, BIN_IN = 32, BIN_OUT = 33,
    ENUM_IN = 34, ENUM_OUT = 35, N = 40, NVR = 41
};
enum { N_ARR_IN = 3, N_ARR_OUT = 6, N_Y = 3, STRING_SIZE = 256, BINARY_SIZE = 64 };

typedef struct {
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
    fmi3Float64 f64[NVR];
    fmi3Float32 f32[NVR];
    fmi3Int8 i8[NVR]; fmi3UInt8 u8[NVR]; fmi3Int16 i16[NVR]; fmi3UInt16 u16[NVR];
    fmi3Int32 i32[NVR]; fmi3UInt32 u32[NVR]; fmi3Int64 i64[NVR]; fmi3UInt64 u64[NVR];
    fmi3Boolean b[NVR];
    char s[NVR][STRING_SIZE];
    fmi3Byte bin[NVR][BINARY_SIZE];
    size_t bin_size[NVR];
    fmi3Float64 arr_in[N_ARR_IN], arr_out[N_ARR_OUT], y[N_Y];
    fmi3Int32 steps;
} Model;

static fmi3Status fail(Model *m, const char *message) {
    if (m->log) m->log(m->env, fmi3Error, "logError", message);
    return fmi3Error;
}

static void update_outputs(Model *m) {
    m->f32[F32_OUT] = 3.0f * m->f32[F32_IN];
    m->i8[I8_OUT] = m->i8[I8_IN]; m->u8[U8_OUT] = m->u8[U8_IN];
    m->i16[I16_OUT] = m->i16[I16_IN]; m->u16[U16_OUT] = m->u16[U16_IN];
    m->i32[I32_OUT] = m->i32[I32_IN] + m->steps; m->u32[U32_OUT] = m->u32[U32_IN];
    m->i64[I64_OUT] = m->i64[I64_IN]; m->u64[U64_OUT] = m->u64[U64_IN];
    m->i64[ENUM_OUT] = m->i64[ENUM_IN];
    m->b[BOOL_OUT] = !m->b[BOOL_IN];
    strcpy(m->s[STR_OUT], m->s[STR_IN]);
    memcpy(m->bin[BIN_OUT], m->bin[BIN_IN], m->bin_size[BIN_IN]);
    m->bin_size[BIN_OUT] = m->bin_size[BIN_IN];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < N_ARR_IN; j++) m->arr_out[i * N_ARR_IN + j] = (i + 1) * m->arr_in[j];
    for (int k = 0; k < N_Y; k++) m->y[k] = (k + 1) * m->f64[F64_OUT];
}

const char *fmi3GetVersion(void) { return fmi3Version; }
fmi3Status fmi3SetDebugLogging(fmi3Instance inst, fmi3Boolean on, size_t n, const fmi3String categories[]) {
    (void)inst; (void)on; (void)n; (void)categories; return fmi3OK;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String token, fmi3String resources,
                                         fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
                                         fmi3Boolean earlyReturnAllowed, const fmi3ValueReference required[],
                                         size_t nRequired, fmi3InstanceEnvironment env,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)instanceName; (void)token; (void)resources; (void)visible; (void)loggingOn; (void)eventModeUsed;
    (void)earlyReturnAllowed; (void)required; (void)nRequired; (void)intermediateUpdate;
    Model *m = calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->log = logMessage;
    m->env = env;
    m->f64[TERMINATE_AT] = 1e300;
    m->f64[RETURN_EARLY_AT] = 1e300;
    m->f64[GAIN] = 2.0;
    m->u64[N] = N_Y;
    m->i64[ENUM_IN] = 1;
    strcpy(m->s[STR_IN], "start");
    update_outputs(m);
    return m;
}

void fmi3FreeInstance(fmi3Instance inst) { free(inst); }
fmi3Status fmi3EnterInitializationMode(fmi3Instance inst, fmi3Boolean tolDefined, fmi3Float64 tol,
                                       fmi3Float64 startTime, fmi3Boolean stopDefined, fmi3Float64 stopTime) {
    (void)inst; (void)tolDefined; (void)tol; (void)startTime; (void)stopDefined; (void)stopTime;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance inst) { update_outputs(inst); return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance inst) { (void)inst; return fmi3OK; }

/* scalar access of one numeric type: values[] holds one value per reference */
#define SCALARS(Type, field)                                                                                   \
    fmi3Status fmi3Get##Type(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,                    \
                             fmi3##Type values[], size_t nValues) {                                          \
        Model *m = inst;                                                                                      \
        if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");             \
        for (size_t k = 0; k < nvr; k++) {                                                                    \
            if (vr[k] >= NVR) return fail(m, "unknown value reference");                                     \
            values[k] = m->field[vr[k]];                                                                      \
        }                                                                                                     \
        return fmi3OK;                                                                                        \
    }                                                                                                         \
    fmi3Status fmi3Set##Type(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr,                    \
                             const fmi3##Type values[], size_t nValues) {                                    \
        Model *m = inst;                                                                                      \
        if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");             \
        for (size_t k = 0; k < nvr; k++) {                                                                    \
            if (vr[k] >= NVR) return fail(m, "unknown value reference");                                     \
            m->field[vr[k]] = values[k];                                                                      \
        }                                                                                                     \
        update_outputs(m);                                                                                    \
        return fmi3OK;                                                                                        \
    }

SCALARS(Float32, f32)
SCALARS(Int8, i8)
SCALARS(UInt8, u8)
SCALARS(Int16, i16)
SCALARS(UInt16, u16)
SCALARS(Int32, i32)
SCALARS(UInt32, u32)
SCALARS(UInt64, u64)
SCALARS(Boolean, b)

/* Int64 carries the Enumeration too: e_in must be one of its items 1..3 */
fmi3Status fmi3GetInt64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Int64 values[],
                        size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) return fail(m, "unknown value reference");
        values[k] = m->i64[vr[k]];
    }
    return fmi3OK;
}
fmi3Status fmi3SetInt64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Int64 values[],
                        size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) return fail(m, "unknown value reference");
        if (vr[k] == ENUM_IN && (values[k] < 1 || values[k] > 3)) return fail(m, "enum_in must be 1, 2 or 3");
        m->i64[vr[k]] = values[k];
    }
    update_outputs(m);
    return fmi3OK;
}

/* Float64 has the arrays: each reference takes as many values as its variable has elements */
static fmi3Float64 *float64_storage(Model *m, fmi3ValueReference vr, size_t *n) {
    switch (vr) {
    case ARR_IN: *n = N_ARR_IN; return m->arr_in;
    case ARR_OUT: *n = N_ARR_OUT; return m->arr_out;
    case Y: *n = N_Y; return m->y;
    default: *n = 1; return vr < NVR ? &m->f64[vr] : NULL;
    }
}
fmi3Status fmi3GetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    Model *m = inst;
    size_t j = 0, n;
    for (size_t k = 0; k < nvr; k++) {
        fmi3Float64 *p = float64_storage(m, vr[k], &n);
        if (!p) return fail(m, "unknown value reference");
        if (j + n > nValues) return fail(m, "too few values for the arrays asked for");
        memcpy(values + j, p, n * sizeof *p);
        j += n;
    }
    return j == nValues ? fmi3OK : fail(m, "more values than the variables have");
}
fmi3Status fmi3SetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
    Model *m = inst;
    size_t j = 0, n;
    for (size_t k = 0; k < nvr; k++) {
        fmi3Float64 *p = float64_storage(m, vr[k], &n);
        if (!p) return fail(m, "unknown value reference");
        if (j + n > nValues) return fail(m, "too few values for the arrays given");
        memcpy(p, values + j, n * sizeof *p);
        j += n;
    }
    update_outputs(m);
    return j == nValues ? fmi3OK : fail(m, "more values than the variables have");
}

fmi3Status fmi3GetString(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3String values[],
                         size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) return fail(m, "unknown value reference");
        values[k] = m->s[vr[k]];
    }
    return fmi3OK;
}
fmi3Status fmi3SetString(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3String values[],
                         size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) return fail(m, "unknown value reference");
        snprintf(m->s[vr[k]], STRING_SIZE, "%s", values[k] ? values[k] : "");
    }
    update_outputs(m);
    return fmi3OK;
}
fmi3Status fmi3GetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, size_t sizes[],
                         fmi3Binary values[], size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR) return fail(m, "unknown value reference");
        values[k] = m->bin[vr[k]];
        sizes[k] = m->bin_size[vr[k]];
    }
    return fmi3OK;
}
fmi3Status fmi3SetBinary(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[],
                         const fmi3Binary values[], size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "nValues must equal nValueReferences for scalars");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] >= NVR || sizes[k] > BINARY_SIZE) return fail(m, "unknown value reference or value too long");
        memcpy(m->bin[vr[k]], values[k], sizes[k]);
        m->bin_size[vr[k]] = sizes[k];
    }
    update_outputs(m);
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance inst, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Model *m = inst;
    fmi3Float64 end = t + h;
    *earlyReturn = t < m->f64[RETURN_EARLY_AT] && m->f64[RETURN_EARLY_AT] < end;
    if (*earlyReturn) end = m->f64[RETURN_EARLY_AT];
    m->f64[F64_OUT] += m->f64[GAIN] * m->f64[F64_IN] * (end - t);
    m->steps += 1;
    update_outputs(m);
    *eventHandlingNeeded = fmi3False;
    *lastSuccessfulTime = end;
    *terminateSimulation = t + h >= m->f64[TERMINATE_AT] - 1e-12 * (1 + m->f64[TERMINATE_AT]);
    return fmi3OK;
}
