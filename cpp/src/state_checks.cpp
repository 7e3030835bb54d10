// What Simulator::set_state checks before it takes a state from outside (a copy held by a caller, bytes
// from a file or an FMU importer), and the finiteness check after each step. The state must be one this
// simulator could have reached: sized for its grids, a step count within the limits with a finite time,
// every value finite, the bit history within the bit updates taken, inputs in range. The first field that
// is wrong is named; nothing is changed.
#include <cmath>
#include <sstream>
#include <string>

#include "drillstring/errors.hpp"
#include "drillstring/limits.hpp"
#include "drillstring/simulator.hpp"
#include "format_number.hpp"

namespace drillstring {
namespace {

std::string g(double x) { return format_number(x, 17); }

void require_size(const char* field, std::size_t got, std::size_t want, const char* grid) {
    if (got != want)
        throw StateError(std::string("state: ") + field + " has " + std::to_string(got) + " values, the " + grid +
                         " grid " + std::to_string(want) + " (a state of another grid)");
}

void require_finite(const char* field, double x) {
    if (!std::isfinite(x)) throw StateError(std::string("state: ") + field + " is not finite (" + g(x) + ")");
}

template <class Values>
void require_finite_values(const char* field, const Values& v) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            throw StateError(std::string("state: ") + field + "[" + std::to_string(i) + "] is not finite (" + g(v[i]) +
                             ")");
}

}  // namespace

void Simulator::check_state(const State& s) const {
    if (s.step < 0 || static_cast<double>(s.step) > kMaxStepCount)
        throw StateError("state: step count " + std::to_string(s.step) + " is not in [0, 9e15]");
    if (!std::isfinite(s.start_time)) throw StateError("state: start time is not finite (" + g(s.start_time) + ")");
    const double t = s.start_time + static_cast<double>(s.step) * grid_.dt;
    if (!std::isfinite(t))
        throw StateError("state: start time " + g(s.start_time) + " and step count " + std::to_string(s.step) +
                         " give a time that is not finite");
    require_size("down", s.down.size(), grid_.segments, "torsional");
    require_size("up", s.up.size(), grid_.segments, "torsional");
    require_size("speed", s.speed.size(), grid_.nodes(), "torsional");
    require_finite_values("down", s.down);
    require_finite_values("up", s.up);
    require_finite_values("speed", s.speed);
    const std::pair<const char*, double> scalars[] = {
        {"top_wave_torque", s.top_wave_torque}, {"bit_wave_torque", s.bit_wave_torque},
        {"top_torque", s.top_torque},           {"bit_torque", s.bit_torque},
        {"top_angle", s.top_angle},             {"bit_angle", s.bit_angle},
        {"top_side_friction", s.top_side_friction}, {"bit_side_friction", s.bit_side_friction},
        {"top_pending_motor_torque", s.top_pending_motor_torque}};
    for (const auto& [field, x] : scalars) require_finite(field, x);
    try {
        validate(s.inputs);
    } catch (const ParameterError& e) {
        throw StateError(std::string("state: input ") + e.what());
    }
    const AxialState& a = s.axial;
    const std::size_t na = axial() ? agrid_.segments : 0, nna = axial() ? agrid_.nodes() : 0;
    const char* agrid = axial() ? "axial" : "(disabled) axial";
    require_size("axial.down", a.down.size(), na, agrid);
    require_size("axial.up", a.up.size(), na, agrid);
    require_size("axial.speed", a.speed.size(), nna, agrid);
    require_size("axial.reaction", a.reaction.size(), nna, agrid);
    require_finite_values("axial.down", a.down);
    require_finite_values("axial.up", a.up);
    require_finite_values("axial.speed", a.speed);
    require_finite_values("axial.reaction", a.reaction);
    const std::pair<const char*, double> axial_scalars[] = {
        {"axial.bit_position", a.bit_position},   {"axial.top_position", a.top_position},
        {"axial.hook_load", a.hook_load},         {"axial.bit_weight", a.bit_weight},
        {"axial.depth_of_cut", a.depth_of_cut},   {"axial.cutting_delay", a.cutting_delay},
        {"axial.contact_force", a.contact_force}, {"axial.bit_torque_capacity", a.bit_torque_capacity},
        {"axial.side_friction", a.side_friction}};
    for (const auto& [field, x] : axial_scalars) require_finite(field, x);
    // The regenerative bit's history: one (angle, position) sample per bit update, the newest no later
    // than the bit updates of the steps taken; no history for the other bit models.
    if (a.history_angle.size() != a.history_position.size())
        throw StateError("state: axial.history_angle has " + std::to_string(a.history_angle.size()) +
                         " samples, axial.history_position " + std::to_string(a.history_position.size()));
    const bool regenerative = axial() && params_.bit_model == static_cast<int>(BitModel::Regenerative);
    if (!regenerative && !a.history_angle.empty())
        throw StateError("state: axial.history_angle holds " + std::to_string(a.history_angle.size()) +
                         " samples, but only the regenerative bit (bit.model 2 with axial waves) keeps a history");
    require_finite_values("axial.history_angle", a.history_angle);
    require_finite_values("axial.history_position", a.history_position);
    const std::int64_t updates = bit_update_index(s.step);
    if (a.history_first_step < 0 || a.history_first_step > updates ||
        (!a.history_angle.empty() &&
         static_cast<double>(a.history_first_step) + static_cast<double>(a.history_angle.size()) - 1.0 >
             static_cast<double>(updates)))
        throw StateError("state: axial.history_first_step " + std::to_string(a.history_first_step) + " with " +
                         std::to_string(a.history_angle.size()) + " samples is not within the " +
                         std::to_string(updates) + " bit updates of the " + std::to_string(s.step) + " steps taken");
}

namespace {

// The tests combined by bits, not by branches (&&) or a sum (a chain of additions' latencies), in registers.
template <class... T>
bool all_finite(T... x) {
    return (static_cast<unsigned>(std::isfinite(x)) & ...) != 0u;
}

}  // namespace

void Simulator::check_finite_ends() const {
    const State& s = state_;
    if (all_finite(speed_.front(), s.top_torque, s.top_angle, speed_.back(), s.bit_torque, s.bit_angle,
                   s.top_side_friction, s.bit_side_friction, s.axial.hook_load, s.axial.bit_weight,
                   s.axial.bit_position, s.axial.top_position, s.axial.side_friction))
        return;
    report_divergence();
}

void Simulator::report_divergence() const {
    const State& s = state_;
    const std::pair<const char*, double> values[] = {
        {"topdrive.speed", speed_.front()}, {"topdrive.torque", s.top_torque}, {"topdrive.angle", s.top_angle},
        {"bit.speed", speed_.back()},       {"bit.torque", s.bit_torque},      {"bit.angle", s.bit_angle},
        {"the top side-friction torque", s.top_side_friction},
        {"the bit side-friction torque", s.bit_side_friction},
        {"hook.load", s.axial.hook_load},    {"bit.weight", s.axial.bit_weight}, {"bit.depth", s.axial.bit_position},
        {"the block position", s.axial.top_position},
        {"side_friction.axial_force", s.axial.side_friction}};  // the sum over every axial node
    for (const auto& [name, x] : values)
        if (!std::isfinite(x)) {
            std::ostringstream os;
            os.precision(10);
            os << "the simulation diverged at step " << s.step << " (t = " << time() << " s): " << name << " = " << x
               << " (inputs: topdrive.motor_torque = " << s.inputs.motor_torque
               << ", topdrive.speed_command = " << s.inputs.speed_command << "); reset or restore a state to go on";
            throw DivergenceError(os.str());
        }
}

}  // namespace drillstring
