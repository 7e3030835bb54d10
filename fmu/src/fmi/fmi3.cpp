// FMI 3.0 Co-Simulation API over drillstring::fmu::Instance. Every function of fmi3Functions.h is
// exported; those this FMU does not support (Model Exchange, Scheduled Execution, event mode, clocks,
// configuration mode, derivatives, intermediate update) log why and return fmi3Error (or NULL for the
// instantiation functions). No physics here (see instance.hpp).
#include <cstring>
#include <memory>
#include <string>

#include "fmi3Functions.h"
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

// Allowed modes per function (FMI 3.0, state machine of a Co-Simulation FMU without event mode).
constexpr unsigned kEnterInit = kInstantiated;
constexpr unsigned kExitInit = kInit;
constexpr unsigned kTerminate = kStep;
// In Instantiated only parameters and inputs can be read (Instance refuses outputs there).
constexpr unsigned kGet = kInstantiated | kInit | kStep | kTerminated | kError;
constexpr unsigned kSet = kInstantiated | kInit | kStep;  // per variable: parameters only before exitInit
constexpr unsigned kGetState = kInstantiated | kInit | kStep | kTerminated;
constexpr unsigned kSetState = kInstantiated | kInit | kStep | kTerminated | kError;
constexpr unsigned kDoStep = kStep;

Instance* as_instance(fmi3Instance c) { return static_cast<Instance*>(c); }
fmi3Status to_fmi3(Status s) { return static_cast<fmi3Status>(static_cast<int>(s)); }

template <class Body>
fmi3Status call(fmi3Instance c, const char* fn, unsigned allowed, Body&& body) {
    return to_fmi3(glue::guarded(as_instance(c), fn, allowed, std::forward<Body>(body)));
}

fmi3Status unsupported(fmi3Instance c, const char* fn, const char* why) {
    return to_fmi3(glue::unsupported(as_instance(c), fn, why));
}

void require(bool ok, const char* what) {
    if (!ok) throw FmuError(std::string(what) + " must not be NULL");
}

void check_counts(size_t nvr, size_t nValues) {
    if (nValues != nvr)
        throw FmuError("nValues = " + std::to_string(nValues) + " but nValueReferences = " + std::to_string(nvr) +
                       " (every variable of this FMU is a scalar)");
}

// Get/Set of a type the FMU has no variable of: an empty call is fine, any reference is an error.
fmi3Status no_variable_of_type(fmi3Instance c, const char* fn, unsigned allowed, const fmi3ValueReference vr[],
                               size_t nvr, const char* type) {
    return call(c, fn, allowed, [&](Instance& i) {
        glue::trace(i, "%s(nValueReferences=%zu)", fn, nvr);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        const auto r = i.lookup(vr[0]);
        throw FmuError("value reference " + std::to_string(vr[0]) + " (" + r.name() + ") is not a variable of type " +
                       type + " (this FMU has none)");
        return Status::Error;
    });
}

fmi3Instance refuse_instantiation(const char* fn, fmi3String instanceName, fmi3InstanceEnvironment env,
                                  fmi3LogMessageCallback logMessage, const char* why) {
    if (logMessage) {
        try {
            const std::string m = std::string(fn) + ": instance '" + (instanceName ? instanceName : "?") + "': " + why;
            logMessage(env, fmi3Error, "logStatusError", m.c_str());
        } catch (...) {
        }
    }
    return nullptr;
}

constexpr const char* kNoModelExchange = "this FMU is Co-Simulation only (no Model Exchange interface)";
constexpr const char* kNoClocks = "this FMU has no clocks";
constexpr const char* kNoEventMode = "hasEventMode is false: this FMU has no event mode";

}  // namespace

extern "C" {

const char* fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[]) {
    return call(instance, "fmi3SetDebugLogging", kAny, [&](Instance& i) {
        const Status s = i.set_debug_logging(loggingOn, nCategories, categories);
        glue::trace(i, "fmi3SetDebugLogging(loggingOn=%d, nCategories=%zu)", static_cast<int>(loggingOn), nCategories);
        return s;
    });
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName, fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible, fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage) {
    (void)instantiationToken, (void)resourcePath, (void)visible, (void)loggingOn;
    return refuse_instantiation("fmi3InstantiateModelExchange", instanceName, instanceEnvironment, logMessage,
                                kNoModelExchange);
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
    const std::string name = instanceName ? instanceName : "";
    try {
        if (name.empty())
            return refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage,
                                        "instanceName must be a non-empty string");
        const std::string token = fmu::model_instantiation_token();
        if (!instantiationToken || token != instantiationToken)
            return refuse_instantiation(
                fn, instanceName, instanceEnvironment, logMessage,
                (std::string("instantiationToken '") + (instantiationToken ? instantiationToken : "(null)") +
                 "' does not match this FMU's '" + token + "' (a modelDescription.xml from another build?)")
                    .c_str());
        if (eventModeUsed)
            return refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage,
                                        "eventModeUsed must be false: hasEventMode is false");
        if (nRequiredIntermediateVariables > 0)
            return refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage,
                                        "providesIntermediateUpdate is false: no intermediate variables");
        fmu::LogSink sink;
        if (logMessage) {
            sink = [logMessage, instanceEnvironment](Status status, const char* category, const std::string& message) {
                logMessage(instanceEnvironment, static_cast<fmi3Status>(static_cast<int>(status)), category,
                           message.c_str());
            };
        }
        const std::string resources = fmu::directory_path(resourcePath);
        auto inst = std::make_unique<Instance>(3, name, resources, loggingOn, std::move(sink));
        inst->log(fmu::kLogEvents, Status::OK,
                  "instantiated (FMI 3.0 Co-Simulation), resources: " + (resources.empty() ? "(none)" : resources));
        return inst.release();
    } catch (const std::exception& e) {
        return refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage, e.what());
    } catch (...) {
        return refuse_instantiation(fn, instanceName, instanceEnvironment, logMessage, "unknown error");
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
    return refuse_instantiation("fmi3InstantiateScheduledExecution", instanceName, instanceEnvironment, logMessage,
                                "this FMU is Co-Simulation only (no Scheduled Execution interface)");
}

void fmi3FreeInstance(fmi3Instance instance) {
    if (!instance) return;
    try {
        as_instance(instance)->log(fmu::kLogEvents, Status::OK, "freed");
    } catch (...) {
    }
    delete as_instance(instance);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    return call(instance, "fmi3EnterInitializationMode", kEnterInit, [&](Instance& i) {
        glue::trace(i, "fmi3EnterInitializationMode(toleranceDefined=%d, tolerance=%.17g, startTime=%.17g, "
                       "stopTimeDefined=%d, stopTime=%.17g)",
                    static_cast<int>(toleranceDefined), tolerance, startTime, static_cast<int>(stopTimeDefined),
                    stopTime);
        // The solver is exact on its grid: there is no tolerance to use.
        i.setup_experiment(startTime, stopTimeDefined, stopTime);
        i.enter_initialization();
        return Status::OK;
    });
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance) {
    return call(instance, "fmi3ExitInitializationMode", kExitInit, [&](Instance& i) {
        glue::trace(i, "fmi3ExitInitializationMode()");
        i.exit_initialization();
        return Status::OK;
    });
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance) {
    return unsupported(instance, "fmi3EnterEventMode", kNoEventMode);
}

fmi3Status fmi3Terminate(fmi3Instance instance) {
    return call(instance, "fmi3Terminate", kTerminate, [&](Instance& i) {
        glue::trace(i, "fmi3Terminate()");
        i.terminate();
        i.log(fmu::kLogEvents, Status::OK, "terminated");
        return Status::OK;
    });
}

fmi3Status fmi3Reset(fmi3Instance instance) {
    return call(instance, "fmi3Reset", kAny, [&](Instance& i) {
        glue::trace(i, "fmi3Reset()");
        i.reset();
        i.log(fmu::kLogEvents, Status::OK, "reset");
        return Status::OK;
    });
}

// --- getters
fmi3Status fmi3GetFloat32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float32 values[],
                          size_t nValues) {
    (void)values, (void)nValues;
    return no_variable_of_type(instance, "fmi3GetFloat32", kGet, vr, nvr, "Float32");
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 values[],
                          size_t nValues) {
    return call(instance, "fmi3GetFloat64", kGet, [&](Instance& i) {
        glue::trace(i, "fmi3GetFloat64(nValueReferences=%zu)", nvr);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) values[k] = i.get_float(vr[k]);
        return Status::OK;
    });
}

#define DS_NO_GET(T, NAME)                                                                                       \
    fmi3Status fmi3Get##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, T values[],      \
                             size_t nValues) {                                                                   \
        (void)values, (void)nValues;                                                                            \
        return no_variable_of_type(instance, "fmi3Get" #NAME, kGet, vr, nvr, #NAME);                            \
    }
DS_NO_GET(fmi3Int8, Int8)
DS_NO_GET(fmi3UInt8, UInt8)
DS_NO_GET(fmi3Int16, Int16)
DS_NO_GET(fmi3UInt16, UInt16)
DS_NO_GET(fmi3UInt32, UInt32)
DS_NO_GET(fmi3Int64, Int64)
DS_NO_GET(fmi3UInt64, UInt64)
DS_NO_GET(fmi3Boolean, Boolean)
#undef DS_NO_GET

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Int32 values[],
                        size_t nValues) {
    return call(instance, "fmi3GetInt32", kGet, [&](Instance& i) {
        glue::trace(i, "fmi3GetInt32(nValueReferences=%zu)", nvr);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) values[k] = static_cast<fmi3Int32>(i.get_integer(vr[k]));
        return Status::OK;
    });
}

fmi3Status fmi3GetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3String values[],
                         size_t nValues) {
    return call(instance, "fmi3GetString", kGet, [&](Instance& i) {
        glue::trace(i, "fmi3GetString(nValueReferences=%zu)", nvr);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) values[k] = i.get_string(vr[k]).c_str();
        return Status::OK;
    });
}

fmi3Status fmi3GetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, size_t valueSizes[],
                         fmi3Binary values[], size_t nValues) {
    (void)valueSizes, (void)values, (void)nValues;
    return no_variable_of_type(instance, "fmi3GetBinary", kGet, vr, nvr, "Binary");
}

fmi3Status fmi3GetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[]) {
    (void)values;
    return no_variable_of_type(instance, "fmi3GetClock", kGet, vr, nvr, "Clock");
}

// --- setters
fmi3Status fmi3SetFloat32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float32 values[], size_t nValues) {
    (void)values, (void)nValues;
    return no_variable_of_type(instance, "fmi3SetFloat32", kSet, vr, nvr, "Float32");
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues) {
    return call(instance, "fmi3SetFloat64", kSet, [&](Instance& i) {
        glue::trace(i, "fmi3SetFloat64(nValueReferences=%zu%s%.17g)", nvr, nvr ? ", values[0]=" : "",
                    nvr && values ? values[0] : 0.0);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) i.set_float(vr[k], values[k]);
        return Status::OK;
    });
}

#define DS_NO_SET(T, NAME)                                                                                       \
    fmi3Status fmi3Set##NAME(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const T values[], \
                             size_t nValues) {                                                                   \
        (void)values, (void)nValues;                                                                            \
        return no_variable_of_type(instance, "fmi3Set" #NAME, kSet, vr, nvr, #NAME);                            \
    }
DS_NO_SET(fmi3Int8, Int8)
DS_NO_SET(fmi3UInt8, UInt8)
DS_NO_SET(fmi3Int16, Int16)
DS_NO_SET(fmi3UInt16, UInt16)
DS_NO_SET(fmi3UInt32, UInt32)
DS_NO_SET(fmi3Int64, Int64)
DS_NO_SET(fmi3UInt64, UInt64)
DS_NO_SET(fmi3Boolean, Boolean)
#undef DS_NO_SET

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 values[],
                        size_t nValues) {
    return call(instance, "fmi3SetInt32", kSet, [&](Instance& i) {
        glue::trace(i, "fmi3SetInt32(nValueReferences=%zu)", nvr);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) i.set_integer(vr[k], values[k]);
        return Status::OK;
    });
}

fmi3Status fmi3SetString(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3String values[],
                         size_t nValues) {
    return call(instance, "fmi3SetString", kSet, [&](Instance& i) {
        glue::trace(i, "fmi3SetString(nValueReferences=%zu)", nvr);
        check_counts(nvr, nValues);
        if (nvr == 0) return Status::OK;
        require(vr, "valueReferences");
        require(values, "values");
        for (size_t k = 0; k < nvr; ++k) i.set_string(vr[k], values[k]);
        return Status::OK;
    });
}

fmi3Status fmi3SetBinary(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const size_t valueSizes[],
                         const fmi3Binary values[], size_t nValues) {
    (void)valueSizes, (void)values, (void)nValues;
    return no_variable_of_type(instance, "fmi3SetBinary", kSet, vr, nvr, "Binary");
}

fmi3Status fmi3SetClock(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[]) {
    (void)values;
    return no_variable_of_type(instance, "fmi3SetClock", kSet, vr, nvr, "Clock");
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
    return call(instance, "fmi3GetFMUState", kGetState, [&](Instance& i) {
        glue::trace(i, "fmi3GetFMUState()");
        require(FMUState, "FMUState");
        auto snap = i.get_state();
        if (*FMUState) {
            Instance::replace_state(*static_cast<Instance::Snapshot*>(*FMUState), std::move(snap));
        } else {
            *FMUState = snap.release();
        }
        return Status::OK;
    });
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState FMUState) {
    return call(instance, "fmi3SetFMUState", kSetState, [&](Instance& i) {
        glue::trace(i, "fmi3SetFMUState()");
        require(FMUState, "FMUState");
        i.set_state(*static_cast<const Instance::Snapshot*>(FMUState));
        return Status::OK;
    });
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState* FMUState) {
    return call(instance, "fmi3FreeFMUState", kAny, [&](Instance& i) {
        glue::trace(i, "fmi3FreeFMUState()");
        if (!FMUState || !*FMUState) return Status::OK;
        Instance::free_state(static_cast<Instance::Snapshot*>(*FMUState));
        *FMUState = nullptr;
        return Status::OK;
    });
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState FMUState, size_t* size) {
    return call(instance, "fmi3SerializedFMUStateSize", kAny, [&](Instance& i) {
        glue::trace(i, "fmi3SerializedFMUStateSize()");
        require(FMUState, "FMUState");
        require(size, "size");
        *size = i.serialize(*static_cast<const Instance::Snapshot*>(FMUState)).size();
        return Status::OK;
    });
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState FMUState, fmi3Byte serializedState[],
                                 size_t size) {
    return call(instance, "fmi3SerializeFMUState", kAny, [&](Instance& i) {
        glue::trace(i, "fmi3SerializeFMUState(size=%zu)", size);
        require(FMUState, "FMUState");
        require(serializedState, "serializedState");
        const auto bytes = i.serialize(*static_cast<const Instance::Snapshot*>(FMUState));
        if (size < bytes.size())
            throw FmuError("size = " + std::to_string(size) + " is smaller than the serialized state (" +
                           std::to_string(bytes.size()) + " bytes, see fmi3SerializedFMUStateSize)");
        std::memcpy(serializedState, bytes.data(), bytes.size());
        return Status::OK;
    });
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[], size_t size,
                                   fmi3FMUState* FMUState) {
    return call(instance, "fmi3DeserializeFMUState", kAny, [&](Instance& i) {
        glue::trace(i, "fmi3DeserializeFMUState(size=%zu)", size);
        require(serializedState, "serializedState");
        require(FMUState, "FMUState");
        auto snap = i.deserialize(serializedState, size);
        if (*FMUState) {
            Instance::replace_state(*static_cast<Instance::Snapshot*>(*FMUState), std::move(snap));
        } else {
            *FMUState = snap.release();
        }
        return Status::OK;
    });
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
    const fmi3Status s = call(instance, "fmi3DoStep", kDoStep, [&](Instance& i) {
        glue::trace(i, "fmi3DoStep(currentCommunicationPoint=%.17g, communicationStepSize=%.17g, "
                       "noSetFMUStatePriorToCurrentPoint=%d)",
                    currentCommunicationPoint, communicationStepSize, static_cast<int>(noSetFMUStatePriorToCurrentPoint));
        require(eventHandlingNeeded, "eventHandlingNeeded");
        require(terminateSimulation, "terminateSimulation");
        require(earlyReturn, "earlyReturn");
        require(lastSuccessfulTime, "lastSuccessfulTime");
        i.do_step(currentCommunicationPoint, communicationStepSize);
        return Status::OK;
    });
    // The out-arguments are set in every case (on an error: the time the FMU stayed at).
    if (eventHandlingNeeded) *eventHandlingNeeded = fmi3False;
    if (terminateSimulation) *terminateSimulation = fmi3False;
    if (earlyReturn) *earlyReturn = fmi3False;
    if (lastSuccessfulTime && instance) {
        try {
            *lastSuccessfulTime = as_instance(instance)->time();
        } catch (...) {
        }
    }
    return s;
}

// --- Scheduled Execution: not provided
fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime) {
    (void)clockReference, (void)activationTime;
    return unsupported(instance, "fmi3ActivateModelPartition",
                       "this FMU is Co-Simulation only (no Scheduled Execution interface)");
}

}  // extern "C"
