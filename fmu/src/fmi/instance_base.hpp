// What every FMU model instance shares, whatever its model (DrillString: models/drillstring/instance.hpp;
// TopDriveController and WobController: models/table_driven/table_instance.hpp): status and mode
// numbering, the error type the FMI layer turns into a logged Error, logging (InstanceLog), the
// instance's identity, mode and experiment (InstanceBase), and the framing of a serialized FMU state.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "drillstring/bytes.hpp"
#include "fmi/description.hpp"

namespace drillstring::fmu {

// Same numbering as fmi2Status and fmi3Status.
enum class Status : int { OK = 0, Warning = 1, Discard = 2, Error = 3, Fatal = 4 };

// Instance modes; bit values so that the FMI layer can keep a mask of the modes each function allows.
enum class Mode : unsigned {
    Instantiated = 1u << 0,
    Initialization = 1u << 1,
    Step = 1u << 2,
    Terminated = 1u << 3,
    Error = 1u << 4,
};
const char* to_string(Mode m);

// A failed call: the FMI layer logs the message under logStatusError and returns Error.
class FmuError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

using LogSink = std::function<void(Status status, const char* category, const std::string& message)>;

// Logging of an FMU instance, shared by every model: categories switched by SetDebugLogging (logStatusError
// on from the start), messages to the importer's callback, which must never take the FMU down.
class InstanceLog {
public:
    InstanceLog(bool logging_on, LogSink sink);
    bool enabled(int category) const { return category >= 0 && category < kLogCategoryCount && on_[category]; }
    void log(int category, Status status, const std::string& message) const;
    // Returns Warning (and logs it) for unknown category names, which are ignored.
    Status set_debug_logging(bool on, std::size_t n, const char* const* categories);

private:
    LogSink sink_;
    bool on_[kLogCategoryCount];
};

// Shortest exact decimal form of x, for messages.
std::string g17(double x);
// setupExperiment / enterInitializationMode arguments: throws FmuError naming the bad one.
void check_experiment(double start_time, bool stop_defined, double stop_time);

// The identity, mode, logging and experiment of an instance; the model classes derive from it and add
// the life cycle, the values and the FMU state (the interface the FMI layer, fmi/api.cpp, calls).
class InstanceBase {
public:
    // `fmi_version` (2 or 3) only chooses the type names used in messages and whether vr 0 is `time`.
    InstanceBase(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on,
                 LogSink sink);

    const std::string& name() const { return name_; }
    int fmi_version() const { return fmi_version_; }
    Mode mode() const { return mode_; }
    void set_mode(Mode m) { mode_ = m; }

    // --- logging
    bool logging(int category) const { return log_.enabled(category); }
    void log(int category, Status status, const std::string& message) const { log_.log(category, status, message); }
    // Returns Warning (and logs it) for unknown category names, which are ignored.
    Status set_debug_logging(bool on, std::size_t n, const char* const* categories) {
        return log_.set_debug_logging(on, n, categories);
    }

    // --- life cycle steps without anything of the model in them
    void enter_initialization() { mode_ = Mode::Initialization; }
    void terminate() { mode_ = Mode::Terminated; }

    // Names the FMI type of a variable kind in messages ("Real"/"Float64", ...).
    const char* float_type() const { return fmi_version_ == 2 ? "Real" : "Float64"; }
    const char* integer_type() const { return fmi_version_ == 2 ? "Integer" : "Int32"; }

protected:
    // setupExperiment / enterInitializationMode: checks the arguments (check_experiment) and keeps them.
    void set_experiment(double start_time, bool stop_defined, double stop_time);

    int fmi_version_;
    std::string name_;
    std::string resource_dir_;  // native path with a trailing '/', or empty
    InstanceLog log_;

    Mode mode_ = Mode::Instantiated;
    double start_time_ = 0.0;
    bool stop_defined_ = false;
    double stop_time_ = 0.0;
};

// --- serialized FMU states
// Every model's bytes are framed the same way, so that no corrupted, truncated or foreign byte string is
// taken for a state:
//   magic (8 bytes) | format version (u32) | model identifier (string) | instantiation token (string) |
//   mode (u32) | payload length (u64) | checksum (u64) | payload (the model's part)
// Strings are a u64 length and the bytes. The checksum is FNV-1a (64 bit) over every byte before it and
// the payload: a flipped bit anywhere is refused before any field is read. The token makes the bytes
// restore only into the same build of the FMU.
struct StateFormat {
    const char* magic;      // 8 bytes, the last one NUL
    std::uint32_t version;  // of the model's format
    const char* model;      // the model identifier
};
std::vector<std::uint8_t> frame_state(const StateFormat& f, const std::string& token, Mode mode,
                                      const std::vector<std::uint8_t>& payload);

// The framing checked (StateError saying what is wrong): the mode it holds and a reader over the payload.
struct FramedState {
    Mode mode;
    ByteReader payload;
};
FramedState read_state_frame(const std::uint8_t* data, std::size_t size, const StateFormat& f,
                             const std::string& token);

// A state in Step Mode or Terminated has its model built (the simulator, the control law); one in
// Instantiated or Initialization Mode has not. StateError if `mode` and `built` disagree.
void check_state_mode(Mode mode, bool built, const char* built_thing);
// A 0/1 byte of a serialized state (StateError naming `what` otherwise).
bool read_state_flag(ByteReader& r, const char* what);
// The experiment of a serialized state, checked as setupExperiment checks it (StateError).
void check_state_experiment(double start_time, bool stop_defined, double stop_time);

}  // namespace drillstring::fmu
