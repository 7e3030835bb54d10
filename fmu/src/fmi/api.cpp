// The bodies of the version-neutral FMI API (api.hpp), over the model chosen at compile time
// (ModelInstance, models/selected_model.hpp). No physics here: each body checks its arguments, converts
// them and calls the instance; the mode check, the exception barrier and the logging of every failure are
// call_guard.hpp's.
#include "fmi/api.hpp"

#include <cstring>
#include <memory>
#include <string>
#include <utility>

#include "drillstring/cpu_features.hpp"
#include "fmi/call_guard.hpp"
#include "models/selected_model.hpp"

namespace drillstring::fmu::api {
namespace {

using Instance = ModelInstance;
using Snapshot = typename Instance::Snapshot;

Instance* as_instance(void* p) { return static_cast<Instance*>(p); }

template <class Body>
Status call(const Call& c, Body&& body) noexcept {
    return guarded(as_instance(c.instance), c.function, c.allowed, std::forward<Body>(body));
}

void require(const void* p, const char* what) {
    if (!p) throw FmuError(std::string(what) + " must not be NULL");
}

// Every variable of the FMUs is a scalar: one value per value reference.
void check_counts(std::size_t nvr, std::size_t n_values) {
    if (n_values != nvr)
        throw FmuError("nValues = " + std::to_string(n_values) + " but nValueReferences = " + std::to_string(nvr) +
                       " (every variable of this FMU is a scalar)");
}

// The common part of every get and set: the trace, the counts, an empty call, the arrays.
bool begin_values(const Call& c, Instance& i, const ValueRef vr[], std::size_t nvr, const void* values,
                  std::size_t n_values) {
    DS_TRACE(i, "%s(%s=%zu)", c.function, c.spelling.value_reference_count, nvr);
    check_counts(nvr, n_values);
    if (nvr == 0) return false;
    require(vr, c.spelling.value_references);
    require(values, c.spelling.values);
    return true;
}

// A new state object, or `dst` reused (FMI: a non-NULL *FMUstate is overwritten).
void store_state(void** dst, typename Instance::SnapshotPtr snap) {
    if (*dst)
        Instance::replace_state(*static_cast<Snapshot*>(*dst), std::move(snap));
    else
        *dst = snap.release();
}

const Snapshot& snapshot(const void* state) { return *static_cast<const Snapshot*>(state); }

}  // namespace

// --- instances
void* instantiate(const Instantiation& r, LogSink sink,
                  const std::function<void(const std::string&)>& refuse) noexcept {
    auto fail = [&](const std::string& why) -> void* {
        try {
            refuse(why);
        } catch (...) {  // a throwing logger must not take the importer down
        }
        return nullptr;
    };
    const X87PrecisionScope precision;  // x87_precision.hpp
    try {
        const std::string name = r.instance_name ? r.instance_name : "";
        if (name.empty()) return fail("instanceName must be a non-empty string");
        if (r.refusal) return fail(r.refusal);
        const std::string token = model_instantiation_token();
        if (!r.token || token != r.token)
            return fail(std::string(r.token_argument) + " '" + (r.token ? r.token : "(null)") +
                        "' does not match this FMU's '" + token + "' (a modelDescription.xml from another build?)");
        const std::string resources = r.resource_dir(r.resource_location);
        auto inst = std::make_unique<Instance>(r.fmi_version, name, resources, r.logging_on, std::move(sink));
        if (r.resource_location && *r.resource_location && resources.empty())
            inst->log(kLogEvents, Status::OK,
                      std::string(r.resource_argument) + " '" + r.resource_location +
                          "' is not a local file URI: a relative case.file cannot be resolved");
        inst->log(kLogEvents, Status::OK,
                  "instantiated (FMI " + std::to_string(r.fmi_version) + ".0 Co-Simulation), resources: " +
                      (resources.empty() ? "(none)" : resources) + ", vector path: " + isa_name(selected_isa()));
        return inst.release();
    } catch (const std::exception& e) {
        return fail(e.what());
    } catch (...) {
        return fail("unknown error");
    }
}

void free_instance(void* instance) noexcept {
    if (!instance) return;
    try {
        as_instance(instance)->log(kLogEvents, Status::OK, "freed");
    } catch (...) {
    }
    delete as_instance(instance);
}

// --- life cycle
Status set_debug_logging(const Call& c, bool logging_on, std::size_t n, const char* const categories[]) noexcept {
    return call(c, [&](Instance& i) {
        const Status s = i.set_debug_logging(logging_on, n, categories);
        DS_TRACE(i, "%s(loggingOn=%d, nCategories=%zu)", c.function, static_cast<int>(logging_on), n);
        return s;
    });
}

namespace {
void apply_experiment(const Call& c, Instance& i, const Experiment& e) {
    DS_TRACE(i, "%s(toleranceDefined=%d, tolerance=%.17g, startTime=%.17g, stopTimeDefined=%d, stopTime=%.17g)",
          c.function, static_cast<int>(e.tolerance_defined), e.tolerance, e.start_time,
          static_cast<int>(e.stop_time_defined), e.stop_time);
    // The solver is exact on its grid: there is no tolerance to use.
    i.setup_experiment(e.start_time, e.stop_time_defined, e.stop_time);
}
}  // namespace

Status setup_experiment(const Call& c, const Experiment& e) noexcept {
    return call(c, [&](Instance& i) {
        apply_experiment(c, i, e);
        return Status::OK;
    });
}

Status enter_initialization_mode(const Call& c) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        i.enter_initialization();
        return Status::OK;
    });
}

Status enter_initialization_mode(const Call& c, const Experiment& e) noexcept {
    return call(c, [&](Instance& i) {
        apply_experiment(c, i, e);
        i.enter_initialization();
        return Status::OK;
    });
}

Status exit_initialization_mode(const Call& c) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        i.exit_initialization();
        return Status::OK;
    });
}

Status terminate(const Call& c) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        i.terminate();
        i.log(kLogEvents, Status::OK, "terminated");
        return Status::OK;
    });
}

Status reset(const Call& c) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        i.reset();
        i.log(kLogEvents, Status::OK, "reset");
        return Status::OK;
    });
}

// --- values
namespace {
// A get: `read(instance, vr)` for each value reference.
template <class T, class Read>
Status get_values(const Call& c, const ValueRef vr[], std::size_t nvr, T values[], std::size_t n_values,
                  Read read) noexcept {
    return call(c, [&](Instance& i) {
        if (begin_values(c, i, vr, nvr, values, n_values))
            for (std::size_t k = 0; k < nvr; ++k) values[k] = read(i, vr[k]);
        return Status::OK;
    });
}

// A set: `write(instance, vr, value)` for each value reference.
template <class T, class Write>
Status set_values(const Call& c, const ValueRef vr[], std::size_t nvr, const T values[], std::size_t n_values,
                  Write write) noexcept {
    return call(c, [&](Instance& i) {
        if (begin_values(c, i, vr, nvr, values, n_values))
            for (std::size_t k = 0; k < nvr; ++k) write(i, vr[k], values[k]);
        return Status::OK;
    });
}
}  // namespace

Status get_float64(const Call& c, const ValueRef vr[], std::size_t nvr, double values[],
                   std::size_t n_values) noexcept {
    // The whole array in one call: a master reads its outputs this way at every communication point.
    return call(c, [&](Instance& i) {
        if (begin_values(c, i, vr, nvr, values, n_values)) i.get_floats(vr, nvr, values);
        return Status::OK;
    });
}

Status get_int32(const Call& c, const ValueRef vr[], std::size_t nvr, std::int32_t values[],
                 std::size_t n_values) noexcept {
    return get_values(c, vr, nvr, values, n_values,
                      [](Instance& i, ValueRef r) { return static_cast<std::int32_t>(i.get_integer(r)); });
}

Status get_string(const Call& c, const ValueRef vr[], std::size_t nvr, const char* values[],
                  std::size_t n_values) noexcept {
    return get_values(c, vr, nvr, values, n_values,
                      [](Instance& i, ValueRef r) { return i.get_string(r).c_str(); });
}

Status set_float64(const Call& c, const ValueRef vr[], std::size_t nvr, const double values[],
                   std::size_t n_values) noexcept {
    return call(c, [&](Instance& i) {
        // The first value too: the trace of a set says what was set.
        DS_TRACE(i, "%s(%s=%zu%s%s%s%.17g)", c.function, c.spelling.value_reference_count, nvr, nvr ? ", " : "",
              nvr ? c.spelling.values : "", nvr ? "[0]=" : "", nvr && values ? values[0] : 0.0);
        check_counts(nvr, n_values);
        if (nvr == 0) return Status::OK;
        require(vr, c.spelling.value_references);
        require(values, c.spelling.values);
        for (std::size_t k = 0; k < nvr; ++k) i.set_float(vr[k], values[k]);
        return Status::OK;
    });
}

Status set_int32(const Call& c, const ValueRef vr[], std::size_t nvr, const std::int32_t values[],
                 std::size_t n_values) noexcept {
    return set_values(c, vr, nvr, values, n_values,
                      [](Instance& i, ValueRef r, std::int32_t x) { i.set_integer(r, x); });
}

Status set_string(const Call& c, const ValueRef vr[], std::size_t nvr, const char* const values[],
                  std::size_t n_values) noexcept {
    return set_values(c, vr, nvr, values, n_values,
                      [](Instance& i, ValueRef r, const char* x) { i.set_string(r, x); });
}

Status no_variable_of_type(const Call& c, const ValueRef vr[], std::size_t nvr, const void* values,
                           const char* type) noexcept {
    return call(c, [&](Instance& i) {
        if (!begin_values(c, i, vr, nvr, values, nvr)) return Status::OK;
        const auto r = i.lookup(vr[0]);
        throw FmuError("value reference " + std::to_string(vr[0]) + " (" + r.name() + ") is not a variable of type " +
                       type + " (this FMU has none)");
    });
}

// --- FMU state
Status get_fmu_state(const Call& c, void** state) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        require(state, c.spelling.fmu_state);
        store_state(state, i.get_state());
        return Status::OK;
    });
}

Status set_fmu_state(const Call& c, const void* state) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        require(state, c.spelling.fmu_state);
        i.set_state(snapshot(state));
        return Status::OK;
    });
}

Status free_fmu_state(const Call& c, void** state) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        if (!state || !*state) return Status::OK;  // ignored, as the standard says
        Instance::free_state(static_cast<Snapshot*>(*state));
        *state = nullptr;
        return Status::OK;
    });
}

Status serialized_fmu_state_size(const Call& c, const void* state, std::size_t* size) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s()", c.function);
        require(state, c.spelling.fmu_state);
        require(size, "size");
        *size = i.serialize(snapshot(state)).size();
        return Status::OK;
    });
}

Status serialize_fmu_state(const Call& c, const void* state, void* bytes, std::size_t size) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s(size=%zu)", c.function, size);
        require(state, c.spelling.fmu_state);
        require(bytes, "serializedState");
        const auto out = i.serialize(snapshot(state));
        if (size < out.size())
            throw FmuError("size = " + std::to_string(size) + " is smaller than the serialized state (" +
                           std::to_string(out.size()) + " bytes, see " + c.spelling.serialized_size_function + ")");
        std::memcpy(bytes, out.data(), out.size());
        return Status::OK;
    });
}

Status deserialize_fmu_state(const Call& c, const void* bytes, std::size_t size, void** state) noexcept {
    return call(c, [&](Instance& i) {
        DS_TRACE(i, "%s(size=%zu)", c.function, size);
        require(bytes, "serializedState");
        require(state, c.spelling.fmu_state);
        store_state(state, i.deserialize(static_cast<const std::uint8_t*>(bytes), size));
        return Status::OK;
    });
}

// --- Co-Simulation
Status do_step(const Call& c, double t, double h, bool no_set_fmu_state_prior, const StepOutcome* outcome) noexcept {
    const Status s = call(c, [&](Instance& i) {
        DS_TRACE(i, "%s(currentCommunicationPoint=%.17g, communicationStepSize=%.17g, "
                 "noSetFMUStatePriorToCurrentPoint=%d)",
              c.function, t, h, static_cast<int>(no_set_fmu_state_prior));
        if (outcome) {
            require(outcome->event_handling_needed, "eventHandlingNeeded");
            require(outcome->terminate_simulation, "terminateSimulation");
            require(outcome->early_return, "earlyReturn");
            require(outcome->last_successful_time, "lastSuccessfulTime");
        }
        i.do_step(t, h);
        return Status::OK;
    });
    if (outcome) {  // set in every case (on an error: the time the FMU stayed at)
        if (outcome->event_handling_needed) *outcome->event_handling_needed = false;
        if (outcome->terminate_simulation) *outcome->terminate_simulation = false;
        if (outcome->early_return) *outcome->early_return = false;
        if (outcome->last_successful_time && c.instance) {
            try {
                *outcome->last_successful_time = as_instance(c.instance)->time();
            } catch (...) {
            }
        }
    }
    return s;
}

namespace {
// The common part of FMI 2's get*Status: the trace and the out-argument; Discard with `why` if the call
// does not ask for what the FMU can answer; Error if `kind` is none of fmi2StatusKind's four values.
bool begin_status(const Call& c, Instance& i, int kind, const void* value, bool asks_for_it, const char* why) {
    DS_TRACE(i, "%s(s=%d)", c.function, kind);
    constexpr int kStatusKinds = 4;  // fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated
    if (kind < 0 || kind >= kStatusKinds)
        throw FmuError("s = " + std::to_string(kind) +
                       " is not an fmi2StatusKind (0 fmi2DoStepStatus, 1 fmi2PendingStatus, 2 fmi2LastSuccessfulTime, "
                       "3 fmi2Terminated)");
    require(value, c.spelling.values);
    if (!asks_for_it) i.log(kLogStatusWarning, Status::Discard, std::string(c.function) + ": " + why);
    return asks_for_it;
}
}  // namespace

Status no_status(const Call& c, int kind, const void* value, const char* why) noexcept {
    return call(c, [&](Instance& i) {
        begin_status(c, i, kind, value, false, why);
        return Status::Discard;
    });
}

Status status_last_successful_time(const Call& c, int kind, bool asks_for_it, double* value, const char* why) noexcept {
    return call(c, [&](Instance& i) {
        if (!begin_status(c, i, kind, value, asks_for_it, why)) return Status::Discard;
        *value = i.time();
        return Status::OK;
    });
}

Status status_terminated(const Call& c, int kind, bool asks_for_it, int* value, const char* why) noexcept {
    return call(c, [&](Instance& i) {
        if (!begin_status(c, i, kind, value, asks_for_it, why)) return Status::Discard;
        *value = 0;  // false: the FMU never asks to end the simulation
        return Status::OK;
    });
}

Status unsupported(void* instance, const char* function, const char* why) noexcept {
    return guarded(as_instance(instance), function, kAnyMode, [&](Instance& i) {
        i.log(kLogStatusError, Status::Error, std::string(function) + ": not supported: " + why);
        return Status::Error;
    });
}

}  // namespace drillstring::fmu::api
