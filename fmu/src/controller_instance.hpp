// The TopDriveController FMU's model instance: a thin adapter over drillstring::Controller (the core's
// discrete-time top-drive controllers), with the same life cycle, strictness and logging as the
// DrillString FMU's Instance, so the same FMI 2 / FMI 3 glue serves both (model.hpp).
//
// Variables: the controller table (drillstring/controllers.hpp), value reference = index + 1 (FMI 3:
// 0 is `time`). Parameters are fixed (set before exitInitializationMode; each value's range is checked at
// the set, combinations at exitInitializationMode), inputs are held over a communication step.
//
// Time. doStep(t, h) first lets the controller take every sample instant t_k ≤ t with the inputs set
// before the call (the controller samples at the start of the communication step), then the FMU's time
// becomes t + h. motor_torque after doStep is the torque to hold over [t, t + h): a master that steps this
// FMU before the string (Gauss-Seidel) applies it without delay; a Jacobi master one step late.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drillstring/controllers.hpp"
#include "instance.hpp"
#include "model_info.hpp"

namespace drillstring::fmu {

inline constexpr const char* kControllerModelIdentifier = "TopDriveController";
inline constexpr const char* kControllerModelDescription =
    "Top-drive controllers of drill strings: stiff PI speed control, tuned PI (SoftTorque/SoftSpeed) and "
    "impedance matching (ZTorque), discrete-time with a zero-order hold (drillstring core)";

// GUID / instantiationToken: a hash of the controller variable table.
std::string controller_instantiation_token();

class ControllerInstance {
public:
    ControllerInstance(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on,
                       LogSink sink);

    const std::string& name() const { return name_; }
    int fmi_version() const { return fmi_version_; }
    Mode mode() const { return mode_; }
    void set_mode(Mode m) { mode_ = m; }

    bool logging(int category) const { return log_.enabled(category); }
    void log(int category, Status status, const std::string& message) const { log_.log(category, status, message); }
    Status set_debug_logging(bool on, std::size_t n, const char* const* categories) {
        return log_.set_debug_logging(on, n, categories);
    }

    void setup_experiment(double start_time, bool stop_defined, double stop_time);
    void enter_initialization();
    void exit_initialization();
    void do_step(double current_communication_point, double step_size);
    void terminate();
    void reset();

    struct Ref {
        const ControllerVariable* v = nullptr;  // nullptr: FMI 3 time
        std::string name() const { return v ? v->name : "time"; }
    };
    Ref lookup(std::uint32_t value_reference) const;
    double get_float(std::uint32_t vr) const;
    std::int64_t get_integer(std::uint32_t vr) const;
    const std::string& get_string(std::uint32_t vr) const;
    void set_float(std::uint32_t vr, double value);
    void set_integer(std::uint32_t vr, std::int64_t value);
    void set_string(std::uint32_t vr, const char* value);

    double time() const { return time_; }

    struct Snapshot;
    struct SnapshotDeleter {
        void operator()(Snapshot* s) const;
    };
    using SnapshotPtr = std::unique_ptr<Snapshot, SnapshotDeleter>;
    SnapshotPtr get_state() const;
    void set_state(const Snapshot& s);
    std::vector<std::uint8_t> serialize(const Snapshot& s) const;
    SnapshotPtr deserialize(const std::uint8_t* data, std::size_t size) const;
    static void free_state(Snapshot* s);
    static void replace_state(Snapshot& dst, SnapshotPtr src);

    const char* float_type() const { return fmi_version_ == 2 ? "Real" : "Float64"; }
    const char* integer_type() const { return fmi_version_ == 2 ? "Integer" : "Int32"; }

private:
    double output_value(const ControllerVariable& v) const;

    int fmi_version_;
    std::string name_;
    std::string resource_dir_;
    InstanceLog log_;

    Mode mode_ = Mode::Instantiated;
    ControllerParameters params_;
    double setpoint_ = 0.0, speed_ = 0.0, torque_ = 0.0;  // inputs
    double start_time_ = 0.0;
    bool stop_defined_ = false;
    double stop_time_ = 0.0;
    double time_ = 0.0;
    std::unique_ptr<Controller> ctrl_;  // from exitInitializationMode on
};

}  // namespace drillstring::fmu
