// The modes each exported FMI function may be called in, as data: the state machines of FMI 2.0.4 (a
// Co-Simulation slave) and FMI 3.0 (Co-Simulation without event mode). One function, check_mode
// (call_guard.hpp), refuses a call in any other mode: it logs "<function>: not allowed in <mode>" under
// logStatusError, puts the instance into Mode::Error and the call returns Error.
//
// A forwarder names its row with DS_FMI_CALL(instance, fmi2GetReal) (api.hpp): the row is looked up at
// compile time, so a function missing from the table does not compile. tests/test_fmu_call_modes.py
// reads this table and calls every function in every mode, checking that the binaries follow it.
// The functions this FMU does not support (Model Exchange, clocks, ...) are not here: they log why and
// return Error in every mode (api::unsupported).
#pragma once
#include <stdexcept>
#include <string_view>

#include "fmi/instance_base.hpp"

namespace drillstring::fmu {

constexpr unsigned mode_bit(Mode m) { return static_cast<unsigned>(m); }
inline constexpr unsigned kInstantiated = mode_bit(Mode::Instantiated);
inline constexpr unsigned kInitialization = mode_bit(Mode::Initialization);
inline constexpr unsigned kStep = mode_bit(Mode::Step);
inline constexpr unsigned kTerminated = mode_bit(Mode::Terminated);
inline constexpr unsigned kError = mode_bit(Mode::Error);
inline constexpr unsigned kAnyMode = ~0u;

struct CallModes {
    const char* function;
    unsigned allowed;  // mode bits
};

// One row per line, `{"name", modes},`: the test parses these lines.
inline constexpr CallModes kCallModes[] = {
    // FMI 2.0
    {"fmi2SetDebugLogging", kAnyMode},
    {"fmi2SetupExperiment", kInstantiated},
    {"fmi2EnterInitializationMode", kInstantiated},
    {"fmi2ExitInitializationMode", kInitialization},
    {"fmi2Terminate", kStep},
    {"fmi2Reset", kAnyMode},
    {"fmi2GetReal", kInitialization | kStep | kTerminated | kError},
    {"fmi2GetInteger", kInitialization | kStep | kTerminated | kError},
    {"fmi2GetBoolean", kInitialization | kStep | kTerminated | kError},
    {"fmi2GetString", kInitialization | kStep | kTerminated | kError},
    // per variable, Instance refuses parameters after exitInitializationMode
    {"fmi2SetReal", kInstantiated | kInitialization | kStep},
    {"fmi2SetInteger", kInstantiated | kInitialization | kStep},
    {"fmi2SetBoolean", kInstantiated | kInitialization | kStep},
    {"fmi2SetString", kInstantiated | kInitialization | kStep},
    {"fmi2GetFMUstate", kInstantiated | kInitialization | kStep | kTerminated},
    {"fmi2SetFMUstate", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi2FreeFMUstate", kAnyMode},
    {"fmi2SerializedFMUstateSize", kAnyMode},
    {"fmi2SerializeFMUstate", kAnyMode},
    {"fmi2DeSerializeFMUstate", kAnyMode},
    {"fmi2DoStep", kStep},
    {"fmi2GetStatus", kStep | kTerminated | kError},
    {"fmi2GetRealStatus", kStep | kTerminated | kError},
    {"fmi2GetIntegerStatus", kStep | kTerminated | kError},
    {"fmi2GetBooleanStatus", kStep | kTerminated | kError},
    {"fmi2GetStringStatus", kStep | kTerminated | kError},
    // FMI 3.0 (enterInitializationMode takes the experiment; Step Mode follows exitInitializationMode)
    {"fmi3SetDebugLogging", kAnyMode},
    {"fmi3EnterInitializationMode", kInstantiated},
    {"fmi3ExitInitializationMode", kInitialization},
    {"fmi3Terminate", kStep},
    {"fmi3Reset", kAnyMode},
    // in Instantiated only parameters and inputs can be read (the instance refuses outputs there)
    {"fmi3GetFloat32", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetFloat64", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetInt8", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetUInt8", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetInt16", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetUInt16", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetInt32", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetUInt32", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetInt64", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetUInt64", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetBoolean", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetString", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetBinary", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3GetClock", kInstantiated | kInitialization | kStep | kTerminated | kError},
    // per variable, the instance refuses parameters after exitInitializationMode
    {"fmi3SetFloat32", kInstantiated | kInitialization | kStep},
    {"fmi3SetFloat64", kInstantiated | kInitialization | kStep},
    {"fmi3SetInt8", kInstantiated | kInitialization | kStep},
    {"fmi3SetUInt8", kInstantiated | kInitialization | kStep},
    {"fmi3SetInt16", kInstantiated | kInitialization | kStep},
    {"fmi3SetUInt16", kInstantiated | kInitialization | kStep},
    {"fmi3SetInt32", kInstantiated | kInitialization | kStep},
    {"fmi3SetUInt32", kInstantiated | kInitialization | kStep},
    {"fmi3SetInt64", kInstantiated | kInitialization | kStep},
    {"fmi3SetUInt64", kInstantiated | kInitialization | kStep},
    {"fmi3SetBoolean", kInstantiated | kInitialization | kStep},
    {"fmi3SetString", kInstantiated | kInitialization | kStep},
    {"fmi3SetBinary", kInstantiated | kInitialization | kStep},
    {"fmi3SetClock", kInstantiated | kInitialization | kStep},
    {"fmi3GetFMUState", kInstantiated | kInitialization | kStep | kTerminated},
    {"fmi3SetFMUState", kInstantiated | kInitialization | kStep | kTerminated | kError},
    {"fmi3FreeFMUState", kAnyMode},
    {"fmi3SerializedFMUStateSize", kAnyMode},
    {"fmi3SerializeFMUState", kAnyMode},
    {"fmi3DeserializeFMUState", kAnyMode},
    {"fmi3DoStep", kStep},
};

// The allowed modes of `function`; a name not in kCallModes is a compile error where the result must be
// a constant (DS_FMI_CALL).
constexpr unsigned allowed_modes(std::string_view function) {
    for (const CallModes& row : kCallModes)
        if (function == row.function) return row.allowed;
    throw std::logic_error("not an FMI function of kCallModes");
}

}  // namespace drillstring::fmu
