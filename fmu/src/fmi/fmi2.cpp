// FMI 2.0 Co-Simulation API over drillstring::fmu::Instance. No physics here: each function checks the
// instance's mode (the allowed modes are listed per function), converts arguments and calls the
// instance; every failure is logged with its reason and returns fmi2Error (see glue.hpp).
#include <cstring>
#include <memory>
#include <string>

#include "fmi2Functions.h"
#include "fmi/call_guard.hpp"
#include "fmi/importer_strings.hpp"
#include "models/selected_model.hpp"

using drillstring::fmu::FmuError;
using Instance = drillstring::fmu::ModelInstance;  // DrillString or TopDriveController (model.hpp)
using drillstring::fmu::Mode;
using drillstring::fmu::Status;
namespace glue = drillstring::fmu::glue;
namespace fmu = drillstring::fmu;

namespace {

constexpr unsigned kInstantiated = glue::mask(Mode::Instantiated);
constexpr unsigned kInit = glue::mask(Mode::Initialization);
constexpr unsigned kStep = glue::mask(Mode::Step);
constexpr unsigned kTerminated = glue::mask(Mode::Terminated);
constexpr unsigned kError = glue::mask(Mode::Error);
constexpr unsigned kAny = glue::kAnyMode;

// Allowed modes per function (FMI 2.0.4, state machine of a Co-Simulation slave).
constexpr unsigned kSetupExperiment = kInstantiated;
constexpr unsigned kEnterInit = kInstantiated;
constexpr unsigned kExitInit = kInit;
constexpr unsigned kTerminate = kStep;
constexpr unsigned kGet = kInit | kStep | kTerminated | kError;
constexpr unsigned kSet = kInstantiated | kInit | kStep;  // per variable: parameters only before exitInit
constexpr unsigned kGetState = kInstantiated | kInit | kStep | kTerminated;
constexpr unsigned kSetState = kInstantiated | kInit | kStep | kTerminated | kError;
constexpr unsigned kDoStep = kStep;
constexpr unsigned kStatus = kStep | kTerminated | kError;

Instance* as_instance(fmi2Component c) { return static_cast<Instance*>(c); }
fmi2Status to_fmi2(Status s) { return static_cast<fmi2Status>(static_cast<int>(s)); }

template <class Body>
fmi2Status call(fmi2Component c, const char* fn, unsigned allowed, Body&& body) {
    return to_fmi2(glue::guarded(as_instance(c), fn, allowed, std::forward<Body>(body)));
}

void require(bool ok, const char* what) {
    if (!ok) throw FmuError(std::string(what) + " must not be NULL");
}

fmi2Status model_exchange_only(fmi2Component c, const char* fn) {
    return to_fmi2(glue::unsupported(as_instance(c), fn,
                                     "this FMU is Co-Simulation only (no Model Exchange interface)"));
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[]) {
    return call(c, "fmi2SetDebugLogging", kAny, [&](Instance& i) {
        const Status s = i.set_debug_logging(loggingOn != fmi2False, nCategories, categories);
        glue::trace(i, "fmi2SetDebugLogging(loggingOn=%d, nCategories=%zu)", loggingOn, nCategories);
        return s;
    });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn) {
    (void)visible;
    fmi2CallbackFunctions cb{};
    if (functions) cb = *functions;
    const std::string name = instanceName ? instanceName : "";
    auto fail = [&](const std::string& message) -> fmi2Component {
        if (cb.logger) {
            const std::string m = fmu::escape_percent("fmi2Instantiate: " + message);
            cb.logger(cb.componentEnvironment, name.empty() ? "?" : name.c_str(), fmi2Error, "logStatusError",
                      m.c_str());
        }
        return nullptr;
    };
    try {
        if (name.empty()) return fail("instanceName must be a non-empty string");
        if (fmuType != fmi2CoSimulation)
            return fail("fmuType must be fmi2CoSimulation: this FMU has no Model Exchange interface");
        const std::string token = fmu::model_instantiation_token();
        if (!fmuGUID || token != fmuGUID)
            return fail(std::string("GUID '") + (fmuGUID ? fmuGUID : "(null)") + "' does not match this FMU's '" +
                        token + "' (a modelDescription.xml from another build?)");
        const std::string resources = fmu::file_uri_to_path(fmuResourceLocation);
        fmu::LogSink sink;
        if (cb.logger) {
            sink = [cb, name](Status status, const char* category, const std::string& message) {
                const std::string m = fmu::escape_percent(message);
                cb.logger(cb.componentEnvironment, name.c_str(), static_cast<fmi2Status>(static_cast<int>(status)),
                          category, m.c_str());
            };
        }
        auto inst = std::make_unique<Instance>(2, name, resources, loggingOn != fmi2False, std::move(sink));
        if (fmuResourceLocation && *fmuResourceLocation && resources.empty())
            inst->log(fmu::kLogEvents, Status::OK,
                      std::string("fmuResourceLocation '") + fmuResourceLocation +
                          "' is not a local file URI: a relative case.file cannot be resolved");
        inst->log(fmu::kLogEvents, Status::OK,
                  "instantiated (FMI 2.0 Co-Simulation), resources: " + (resources.empty() ? "(none)" : resources));
        return inst.release();
    } catch (const std::exception& e) {
        return fail(e.what());
    } catch (...) {
        return fail("unknown error");
    }
}

void fmi2FreeInstance(fmi2Component c) {
    if (!c) return;
    try {
        as_instance(c)->log(fmu::kLogEvents, Status::OK, "freed");
    } catch (...) {
    }
    delete as_instance(c);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    return call(c, "fmi2SetupExperiment", kSetupExperiment, [&](Instance& i) {
        glue::trace(i, "fmi2SetupExperiment(toleranceDefined=%d, tolerance=%.17g, startTime=%.17g, "
                       "stopTimeDefined=%d, stopTime=%.17g)",
                    toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
        // The solver is exact on its grid: there is no tolerance to use.
        i.setup_experiment(startTime, stopTimeDefined != fmi2False, stopTime);
        return Status::OK;
    });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    return call(c, "fmi2EnterInitializationMode", kEnterInit, [&](Instance& i) {
        glue::trace(i, "fmi2EnterInitializationMode()");
        i.enter_initialization();
        return Status::OK;
    });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    return call(c, "fmi2ExitInitializationMode", kExitInit, [&](Instance& i) {
        glue::trace(i, "fmi2ExitInitializationMode()");
        i.exit_initialization();
        return Status::OK;
    });
}

fmi2Status fmi2Terminate(fmi2Component c) {
    return call(c, "fmi2Terminate", kTerminate, [&](Instance& i) {
        glue::trace(i, "fmi2Terminate()");
        i.terminate();
        i.log(fmu::kLogEvents, Status::OK, "terminated");
        return Status::OK;
    });
}

fmi2Status fmi2Reset(fmi2Component c) {
    return call(c, "fmi2Reset", kAny, [&](Instance& i) {
        glue::trace(i, "fmi2Reset()");
        i.reset();
        i.log(fmu::kLogEvents, Status::OK, "reset");
        return Status::OK;
    });
}

// --- getters and setters
fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
    return call(c, "fmi2GetReal", kGet, [&](Instance& i) {
        glue::trace(i, "fmi2GetReal(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) value[k] = i.get_float(vr[k]);
        return Status::OK;
    });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    return call(c, "fmi2GetInteger", kGet, [&](Instance& i) {
        glue::trace(i, "fmi2GetInteger(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) value[k] = static_cast<fmi2Integer>(i.get_integer(vr[k]));
        return Status::OK;
    });
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
    return call(c, "fmi2GetBoolean", kGet, [&](Instance& i) {
        glue::trace(i, "fmi2GetBoolean(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        const auto r = i.lookup(vr[0]);
        throw FmuError("value reference " + std::to_string(vr[0]) + " (" + r.name() +
                       ") is not a variable of type Boolean (this FMU has none)");
        return Status::Error;
    });
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
    return call(c, "fmi2GetString", kGet, [&](Instance& i) {
        glue::trace(i, "fmi2GetString(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) value[k] = i.get_string(vr[k]).c_str();
        return Status::OK;
    });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
    return call(c, "fmi2SetReal", kSet, [&](Instance& i) {
        glue::trace(i, "fmi2SetReal(nvr=%zu%s%.17g)", nvr, nvr ? ", value[0]=" : "", nvr && value ? value[0] : 0.0);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) i.set_float(vr[k], value[k]);
        return Status::OK;
    });
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    return call(c, "fmi2SetInteger", kSet, [&](Instance& i) {
        glue::trace(i, "fmi2SetInteger(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) i.set_integer(vr[k], value[k]);
        return Status::OK;
    });
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
    return call(c, "fmi2SetBoolean", kSet, [&](Instance& i) {
        glue::trace(i, "fmi2SetBoolean(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        const auto r = i.lookup(vr[0]);
        throw FmuError("value reference " + std::to_string(vr[0]) + " (" + r.name() +
                       ") is not a variable of type Boolean (this FMU has none)");
        return Status::Error;
    });
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
    return call(c, "fmi2SetString", kSet, [&](Instance& i) {
        glue::trace(i, "fmi2SetString(nvr=%zu)", nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "vr");
        require(value, "value");
        for (size_t k = 0; k < nvr; ++k) i.set_string(vr[k], value[k]);
        return Status::OK;
    });
}

// --- FMU state
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return call(c, "fmi2GetFMUstate", kGetState, [&](Instance& i) {
        glue::trace(i, "fmi2GetFMUstate()");
        require(FMUstate, "FMUstate");
        auto snap = i.get_state();
        if (*FMUstate) {
            Instance::replace_state(*static_cast<Instance::Snapshot*>(*FMUstate), std::move(snap));
        } else {
            *FMUstate = snap.release();
        }
        return Status::OK;
    });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    return call(c, "fmi2SetFMUstate", kSetState, [&](Instance& i) {
        glue::trace(i, "fmi2SetFMUstate()");
        require(FMUstate, "FMUstate");
        i.set_state(*static_cast<const Instance::Snapshot*>(FMUstate));
        return Status::OK;
    });
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate) {
    return call(c, "fmi2FreeFMUstate", kAny, [&](Instance& i) {
        glue::trace(i, "fmi2FreeFMUstate()");
        if (!FMUstate || !*FMUstate) return Status::OK;  // ignored, as the standard says
        Instance::free_state(static_cast<Instance::Snapshot*>(*FMUstate));
        *FMUstate = nullptr;
        return Status::OK;
    });
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size) {
    return call(c, "fmi2SerializedFMUstateSize", kAny, [&](Instance& i) {
        glue::trace(i, "fmi2SerializedFMUstateSize()");
        require(FMUstate, "FMUstate");
        require(size, "size");
        *size = i.serialize(*static_cast<const Instance::Snapshot*>(FMUstate)).size();
        return Status::OK;
    });
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serializedState[], size_t size) {
    return call(c, "fmi2SerializeFMUstate", kAny, [&](Instance& i) {
        glue::trace(i, "fmi2SerializeFMUstate(size=%zu)", size);
        require(FMUstate, "FMUstate");
        require(serializedState, "serializedState");
        const auto bytes = i.serialize(*static_cast<const Instance::Snapshot*>(FMUstate));
        if (size < bytes.size())
            throw FmuError("size = " + std::to_string(size) + " is smaller than the serialized state (" +
                           std::to_string(bytes.size()) + " bytes, see fmi2SerializedFMUstateSize)");
        std::memcpy(serializedState, bytes.data(), bytes.size());
        return Status::OK;
    });
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[], size_t size,
                                   fmi2FMUstate* FMUstate) {
    return call(c, "fmi2DeSerializeFMUstate", kAny, [&](Instance& i) {
        glue::trace(i, "fmi2DeSerializeFMUstate(size=%zu)", size);
        require(serializedState, "serializedState");
        require(FMUstate, "FMUstate");
        auto snap = i.deserialize(reinterpret_cast<const std::uint8_t*>(serializedState), size);
        if (*FMUstate) {
            Instance::replace_state(*static_cast<Instance::Snapshot*>(*FMUstate), std::move(snap));
        } else {
            *FMUstate = snap.release();
        }
        return Status::OK;
    });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[], size_t nUnknown,
                                        const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[]) {
    (void)vUnknown_ref, (void)nUnknown, (void)vKnown_ref, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return to_fmi2(glue::unsupported(as_instance(c), "fmi2GetDirectionalDerivative",
                                     "providesDirectionalDerivative is false (set-valued friction has no "
                                     "derivative at stick)"));
}

// --- Model Exchange: not provided
fmi2Status fmi2EnterEventMode(fmi2Component c) { return model_exchange_only(c, "fmi2EnterEventMode"); }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* eventInfo) {
    (void)eventInfo;
    return model_exchange_only(c, "fmi2NewDiscreteStates");
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
    return model_exchange_only(c, "fmi2EnterContinuousTimeMode");
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean* enterEventMode, fmi2Boolean* terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return model_exchange_only(c, "fmi2CompletedIntegratorStep");
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
    (void)time;
    return model_exchange_only(c, "fmi2SetTime");
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return model_exchange_only(c, "fmi2SetContinuousStates");
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx) {
    (void)derivatives, (void)nx;
    return model_exchange_only(c, "fmi2GetDerivatives");
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni) {
    (void)eventIndicators, (void)ni;
    return model_exchange_only(c, "fmi2GetEventIndicators");
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx) {
    (void)x, (void)nx;
    return model_exchange_only(c, "fmi2GetContinuousStates");
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx) {
    (void)x_nominal, (void)nx;
    return model_exchange_only(c, "fmi2GetNominalsOfContinuousStates");
}

// --- Co-Simulation
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return to_fmi2(glue::unsupported(as_instance(c), "fmi2SetRealInputDerivatives",
                                     "canInterpolateInputs is false: inputs are held over a step"));
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)vr, (void)nvr, (void)order, (void)value;
    return to_fmi2(glue::unsupported(as_instance(c), "fmi2GetRealOutputDerivatives",
                                     "maxOutputDerivativeOrder is 0"));
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    return call(c, "fmi2DoStep", kDoStep, [&](Instance& i) {
        glue::trace(i, "fmi2DoStep(currentCommunicationPoint=%.17g, communicationStepSize=%.17g, "
                       "noSetFMUStatePriorToCurrentPoint=%d)",
                    currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint);
        i.do_step(currentCommunicationPoint, communicationStepSize);
        return Status::OK;
    });
}

fmi2Status fmi2CancelStep(fmi2Component c) {
    return to_fmi2(glue::unsupported(as_instance(c), "fmi2CancelStep",
                                     "canRunAsynchronuously is false: fmi2DoStep never returns fmi2Pending"));
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value) {
    return call(c, "fmi2GetStatus", kStatus, [&](Instance& i) {
        glue::trace(i, "fmi2GetStatus(s=%d)", static_cast<int>(s));
        require(value, "value");
        i.log(fmu::kLogStatusWarning, Status::Discard,
              "fmi2GetStatus: no status of this kind: fmi2DoStep never returns fmi2Pending");
        return Status::Discard;
    });
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
    return call(c, "fmi2GetRealStatus", kStatus, [&](Instance& i) {
        glue::trace(i, "fmi2GetRealStatus(s=%d)", static_cast<int>(s));
        require(value, "value");
        if (s != fmi2LastSuccessfulTime) {
            i.log(fmu::kLogStatusWarning, Status::Discard,
                  "fmi2GetRealStatus: only fmi2LastSuccessfulTime is a Real status");
            return Status::Discard;
        }
        *value = i.time();
        return Status::OK;
    });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value) {
    return call(c, "fmi2GetIntegerStatus", kStatus, [&](Instance& i) {
        glue::trace(i, "fmi2GetIntegerStatus(s=%d)", static_cast<int>(s));
        require(value, "value");
        i.log(fmu::kLogStatusWarning, Status::Discard, "fmi2GetIntegerStatus: FMI 2.0 defines no Integer status");
        return Status::Discard;
    });
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
    return call(c, "fmi2GetBooleanStatus", kStatus, [&](Instance& i) {
        glue::trace(i, "fmi2GetBooleanStatus(s=%d)", static_cast<int>(s));
        require(value, "value");
        if (s != fmi2Terminated) {
            i.log(fmu::kLogStatusWarning, Status::Discard,
                  "fmi2GetBooleanStatus: only fmi2Terminated is a Boolean status");
            return Status::Discard;
        }
        *value = fmi2False;  // the FMU never asks to end the simulation
        return Status::OK;
    });
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value) {
    return call(c, "fmi2GetStringStatus", kStatus, [&](Instance& i) {
        glue::trace(i, "fmi2GetStringStatus(s=%d)", static_cast<int>(s));
        require(value, "value");
        i.log(fmu::kLogStatusWarning, Status::Discard,
              "fmi2GetStringStatus: no status of this kind: fmi2DoStep never returns fmi2Pending");
        return Status::Discard;
    });
}

}  // extern "C"
