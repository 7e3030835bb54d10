/* A small FMI 2.0 Co-Simulation FMU for the master's tests: one input and one output of every FMI 2 type,
 * a state, a terminate request at a set time and a Discard on a too-large step.
 *
 *   x' = gain * r_in (exact over a step: x += gain * r_in * h)   r_out = x
 *   i_out = i_in + number of steps      b_out = not b_in      s_out = s_in      e_out = e_in
 *   a step beyond terminate_at ends at terminate_at: Discard with fmi2Terminated = true
 *   a step longer than max_step: Discard with fmi2Terminated = false (nothing computed)
 *
 * The model description (and with it canHandleVariableCommunicationStepSize) is written by
 * tests/cosim/fmus/build.py; the FMI functions this model has no use for are generated stubs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

enum { R_IN = 1, R_OUT = 2, TERMINATE_AT = 3, MAX_STEP = 4, GAIN = 5, N_REAL = 6 };
enum { I_IN = 10, I_OUT = 11, E_IN = 40, E_OUT = 41, N_INT = 42 };
enum { B_IN = 20, B_OUT = 21, N_BOOL = 22 };
enum { S_IN = 30, S_OUT = 31, N_STRING = 32, STRING_SIZE = 256 };

typedef struct {
    fmi2CallbackFunctions cb;
    char name[64];
    fmi2Real r[N_REAL];
    fmi2Integer i[N_INT];
    fmi2Boolean b[N_BOOL];
    char s[N_STRING][STRING_SIZE];
    const char *s_ptr[N_STRING];
    fmi2Real time, last_successful_time;
    fmi2Integer steps;
    fmi2Boolean terminated;
} Model;

static void log_error(Model *m, const char *message) {
    if (m->cb.logger) m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logError", "%s", message);
}

static void update_outputs(Model *m) {
    m->i[I_OUT] = m->i[I_IN] + m->steps;
    m->b[B_OUT] = !m->b[B_IN];
    strcpy(m->s[S_OUT], m->s[S_IN]);
    m->i[E_OUT] = m->i[E_IN];
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)fmuGUID; (void)fmuResourceLocation; (void)visible; (void)loggingOn;
    if (fmuType != fmi2CoSimulation) return NULL;
    Model *m = calloc(1, sizeof(Model));
    if (!m) return NULL;
    m->cb = *functions;
    snprintf(m->name, sizeof m->name, "%s", instanceName ? instanceName : "types2");
    m->r[TERMINATE_AT] = 1e300;
    m->r[MAX_STEP] = 1e300;
    m->r[GAIN] = 2.0;
    m->i[E_IN] = 1;
    strcpy(m->s[S_IN], "start");
    update_outputs(m);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    (void)toleranceDefined; (void)tolerance; (void)stopTimeDefined; (void)stopTime;
    Model *m = c;
    m->time = m->last_successful_time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { update_outputs(c); return fmi2OK; }
fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2Reset(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]) {
    (void)c; (void)on; (void)n; (void)categories; return fmi2OK;
}

#define CHECK_VR(limit) \
    for (size_t k = 0; k < nvr; k++) if (vr[k] >= (limit)) { log_error(c, "unknown value reference"); return fmi2Error; }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    Model *m = c; CHECK_VR(N_REAL)
    for (size_t k = 0; k < nvr; k++) value[k] = m->r[vr[k]];
    return fmi2OK;
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Model *m = c; CHECK_VR(N_INT)
    for (size_t k = 0; k < nvr; k++) value[k] = m->i[vr[k]];
    return fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    Model *m = c; CHECK_VR(N_BOOL)
    for (size_t k = 0; k < nvr; k++) value[k] = m->b[vr[k]];
    return fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    Model *m = c; CHECK_VR(N_STRING)
    for (size_t k = 0; k < nvr; k++) value[k] = m->s[vr[k]];
    return fmi2OK;
}
fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    Model *m = c; CHECK_VR(N_REAL)
    for (size_t k = 0; k < nvr; k++) m->r[vr[k]] = value[k];
    return fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Model *m = c; CHECK_VR(N_INT)
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] == E_IN && (value[k] < 1 || value[k] > 3)) { log_error(c, "e_in must be 1, 2 or 3"); return fmi2Error; }
        m->i[vr[k]] = value[k];
    }
    return fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    Model *m = c; CHECK_VR(N_BOOL)
    for (size_t k = 0; k < nvr; k++) m->b[vr[k]] = value[k] ? fmi2True : fmi2False;
    return fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    Model *m = c; CHECK_VR(N_STRING)
    for (size_t k = 0; k < nvr; k++) snprintf(m->s[vr[k]], STRING_SIZE, "%s", value[k] ? value[k] : "");
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Model *m = c;
    if (h > m->r[MAX_STEP] * (1 + 1e-12)) {
        log_error(m, "step larger than max_step refused");
        m->last_successful_time = t;
        return fmi2Discard;
    }
    fmi2Real end = t + h;
    int stop = end > m->r[TERMINATE_AT] + 1e-12 * (1 + m->r[TERMINATE_AT]);
    if (stop) end = m->r[TERMINATE_AT];
    m->r[R_OUT] += m->r[GAIN] * m->r[R_IN] * (end - t);
    m->steps += 1;
    m->time = m->last_successful_time = end;
    update_outputs(m);
    if (stop) { m->terminated = fmi2True; return fmi2Discard; }
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    Model *m = c;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = m->last_successful_time;
    return fmi2OK;
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value) {
    Model *m = c;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = m->terminated;
    return fmi2OK;
}
