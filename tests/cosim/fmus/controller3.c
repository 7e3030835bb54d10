/* A small FMI 3.0 Co-Simulation top-drive controller for the master's tests, with the variable types an
 * external controller FMU has: a Boolean enable, an Int32 mode and a Float32 output.
 *
 *   e = setpoint.speed - measured.speed
 *   enable false: motor_torque = 0 and the integral is reset
 *   mode 0 (P):   motor_torque = kp * e
 *   mode 1 (PI):  integral += e * h, then motor_torque = kp * e + ki * integral
 *
 * computed from the inputs at the start of each step and output (rounded to float32) after it.
 * The model description is written by tests/cosim/fmus/build.py. */
#include <stdlib.h>

#include "fmi3Functions.h"

enum { MEASURED_SPEED = 1, SETPOINT_SPEED = 2, KP = 3, KI = 4, ENABLE = 5, MODE = 6, MOTOR_TORQUE = 7, NVR = 8 };

typedef struct {
    fmi3LogMessageCallback log;
    fmi3InstanceEnvironment env;
    fmi3Float64 f64[NVR];
    fmi3Boolean enable;
    fmi3Int32 mode;
    fmi3Float32 motor_torque;
    fmi3Float64 integral;
} Model;

static fmi3Status fail(Model *m, const char *message) {
    if (m->log) m->log(m->env, fmi3Error, "logError", message);
    return fmi3Error;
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
    m->f64[KP] = 1.0;
    return m;
}

void fmi3FreeInstance(fmi3Instance inst) { free(inst); }
fmi3Status fmi3EnterInitializationMode(fmi3Instance inst, fmi3Boolean tolDefined, fmi3Float64 tol,
                                       fmi3Float64 startTime, fmi3Boolean stopDefined, fmi3Float64 stopTime) {
    (void)inst; (void)tolDefined; (void)tol; (void)startTime; (void)stopDefined; (void)stopTime;
    return fmi3OK;
}
fmi3Status fmi3ExitInitializationMode(fmi3Instance inst) { (void)inst; return fmi3OK; }
fmi3Status fmi3Terminate(fmi3Instance inst) { (void)inst; return fmi3OK; }

fmi3Status fmi3GetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "scalars only");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] > KI) return fail(m, "not a Float64 value reference");
        values[k] = m->f64[vr[k]];
    }
    return fmi3OK;
}
fmi3Status fmi3SetFloat64(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 values[],
                          size_t nValues) {
    Model *m = inst;
    if (nValues != nvr) return fail(m, "scalars only");
    for (size_t k = 0; k < nvr; k++) {
        if (vr[k] > KI || vr[k] < MEASURED_SPEED) return fail(m, "not a Float64 value reference");
        m->f64[vr[k]] = values[k];
    }
    return fmi3OK;
}
fmi3Status fmi3GetBoolean(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Boolean values[],
                          size_t nValues) {
    Model *m = inst;
    for (size_t k = 0; k < nvr && k < nValues; k++) {
        if (vr[k] != ENABLE) return fail(m, "not a Boolean value reference");
        values[k] = m->enable;
    }
    return fmi3OK;
}
fmi3Status fmi3SetBoolean(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Boolean values[],
                          size_t nValues) {
    Model *m = inst;
    for (size_t k = 0; k < nvr && k < nValues; k++) {
        if (vr[k] != ENABLE) return fail(m, "not a Boolean value reference");
        m->enable = values[k];
    }
    return fmi3OK;
}
fmi3Status fmi3GetInt32(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues) {
    Model *m = inst;
    for (size_t k = 0; k < nvr && k < nValues; k++) {
        if (vr[k] != MODE) return fail(m, "not an Int32 value reference");
        values[k] = m->mode;
    }
    return fmi3OK;
}
fmi3Status fmi3SetInt32(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
    Model *m = inst;
    for (size_t k = 0; k < nvr && k < nValues; k++) {
        if (vr[k] != MODE) return fail(m, "not an Int32 value reference");
        if (values[k] != 0 && values[k] != 1) return fail(m, "mode must be 0 (P) or 1 (PI)");
        m->mode = values[k];
    }
    return fmi3OK;
}
fmi3Status fmi3GetFloat32(fmi3Instance inst, const fmi3ValueReference vr[], size_t nvr, fmi3Float32 values[],
                          size_t nValues) {
    Model *m = inst;
    for (size_t k = 0; k < nvr && k < nValues; k++) {
        if (vr[k] != MOTOR_TORQUE) return fail(m, "not a Float32 value reference");
        values[k] = m->motor_torque;
    }
    return fmi3OK;
}

fmi3Status fmi3DoStep(fmi3Instance inst, fmi3Float64 t, fmi3Float64 h, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                      fmi3Float64 *lastSuccessfulTime) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Model *m = inst;
    fmi3Float64 e = m->f64[SETPOINT_SPEED] - m->f64[MEASURED_SPEED], u = 0.0;
    if (!m->enable) {
        m->integral = 0.0;
    } else if (m->mode == 1) {
        m->integral += e * h;
        u = m->f64[KP] * e + m->f64[KI] * m->integral;
    } else {
        u = m->f64[KP] * e;
    }
    m->motor_torque = (fmi3Float32)u;
    *eventHandlingNeeded = *terminateSimulation = *earlyReturn = fmi3False;
    *lastSuccessfulTime = t + h;
    return fmi3OK;
}
