// FMI 2.0 Co-Simulation: the exported functions of fmi2Functions.h. Each converts its arguments and
// forwards to the version-neutral API (api.hpp), whose call names its row of allowed modes
// (call_modes.hpp); what is FMI 2's own here is the instantiation's callbacks and the Model Exchange
// functions this FMU does not provide.
#include <cstring>
#include <string>
#include <type_traits>

#include "fmi/api.hpp"
#include "fmi/importer_strings.hpp"
#include "fmi/runtime_cleanup.hpp"
#include "fmi2Functions.h"

namespace api = drillstring::fmu::api;
using drillstring::fmu::Status;

namespace {

static_assert(std::is_same_v<fmi2Integer, std::int32_t> && std::is_same_v<fmi2ValueReference, std::uint32_t> &&
                  std::is_same_v<fmi2Real, double>,
              "fmi2 types as the version-neutral API takes them");

// An enum-typed argument as the integer the caller passed: the bytes are copied, never read as the enum,
// because a value outside the enumerators (a careless or hostile importer) is undefined behaviour to load.
template <class Enum>
int raw_enum(const Enum& e) {
    static_assert(std::is_enum_v<Enum> && sizeof(Enum) == sizeof(int), "an FMI enum is passed as an int");
    int v;
    std::memcpy(&v, &e, sizeof v);
    return v;
}

fmi2Status to_fmi2(Status s) { return static_cast<fmi2Status>(static_cast<int>(s)); }

fmi2Status unsupported(fmi2Component c, const char* fn, const char* why) {
    return to_fmi2(api::unsupported(c, fn, why));
}

constexpr const char* kNoModelExchange = "this FMU is Co-Simulation only (no Model Exchange interface)";
constexpr const char* kNoPending = "no status of this kind: fmi2DoStep never returns fmi2Pending";

// The importer's logger: printf-style, so '%' in a message is doubled; told the instance's name.
struct Logger {
    fmi2CallbackFunctions cb{};
    std::string name;

    Logger(const fmi2CallbackFunctions* functions, fmi2String instance_name)
        : name(instance_name ? instance_name : "") {
        if (functions) cb = *functions;
    }
    drillstring::fmu::LogSink sink() const {
        if (!cb.logger) return {};
        return [cb = cb, name = name](Status status, const char* category, const std::string& message) {
            cb.logger(cb.componentEnvironment, name.c_str(), to_fmi2(status), category,
                      drillstring::fmu::escape_percent(message).c_str());
        };
    }
    void refuse(const std::string& why) const {
        if (cb.logger)
            cb.logger(cb.componentEnvironment, name.empty() ? "?" : name.c_str(), fmi2Error, "logStatusError",
                      drillstring::fmu::escape_percent("fmi2Instantiate: " + why).c_str());
    }
};

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return to_fmi2(api::set_debug_logging(DS_FMI_CALL(c, fmi2SetDebugLogging), loggingOn != fmi2False, nCategories,
                                          categories));
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    try {
        const Logger logger(functions, instanceName);
        const char* refusal = raw_enum(fmuType) != static_cast<int>(fmi2CoSimulation)
                                  ? "fmuType must be fmi2CoSimulation: this FMU has no Model Exchange interface"
                                  : nullptr;
        return api::instantiate({2, instanceName, "GUID", fmuGUID, refusal, "fmuResourceLocation",
                                 fmuResourceLocation, &drillstring::fmu::file_uri_to_path, loggingOn != fmi2False},
                                logger.sink(), [&](const std::string& why) { logger.refuse(why); });
    } catch (...) {  // out of memory before there was anything to log with
        return nullptr;
    }
}

void fmi2FreeInstance(fmi2Component c) { api::free_instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return to_fmi2(api::setup_experiment(DS_FMI_CALL(c, fmi2SetupExperiment),
                                         {toleranceDefined != fmi2False, tolerance, startTime,
                                          stopTimeDefined != fmi2False, stopTime}));
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return to_fmi2(api::enter_initialization_mode(DS_FMI_CALL(c, fmi2EnterInitializationMode)));
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return to_fmi2(api::exit_initialization_mode(DS_FMI_CALL(c, fmi2ExitInitializationMode)));
}

fmi2Status fmi2Terminate(fmi2Component c) { return to_fmi2(api::terminate(DS_FMI_CALL(c, fmi2Terminate))); }

fmi2Status fmi2Reset(fmi2Component c) { return to_fmi2(api::reset(DS_FMI_CALL(c, fmi2Reset))); }

// --- getters and setters (FMI 2 passes no number of values: one per value reference)
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return to_fmi2(api::get_float64(DS_FMI_CALL(c, fmi2GetReal), vr, nvr, value, nvr));
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return to_fmi2(api::get_int32(DS_FMI_CALL(c, fmi2GetInteger), vr, nvr, value, nvr));
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return to_fmi2(api::no_variable_of_type(DS_FMI_CALL(c, fmi2GetBoolean), vr, nvr, value, "Boolean"));
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return to_fmi2(api::get_string(DS_FMI_CALL(c, fmi2GetString), vr, nvr, value, nvr));
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return to_fmi2(api::set_float64(DS_FMI_CALL(c, fmi2SetReal), vr, nvr, value, nvr));
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    return to_fmi2(api::set_int32(DS_FMI_CALL(c, fmi2SetInteger), vr, nvr, value, nvr));
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    return to_fmi2(api::no_variable_of_type(DS_FMI_CALL(c, fmi2SetBoolean), vr, nvr, value, "Boolean"));
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return to_fmi2(api::set_string(DS_FMI_CALL(c, fmi2SetString), vr, nvr, value, nvr));
}

// --- FMU state
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return to_fmi2(api::get_fmu_state(DS_FMI_CALL(c, fmi2GetFMUstate), FMUstate));
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    return to_fmi2(api::set_fmu_state(DS_FMI_CALL(c, fmi2SetFMUstate), FMUstate));
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return to_fmi2(api::free_fmu_state(DS_FMI_CALL(c, fmi2FreeFMUstate), FMUstate));
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
    return to_fmi2(api::serialized_fmu_state_size(DS_FMI_CALL(c, fmi2SerializedFMUstateSize), FMUstate, size));
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    return to_fmi2(api::serialize_fmu_state(DS_FMI_CALL(c, fmi2SerializeFMUstate), FMUstate, serializedState, size));
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
    return to_fmi2(
        api::deserialize_fmu_state(DS_FMI_CALL(c, fmi2DeSerializeFMUstate), serializedState, size, FMUstate));
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return unsupported(c, "fmi2GetDirectionalDerivative",
                       "providesDirectionalDerivative is false (set-valued friction has no derivative at stick)");
}

// --- Model Exchange: not provided
fmi2Status fmi2EnterEventMode(fmi2Component c) {
    return unsupported(c, "fmi2EnterEventMode", kNoModelExchange);
}
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* eventInfo) {
    (void)eventInfo;
    return unsupported(c, "fmi2NewDiscreteStates", kNoModelExchange);
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return unsupported(c, "fmi2EnterContinuousTimeMode", kNoModelExchange);
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean* enterEventMode, fmi2Boolean* terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return unsupported(c, "fmi2CompletedIntegratorStep", kNoModelExchange);
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    (void)time;
    return unsupported(c, "fmi2SetTime", kNoModelExchange);
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return unsupported(c, "fmi2SetContinuousStates", kNoModelExchange);
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    (void)derivatives, (void)nx;
    return unsupported(c, "fmi2GetDerivatives", kNoModelExchange);
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators, (void)ni;
    return unsupported(c, "fmi2GetEventIndicators", kNoModelExchange);
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return unsupported(c, "fmi2GetContinuousStates", kNoModelExchange);
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)x_nominal, (void)nx;
    return unsupported(c, "fmi2GetNominalsOfContinuousStates", kNoModelExchange);
}

// --- Co-Simulation
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives",
                       "canInterpolateInputs is false: inputs are held over a step");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    return to_fmi2(api::do_step(DS_FMI_CALL(c, fmi2DoStep), currentCommunicationPoint, communicationStepSize,
                                noSetFMUStatePriorToCurrentPoint != fmi2False, nullptr));
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return unsupported(c, "fmi2CancelStep",
                       "canRunAsynchronuously is false: fmi2DoStep never returns fmi2Pending");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
    return to_fmi2(api::no_status(DS_FMI_CALL(c, fmi2GetStatus), raw_enum(s), value, kNoPending));
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    const int kind = raw_enum(s);
    return to_fmi2(api::status_last_successful_time(DS_FMI_CALL(c, fmi2GetRealStatus), kind,
                                                    kind == static_cast<int>(fmi2LastSuccessfulTime), value,
                                                    "only fmi2LastSuccessfulTime is a Real status"));
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
    return to_fmi2(
        api::no_status(DS_FMI_CALL(c, fmi2GetIntegerStatus), raw_enum(s), value, "FMI 2.0 defines no Integer status"));
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    const int kind = raw_enum(s);
    return to_fmi2(api::status_terminated(DS_FMI_CALL(c, fmi2GetBooleanStatus), kind,
                                          kind == static_cast<int>(fmi2Terminated), value,
                                          "only fmi2Terminated is a Boolean status"));
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
    return to_fmi2(api::no_status(DS_FMI_CALL(c, fmi2GetStringStatus), raw_enum(s), value, kNoPending));
}

}  // extern "C"
