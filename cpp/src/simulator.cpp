#include "drillstring/simulator.hpp"

#include <cmath>
#include <cstring>

#include "drillstring/boundary.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/friction.hpp"
#include "drillstring/wave.hpp"

namespace drillstring {

Simulator::Simulator(Parameters p, double start_time)
    : params_(std::move(p)), grid_(build_grid(params_)), bit_law_(make_bit_law(params_)) {
    reset(start_time);
}

Simulator::Simulator(const Simulator& o)
    : params_(o.params_), grid_(o.grid_), bit_law_(make_bit_law(o.params_)), state_(o.state_), waves_(o.waves_) {}

Simulator& Simulator::operator=(const Simulator& o) {
    if (this != &o) {
        Simulator copy(o);
        *this = std::move(copy);
    }
    return *this;
}

void Simulator::reset(double start_time) {
    if (!std::isfinite(start_time)) throw ParameterError("start_time", "must be finite");
    const Inputs held = state_.inputs;
    const std::size_t n = grid_.segments;
    const double w0 = params_.initial_speed;
    state_ = State{};
    state_.start_time = start_time;
    state_.inputs = held;
    std::vector<double> down(n), up(n);
    for (std::size_t j = 0; j < n; ++j) {  // rigid rotation, zero torque: α = ζΩ0, β = −ζΩ0
        down[j] = grid_.seg_impedance[j] * w0;
        up[j] = -grid_.seg_impedance[j] * w0;
    }
    waves_.assign(down, up);
    state_.speed.assign(grid_.nodes(), w0);
}

void Simulator::set_inputs(const Inputs& in) {
    validate(in);
    state_.inputs = in;
}

void Simulator::step() {
    const std::size_t n = grid_.segments;
    State& s = state_;
    const double w_top_old = s.speed.front(), w_bit_old = s.speed.back();
    double* A = waves_.step_window_down();
    double* B = waves_.step_window_up();
    // Boundaries read the invariants arriving at them (B[0] at the top, A[N] at the bit); interior nodes
    // 1..N−1 never touch those slots, nor the ones the boundaries write (A[0], B[N]).
    const EndNodeResult top = solve_top(params_, grid_, s.inputs, B[0], w_top_old, s.top_wave_torque);
    const EndNodeResult bit = solve_bit(params_, grid_, *bit_law_, s.inputs, A[n], w_bit_old, s.bit_wave_torque);
    // Interior: transport + node solve with side friction (wave.hpp).
    update_interior(grid_, A, B, s.speed.data(), params_.side_friction_transition_speed);
    A[0] = top.outgoing;
    B[n] = bit.outgoing;
    waves_.finish_step();
    s.speed.front() = top.omega;
    s.speed.back() = bit.omega;
    s.top_wave_torque = top.wave_torque;
    s.bit_wave_torque = bit.wave_torque;
    s.top_torque = top.torque;
    s.top_side_friction = top.side_friction;
    s.bit_side_friction = bit.side_friction;
    s.bit_torque = bit.torque;
    s.top_angle += 0.5 * grid_.dt * (w_top_old + top.omega);
    s.bit_angle += 0.5 * grid_.dt * (w_bit_old + bit.omega);
    ++s.step;
}

void Simulator::step(std::int64_t count) {
    for (std::int64_t i = 0; i < count; ++i) step();
}

std::int64_t Simulator::advance_to(double t) {
    if (!std::isfinite(t)) throw ParameterError("time", "must be finite");
    const double steps = std::floor((t - state_.start_time) / grid_.dt + 1e-9);
    const std::int64_t target = static_cast<std::int64_t>(steps);
    const std::int64_t todo = target - state_.step;
    if (todo > 0) step(todo);
    return todo > 0 ? todo : 0;
}

Outputs Simulator::outputs() const {
    const State& s = state_;
    const std::size_t n = grid_.segments;
    Outputs o;
    o.topdrive_speed = s.speed.front();
    o.bit_speed = s.speed.back();
    o.topdrive_torque = s.top_torque;
    o.bit_torque = s.bit_torque;
    o.topdrive_angle = s.top_angle;
    o.bit_angle = s.bit_angle;
    o.string_twist = s.top_angle - s.bit_angle;
    o.bit_stuck = s.speed.back() == 0.0 ? 1.0 : 0.0;
    // Side friction: interior nodes carry the torque imbalance across them (C_d·sgn ω when sliding, the
    // holding reaction when stuck); the end nodes' reactions were recorded by their solves.
    double friction = s.top_side_friction + s.bit_side_friction, energy = 0.0;
    std::size_t stuck = (s.speed.front() == 0.0) + (s.speed.back() == 0.0);
    for (std::size_t j = 1; j < n; ++j) {
        const double w = s.speed[j];
        const double above = waves_.up(j - 1) + grid_.seg_impedance[j - 1] * w;
        const double below = waves_.down(j) - grid_.seg_impedance[j] * w;
        friction += above - below - grid_.node_viscous[j] * w;
        stuck += (w == 0.0);
    }
    for (std::size_t j = 0; j < n; ++j)
        energy += (waves_.down(j) * waves_.down(j) + waves_.up(j) * waves_.up(j)) / (4.0 * grid_.seg_impedance[j]);
    energy *= grid_.dt;
    // A lumped inertia under the trapezoidal rule stores ½·I·(ω + u·dt/(2I))², u the torque driving it
    // through the waves: the energy its discretisation conserves exactly (its wave-digital form).
    auto lumped = [&](double inertia, double omega, double u) {
        if (inertia <= 0.0) return 0.0;
        const double v = omega + u * grid_.dt / (2.0 * inertia);
        return 0.5 * inertia * v * v;
    };
    if (params_.topdrive_mode == static_cast<int>(TopDriveMode::MotorTorque))
        energy += lumped(params_.topdrive_inertia, o.topdrive_speed, s.inputs.motor_torque - s.top_wave_torque);
    energy += lumped(params_.bit_inertia, o.bit_speed, s.bit_wave_torque);
    o.side_friction_torque = friction;
    o.string_stuck_fraction = static_cast<double>(stuck) / static_cast<double>(n + 1);
    o.string_energy = energy;
    return o;
}

Profile Simulator::profile() const {
    const std::size_t n = grid_.segments;
    Profile p;
    p.depth = grid_.node_depth;
    p.speed = state_.speed;
    p.torque.resize(n + 1);
    for (std::size_t j = 0; j < n; ++j) p.torque[j] = waves_.down(j) - grid_.seg_impedance[j] * state_.speed[j];
    p.torque[n] = waves_.up(n - 1) + grid_.seg_impedance[n - 1] * state_.speed[n];
    p.torque[0] = state_.top_torque;
    return p;
}

std::uint64_t Simulator::grid_key() const {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &grid_.dt, sizeof bits);
    return bits ^ (static_cast<std::uint64_t>(grid_.segments) * 0x9e3779b97f4a7c15ull);
}

State Simulator::state() const {
    State s = state_;
    s.down = waves_.down_vector();
    s.up = waves_.up_vector();
    return s;
}

void Simulator::set_state(const State& s) {
    if (s.down.size() != grid_.segments || s.up.size() != grid_.segments || s.speed.size() != grid_.nodes())
        throw StateError("state belongs to a grid of another size");
    validate(s.inputs);
    for (const auto* v : {&s.down, &s.up, &s.speed})
        for (double x : *v)
            if (!std::isfinite(x)) throw StateError("state holds a non-finite value");
    state_ = s;
    waves_.assign(s.down, s.up);
    state_.down.clear();
    state_.up.clear();
}

std::vector<std::uint8_t> Simulator::serialize_state() const { return serialize(state(), grid_key()); }

void Simulator::deserialize_state(const std::uint8_t* data, std::size_t size) {
    set_state(deserialize(data, size, grid_key()));
}

}  // namespace drillstring
