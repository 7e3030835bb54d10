// FMI 3.0 Co-Simulation: every function of fmi3Functions.h is exported. Those the FMU supports convert
// their arguments and forward to the version-neutral API (api.hpp), whose call names its row of allowed
// modes (call_modes.hpp); those it does not (Model Exchange, Scheduled Execution, event mode, clocks,
// configuration mode, derivatives, intermediate update) log why and return fmi3Error (or NULL for the
// instantiation functions).
#include <string>
#include <type_traits>
#include <utility>

#include "fmi/api.hpp"
#include "fmi/importer_strings.hpp"
#include "fmi/runtime_cleanup.hpp"
#include "fmi3Functions.h"

namespace api = drillstring::fmu::api;
using drillstring::fmu::Status;

namespace {

static_assert(std::is_same_v<fmi3Int32, std::int32_t> && std::is_same_v<fmi3ValueReference, std::uint32_t> &&
                  std::is_same_v<fmi3Float64, double> && std::is_same_v<fmi3Boolean, bool>,
              "fmi3 types as the version-neutral API takes them");

fmi3Status to_fmi3(Status s) { return static_cast<fmi3Status>(static_cast<int>(s)); }

fmi3Status unsupported(fmi3Instance instance, const char* fn, const char* why) {
    return to_fmi3(api::unsupported(instance, fn, why));
}

// Logs why no instance was made (under logStatusError, with the function and the instance's name).
void refuse_instantiation(const char* fn, fmi3String instanceName, fmi3InstanceEnvironment env,
                          fmi3LogMessageCallback logMessage, const std::string& why) {
    if (!logMessage) return;
    try {
        const std::string m = std::string(fn) + ": instance '" + (instanceName ? instanceName : "?") + "': " + why;
        logMessage(env, fmi3Error, "logStatusError", m.c_str());
    } catch (...) {
    }
}

constexpr const char* kNoModelExchange = "this FMU is Co-Simulation only (no Model Exchange interface)";
constexpr const char* kNoScheduledExecution = "this FMU is Co-Simulation only (no Scheduled Execution interface)";
constexpr const char* kNoClocks = "this FMU has no clocks";
constexpr const char* kNoEventMode = "hasEventMode is false: this FMU has no event mode";

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    return to_fmi3(api::set_debug_logging(DS_FMI_CALL(instance, fmi3SetDebugLogging), loggingOn, nCategories,
                                          categories));
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    refuse_instantiation("fmi3InstantiateModelExchange", instanceName, instanceEnvironment, logMessage,
                         kNoModelExchange);
    return nullptr;
}

fmi3Instance fmi3InstantiateCoSimulation(fmi3String instanceName, fmi3String instantiationToken,
                                         fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                         fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
                                         const fmi3ValueReference requiredIntermediateVariables[],
                                         size_t nRequiredIntermediateVariables,
                                         fmi3InstanceEnvironment instanceEnvironment,
                                         fmi3LogMessageCallback logMessage,
                                         fmi3IntermediateUpdateCallback intermediateUpdate) {
    (void)visible, (void)earlyReturnAllowed, (void)requiredIntermediateVariables, (void)intermediateUpdate;
    const char* fn = "fmi3InstantiateCoSimulation";
    try {
        const char* refusal =
            eventModeUsed                       ? "eventModeUsed must be false: hasEventMode is false"
            : nRequiredIntermediateVariables > 0 ? "providesIntermediateUpdate is false: no intermediate variables"
                                                 : nullptr;
        drillstring::fmu::LogSink sink;
        if (logMessage)
            sink = [logMessage, instanceEnvironment](Status status, const char* category, const std::string& message) {
                logMessage(instanceEnvironment, to_fmi3(status), category, message.c_str());
            };
        return api::instantiate({3, instanceName, "instantiationToken", instantiationToken, refusal,
                                 "resourcePath", resourcePath, &drillstring::fmu::directory_path, loggingOn},
                                std::move(sink), [&](const std::string& why) {
                                    refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage, why);
                                });
    } catch (...) {  // out of memory before there was anything to log with
        return nullptr;
    }
}

fmi3Instance fmi3InstantiateScheduledExecution(fmi3String instanceName, fmi3String instantiationToken,
                                               fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                               fmi3InstanceEnvironment instanceEnvironment,
                                               fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
                                               fmi3LockPreemptionCallback lockPreemption,
                                               fmi3UnlockPreemptionCallback unlockPreemption) {
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn, (void)clockUpdate,
        (void)lockPreemption, (void)unlockPreemption;
    refuse_instantiation("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage,
                         kNoScheduledExecution);
    return nullptr;
}

void fmi3FreeInstance(fmi3Instance instance) { api::free_instance(instance); }

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    return to_fmi3(api::enter_initialization_mode(DS_FMI_CALL(instance, fmi3EnterInitializationMode),
                                                  {toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime}));
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    return to_fmi3(api::exit_initialization_mode(DS_FMI_CALL(instance, fmi3ExitInitializationMode)));
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterEventMode", kNoEventMode);
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    return to_fmi3(api::terminate(DS_FMI_CALL(instance, fmi3Terminate)));
}

fmi3Status fmi3Reset(fmi3Instance instance) { return to_fmi3(api::reset(DS_FMI_CALL(instance, fmi3Reset))); }

// --- getters and setters: Float64, Int32 and String have variables; any other type has none (an empty
// call is fine, a value reference an Error naming it).
fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    return to_fmi3(api::get_float64(DS_FMI_CALL(instance, fmi3GetFloat64), vr, nvr, values, nValues));
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues) {
    return to_fmi3(api::get_int32(DS_FMI_CALL(instance, fmi3GetInt32), vr, nvr, values, nValues));
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3String values[],
                         size_t nValues) {
    return to_fmi3(api::get_string(DS_FMI_CALL(instance, fmi3GetString), vr, nvr, values, nValues));
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    return to_fmi3(api::set_float64(DS_FMI_CALL(instance, fmi3SetFloat64), vr, nvr, values, nValues));
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
    return to_fmi3(api::set_int32(DS_FMI_CALL(instance, fmi3SetInt32), vr, nvr, values, nValues));
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3String values[],
                         size_t nValues) {
    return to_fmi3(api::set_string(DS_FMI_CALL(instance, fmi3SetString), vr, nvr, values, nValues));
}

// The types without variables, each a pair of a getter and a setter.
#define DS_NO_VARIABLES_OF(T, NAME)                                                                              \
    fmi3Status fmi3Get##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, T values[],      \
                             size_t nValues) {                                                                   \
        (void)nValues;                                                                                          \
        return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3Get##NAME), vr, nvr, values, #NAME)); \
    }                                                                                                            \
    fmi3Status fmi3Set##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const T values[], \
                             size_t nValues) {                                                                   \
        (void)nValues;                                                                                          \
        return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3Set##NAME), vr, nvr, values, #NAME)); \
    }
DS_NO_VARIABLES_OF(fmi3Float32, Float32)
DS_NO_VARIABLES_OF(fmi3Int8, Int8)
DS_NO_VARIABLES_OF(fmi3UInt8, UInt8)
DS_NO_VARIABLES_OF(fmi3Int16, Int16)
DS_NO_VARIABLES_OF(fmi3UInt16, UInt16)
DS_NO_VARIABLES_OF(fmi3UInt32, UInt32)
DS_NO_VARIABLES_OF(fmi3Int64, Int64)
DS_NO_VARIABLES_OF(fmi3UInt64, UInt64)
DS_NO_VARIABLES_OF(fmi3Boolean, Boolean)
#undef DS_NO_VARIABLES_OF

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)valueSizes, (void)nValues;
    return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3GetBinary), vr, nvr, values, "Binary"));
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)valueSizes, (void)nValues;
    return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3SetBinary), vr, nvr, values, "Binary"));
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3GetClock), vr, nvr, values, "Clock"));
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    return to_fmi3(api::no_variable_of_type(DS_FMI_CALL(instance, fmi3SetClock), vr, nvr, values, "Clock"));
}

// --- dependencies
fmi3Status fmi3GetNumberOfVariableDependencies(fmi3Instance instance, fmi3ValueReference valueReference,
                                               size_t* nDependencies) {
    (void)valueReference, (void)nDependencies;
    return unsupported(instance, "fmi3GetNumberOfVariableDependencies",
                       "providesPerElementDependencies is false (see ModelStructure in modelDescription.xml)");
}

fmi3Status fmi3GetVariableDependencies(fmi3Instance instance, fmi3ValueReference dependent,
                                       size_t elementIndicesOfDependent[], fmi3ValueReference independents[],
                                       size_t elementIndicesOfIndependents[], fmi3DependencyKind dependencyKinds[],
                                       size_t nDependencies) {
    (void)dependent, (void)elementIndicesOfDependent, (void)independents, (void)elementIndicesOfIndependents,
        (void)dependencyKinds, (void)nDependencies;
    return unsupported(instance, "fmi3GetVariableDependencies",
                       "providesPerElementDependencies is false (see ModelStructure in modelDescription.xml)");
}

// --- FMU state
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState* FMUState) {
    return to_fmi3(api::get_fmu_state(DS_FMI_CALL(instance, fmi3GetFMUState), FMUState));
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    return to_fmi3(api::set_fmu_state(DS_FMI_CALL(instance, fmi3SetFMUState), FMUState));
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* FMUState) {
    return to_fmi3(api::free_fmu_state(DS_FMI_CALL(instance, fmi3FreeFMUState), FMUState));
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t* size) {
    return to_fmi3(api::serialized_fmu_state_size(DS_FMI_CALL(instance, fmi3SerializedFMUStateSize), FMUState, size));
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    return to_fmi3(
        api::serialize_fmu_state(DS_FMI_CALL(instance, fmi3SerializeFMUState), FMUState, serializedState, size));
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState* FMUState) {
    return to_fmi3(
        api::deserialize_fmu_state(DS_FMI_CALL(instance, fmi3DeserializeFMUState), serializedState, size, FMUState));
}

// --- derivatives
fmi3Status fmi3GetDirectionalDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                        const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                        size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed, (void)sensitivity,
        (void)nSensitivity;
    return unsupported(instance, "fmi3GetDirectionalDerivative",
                       "providesDirectionalDerivatives is false (set-valued friction has no derivative at stick)");
}

fmi3Status fmi3GetAdjointDerivative(fmi3Instance instance, const fmi3ValueReference unknowns[], size_t nUnknowns,
                                    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[],
                                    size_t nSeed, fmi3Float64 sensitivity[], size_t nSensitivity) {
    (void)unknowns, (void)nUnknowns, (void)knowns, (void)nKnowns, (void)seed, (void)nSeed, (void)sensitivity,
        (void)nSensitivity;
    return unsupported(instance, "fmi3GetAdjointDerivative",
                       "providesAdjointDerivatives is false (set-valued friction has no derivative at stick)");
}

// --- configuration mode
fmi3Status fmi3EnterConfigurationMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterConfigurationMode", "this FMU has no structural parameters");
}
fmi3Status fmi3ExitConfigurationMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3ExitConfigurationMode", "this FMU has no structural parameters");
}

// --- clocks
fmi3Status fmi3GetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  fmi3Float64 intervals[], fmi3IntervalQualifier qualifiers[]) {
    (void)vr, (void)nvr, (void)intervals, (void)qualifiers;
    return unsupported(instance, "fmi3GetIntervalDecimal", kNoClocks);
}
fmi3Status fmi3GetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   fmi3UInt64 counters[], fmi3UInt64 resolutions[],
                                   fmi3IntervalQualifier qualifiers[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions, (void)qualifiers;
    return unsupported(instance, "fmi3GetIntervalFraction", kNoClocks);
}
fmi3Status fmi3GetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               fmi3Float64 shifts[]) {
    (void)vr, (void)nvr, (void)shifts;
    return unsupported(instance, "fmi3GetShiftDecimal", kNoClocks);
}
fmi3Status fmi3GetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                fmi3UInt64 counters[], fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(instance, "fmi3GetShiftFraction", kNoClocks);
}
fmi3Status fmi3SetIntervalDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                  const fmi3Float64 intervals[]) {
    (void)vr, (void)nvr, (void)intervals;
    return unsupported(instance, "fmi3SetIntervalDecimal", kNoClocks);
}
fmi3Status fmi3SetIntervalFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                   const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(instance, "fmi3SetIntervalFraction", kNoClocks);
}
fmi3Status fmi3SetShiftDecimal(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                               const fmi3Float64 shifts[]) {
    (void)vr, (void)nvr, (void)shifts;
    return unsupported(instance, "fmi3SetShiftDecimal", kNoClocks);
}
fmi3Status fmi3SetShiftFraction(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                const fmi3UInt64 counters[], const fmi3UInt64 resolutions[]) {
    (void)vr, (void)nvr, (void)counters, (void)resolutions;
    return unsupported(instance, "fmi3SetShiftFraction", kNoClocks);
}
fmi3Status fmi3EvaluateDiscreteStates(fmi3Instance instance) {
    return unsupported(instance, "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates is false");
}
fmi3Status fmi3UpdateDiscreteStates(fmi3Instance instance, fmi3Boolean* discreteStatesNeedUpdate,
                                    fmi3Boolean* terminateSimulation, fmi3Boolean* nominalsOfContinuousStatesChanged,
                                    fmi3Boolean* valuesOfContinuousStatesChanged, fmi3Boolean* nextEventTimeDefined,
                                    fmi3Float64* nextEventTime) {
    (void)discreteStatesNeedUpdate, (void)terminateSimulation, (void)nominalsOfContinuousStatesChanged,
        (void)valuesOfContinuousStatesChanged, (void)nextEventTimeDefined, (void)nextEventTime;
    return unsupported(instance, "fmi3UpdateDiscreteStates", kNoEventMode);
}

// --- Model Exchange: not provided
fmi3Status fmi3EnterContinuousTimeMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterContinuousTimeMode", kNoModelExchange);
}
fmi3Status fmi3CompletedIntegratorStep(fmi3Instance instance, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi3Boolean* enterEventMode, fmi3Boolean* terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return unsupported(instance, "fmi3CompletedIntegratorStep", kNoModelExchange);
}
fmi3Status fmi3SetTime(fmi3Instance instance, fmi3Float64 time) {
    (void)time;
    return unsupported(instance, "fmi3SetTime", kNoModelExchange);
}
fmi3Status fmi3SetContinuousStates(fmi3Instance instance, const fmi3Float64 continuousStates[],
                                   size_t nContinuousStates) {
    (void)continuousStates, (void)nContinuousStates;
    return unsupported(instance, "fmi3SetContinuousStates", kNoModelExchange);
}
fmi3Status fmi3GetContinuousStateDerivatives(fmi3Instance instance, fmi3Float64 derivatives[],
                                             size_t nContinuousStates) {
    (void)derivatives, (void)nContinuousStates;
    return unsupported(instance, "fmi3GetContinuousStateDerivatives", kNoModelExchange);
}
fmi3Status fmi3GetEventIndicators(fmi3Instance instance, fmi3Float64 eventIndicators[], size_t nEventIndicators) {
    (void)eventIndicators, (void)nEventIndicators;
    return unsupported(instance, "fmi3GetEventIndicators", kNoModelExchange);
}
fmi3Status fmi3GetContinuousStates(fmi3Instance instance, fmi3Float64 continuousStates[], size_t nContinuousStates) {
    (void)continuousStates, (void)nContinuousStates;
    return unsupported(instance, "fmi3GetContinuousStates", kNoModelExchange);
}
fmi3Status fmi3GetNominalsOfContinuousStates(fmi3Instance instance, fmi3Float64 nominals[], size_t nContinuousStates) {
    (void)nominals, (void)nContinuousStates;
    return unsupported(instance, "fmi3GetNominalsOfContinuousStates", kNoModelExchange);
}
fmi3Status fmi3GetNumberOfEventIndicators(fmi3Instance instance, size_t* nEventIndicators) {
    (void)nEventIndicators;
    return unsupported(instance, "fmi3GetNumberOfEventIndicators", kNoModelExchange);
}
fmi3Status fmi3GetNumberOfContinuousStates(fmi3Instance instance, size_t* nContinuousStates) {
    (void)nContinuousStates;
    return unsupported(instance, "fmi3GetNumberOfContinuousStates", kNoModelExchange);
}

// --- Co-Simulation
fmi3Status fmi3EnterStepMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterStepMode",
                       "Step Mode follows exitInitializationMode directly: this FMU has no event mode");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                                    const fmi3Int32 orders[], fmi3Float64 values[], size_t nValues) {
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return unsupported(instance, "fmi3GetOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint, fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint, fmi3Boolean* eventHandlingNeeded,
                      fmi3Boolean* terminateSimulation, fmi3Boolean* earlyReturn, fmi3Float64* lastSuccessfulTime) {
    const api::StepOutcome outcome{eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime};
    return to_fmi3(api::do_step(DS_FMI_CALL(instance, fmi3DoStep), currentCommunicationPoint, communicationStepSize,
                                noSetFMUStatePriorToCurrentPoint, &outcome));
}

// --- Scheduled Execution: not provided
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference, (void)activationTime;
    return unsupported(instance, "fmi3ActivateModelPartition",
                       kNoScheduledExecution);
}

}  // extern "C"
