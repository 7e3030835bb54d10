// The TopDriveController FMU's model: drillstring::Controller (the core's discrete-time top-drive
// controllers) and its variable table (drillstring/controllers.hpp) in the instance of the table-driven
// models (table_instance.hpp), so the same FMI layer serves it (models/selected_model.hpp).
//
// Time. doStep(t, h) first lets the controller take every sample instant t_k ≤ t with the inputs set
// before the call (the controller samples at the start of the communication step), then the FMU's time
// becomes t + h. motor_torque after doStep is the torque to hold over [t, t + h): a master that steps this
// FMU before the string (Gauss-Seidel) applies it without delay; a Jacobi master one step late.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "drillstring/controllers.hpp"
#include "models/table_driven/table_instance.hpp"

namespace drillstring::fmu {

inline constexpr const char* kControllerModelIdentifier = "TopDriveController";
inline constexpr const char* kControllerModelDescription =
    "Top-drive controllers of drill strings: stiff PI speed control, tuned PI (SoftTorque/SoftSpeed) and "
    "impedance matching (ZTorque), discrete-time with a zero-order hold (drillstring core)";

// GUID / instantiationToken: a hash of the controller variable table.
std::string controller_instantiation_token();

// What TableInstance needs of the controllers (see table_instance.hpp).
struct ControllerModel {
    using Parameters = ControllerParameters;
    using Law = Controller;
    using LawState = ControllerState;
    static constexpr std::size_t kInputCount = 3;  // setpoint.speed, measured.speed, measured.torque
    using Inputs = std::array<double, kInputCount>;
    static constexpr StateFormat kStateFormat{"DSTDCST", 2, kControllerModelIdentifier};

    static const ControllerVariable* variables() { return controller_variables(); }
    static std::size_t variable_count() { return controller_variable_count(); }
    static std::string token() { return controller_instantiation_token(); }
    // The controller's sample grid starts at its first step, not at the start time.
    static std::unique_ptr<Controller> make(const ControllerParameters& p, double) {
        return std::make_unique<Controller>(p);
    }
    static std::unique_ptr<Controller> restore(const ControllerParameters& p, const ControllerState& s) {
        auto c = std::make_unique<Controller>(p);
        c->set_state(s);  // checks that it fits (delay line)
        return c;
    }
    static double time_scale(const ControllerParameters& p, double) { return p.sample_period; }
    static void step(Controller& c, double t, const Inputs& in) { c.step(t, in[0], in[1], in[2]); }
    static double output(const Controller* c, const Inputs& in, const ControllerVariable& v) {
        if (!c) return 0.0;  // nothing sampled before the first doStep
        if (std::strcmp(v.name, "motor_torque") == 0) return c->output();
        if (!c->state().started) return in[0];  // controller.speed_command: the set-point until sampled
        return c->state().speed_command;
    }
    static void describe(std::ostream& os, const Controller& c, double) {
        const ControllerTuning& t = c.tuning();
        os << "controller.type " << c.parameters().type << ", kp = " << t.kp << " N.m.s/rad, ki = " << t.ki
           << " N.m/rad, sample period " << c.parameters().sample_period << " s, delay " << t.delay_samples
           << " samples";
    }
    static std::vector<std::uint8_t> serialize(const ControllerState& s) { return drillstring::serialize(s); }
    static ControllerState deserialize(const std::uint8_t* data, std::size_t size) {
        return deserialize_controller_state(data, size);
    }
};

using ControllerInstance = TableInstance<ControllerModel>;
extern template class TableInstance<ControllerModel>;  // compiled once, in controller_model.cpp

}  // namespace drillstring::fmu
