// The FMI API written once for both versions. Each exported fmi2*/fmi3* function that does something
// (fmi2.cpp, fmi3.cpp) converts its arguments to the version-neutral ones below and forwards:
//
//   fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
//       return to_fmi2(api::get_float64(DS_FMI_CALL(c, fmi2GetReal), vr, nvr, value, nvr));
//   }
//
// Every function here takes a Call: the instance, the FMI function's name and the modes it may be called
// in (call_modes.hpp). It checks the mode, runs the body with every exception caught and turned into a
// logged Error (call_guard.hpp), and returns the status; nothing is thrown across the C boundary. The
// bodies (api.cpp) are compiled once per model (models/selected_model.hpp) and linked into both its FMI 2
// and its FMI 3 binary; the forwarders know nothing of the model.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <type_traits>

#include "fmi/call_modes.hpp"
#include "fmi/instance_base.hpp"

namespace drillstring::fmu::api {

// How a version's C API names its arguments, for the messages ("vr must not be NULL").
struct Spelling {
    int fmi_version;
    const char* value_references;          // vr[]
    const char* value_reference_count;     // nvr
    const char* values;                    // value[]
    const char* fmu_state;                 // FMUstate
    const char* serialized_size_function;  // the function an importer asks the size with
};
inline constexpr Spelling kFmi2Spelling{2, "vr", "nvr", "value", "FMUstate", "fmi2SerializedFMUstateSize"};
inline constexpr Spelling kFmi3Spelling{3, "valueReferences", "nValueReferences", "values", "FMUState",
                                        "fmi3SerializedFMUStateSize"};
constexpr const Spelling& spelling_of(std::string_view function) {
    return function.substr(0, 4) == "fmi2" ? kFmi2Spelling : kFmi3Spelling;
}

// One call of an FMI function on an instance (fmi2Component / fmi3Instance, possibly NULL).
struct Call {
    void* instance;
    const char* function;  // its FMI name, for messages
    unsigned allowed;      // the modes it may be called in (call_modes.hpp)
    const Spelling& spelling;
};

// The Call of the exported function `function` (a bare name: fmi2GetReal), with its row of kCallModes.
#define DS_FMI_CALL(instance, function)                                                             \
    ::drillstring::fmu::api::Call{                                                                  \
        (instance), #function,                                                                      \
        std::integral_constant<unsigned, ::drillstring::fmu::allowed_modes(#function)>::value,     \
        ::drillstring::fmu::api::spelling_of(#function)}

// --- instances
// What instantiate needs; the version's own checks come as `refusal`.
struct Instantiation {
    int fmi_version;
    const char* instance_name;
    const char* token_argument;    // "GUID", "instantiationToken"
    const char* token;             // as the importer passes it
    const char* refusal;           // why this version's arguments ask for what the FMU is not (nullptr: they do not)
    const char* resource_argument; // "fmuResourceLocation", "resourcePath"
    const char* resource_location; // as the importer passes it
    std::string (*resource_dir)(const char*);  // the location → a native folder with a trailing '/', or ""
    bool logging_on;
};
// Checks the name, `refusal` and the token, in this order, and makes the instance; on failure calls
// `refuse(why)` and returns nullptr.
void* instantiate(const Instantiation& request, LogSink sink,
                  const std::function<void(const std::string&)>& refuse) noexcept;
void free_instance(void* instance) noexcept;

// --- life cycle
struct Experiment {
    bool tolerance_defined;
    double tolerance;  // unused: the solver is exact on its grid
    double start_time;
    bool stop_time_defined;
    double stop_time;
};
Status set_debug_logging(const Call& c, bool logging_on, std::size_t n_categories,
                         const char* const categories[]) noexcept;
Status setup_experiment(const Call& c, const Experiment& e) noexcept;           // FMI 2
Status enter_initialization_mode(const Call& c) noexcept;                       // FMI 2
Status enter_initialization_mode(const Call& c, const Experiment& e) noexcept;  // FMI 3: setup + enter
Status exit_initialization_mode(const Call& c) noexcept;
Status terminate(const Call& c) noexcept;
Status reset(const Call& c) noexcept;

// --- values (every variable is a scalar: FMI 2 passes n_values = nvr)
using ValueRef = std::uint32_t;
Status get_float64(const Call& c, const ValueRef vr[], std::size_t nvr, double values[], std::size_t n_values) noexcept;
Status get_int32(const Call& c, const ValueRef vr[], std::size_t nvr, std::int32_t values[],
                 std::size_t n_values) noexcept;
Status get_string(const Call& c, const ValueRef vr[], std::size_t nvr, const char* values[],
                  std::size_t n_values) noexcept;
Status set_float64(const Call& c, const ValueRef vr[], std::size_t nvr, const double values[],
                   std::size_t n_values) noexcept;
Status set_int32(const Call& c, const ValueRef vr[], std::size_t nvr, const std::int32_t values[],
                 std::size_t n_values) noexcept;
Status set_string(const Call& c, const ValueRef vr[], std::size_t nvr, const char* const values[],
                  std::size_t n_values) noexcept;
// Get/set of a type the FMU has no variable of (`type`: "Boolean", "Int8", ...): an empty call is fine,
// any value reference an Error naming it.
Status no_variable_of_type(const Call& c, const ValueRef vr[], std::size_t nvr, const void* values,
                           const char* type) noexcept;

// --- FMU state
Status get_fmu_state(const Call& c, void** state) noexcept;
Status set_fmu_state(const Call& c, const void* state) noexcept;
Status free_fmu_state(const Call& c, void** state) noexcept;
Status serialized_fmu_state_size(const Call& c, const void* state, std::size_t* size) noexcept;
Status serialize_fmu_state(const Call& c, const void* state, void* bytes, std::size_t size) noexcept;
Status deserialize_fmu_state(const Call& c, const void* bytes, std::size_t size, void** state) noexcept;

// --- Co-Simulation
// FMI 3's out-arguments of doStep, set whatever the outcome (FMI 2 has none: nullptr).
struct StepOutcome {
    bool* event_handling_needed;
    bool* terminate_simulation;
    bool* early_return;
    double* last_successful_time;  // the FMU's time after the call
};
Status do_step(const Call& c, double current_communication_point, double communication_step_size,
               bool no_set_fmu_state_prior, const StepOutcome* outcome) noexcept;
// FMI 2's get*Status (`kind`: the fmi2StatusKind asked for). The FMU answers only the last successful
// time and whether it asks to terminate (never); anything else is Discard with `why` logged.
Status no_status(const Call& c, int kind, const void* value, const char* why) noexcept;
Status status_last_successful_time(const Call& c, int kind, bool asks_for_it, double* value,
                                   const char* why) noexcept;
Status status_terminated(const Call& c, int kind, bool asks_for_it, int* value, const char* why) noexcept;

// A function this FMU does not support: logs why and returns Error, in any mode.
Status unsupported(void* instance, const char* function, const char* why) noexcept;

}  // namespace drillstring::fmu::api
