// The full dynamic state of a simulation: a copyable value type. Getting/setting an FMU state is a copy
// of it; serialising writes versioned little-endian bytes that restore the same state bit for bit.
#pragma once
#include <cstdint>
#include <vector>

#include "axial.hpp"
#include "io_types.hpp"

namespace drillstring {

struct State {
    std::int64_t step = 0;     // time = start_time + step·dt, never an accumulated sum
    double start_time = 0.0;   // s
    // α, β in each segment (N): on the diamond lattice a segment carries one of them at a time (the one the
    // node active at the last step sent into it); the other is 0 (wave.hpp).
    std::vector<double> down;  // α, travelling towards the bit
    std::vector<double> up;    // β, travelling towards the top
    std::vector<double> speed;  // ω at each node (N + 1)
    double top_wave_torque = 0.0;  // wave torque at the top node after the last step
    double bit_wave_torque = 0.0;  // wave torque at the bit node after the last step
    double top_torque = 0.0;       // reported topdrive.torque
    double bit_torque = 0.0;       // reported bit.torque
    double top_angle = 0.0, bit_angle = 0.0;  // rad
    double top_side_friction = 0.0, bit_side_friction = 0.0;  // end-node side-friction reactions, N·m
    // Motor torque held over the last step the top node was inactive (the top-drive inertia integrates the
    // motor torque over both steps between its updates).
    double top_pending_motor_torque = 0.0;
    Inputs inputs;                 // held inputs
    AxialState axial;              // axial waves and bit history (empty when axial.enabled = 0)

    bool operator==(const State& o) const;
};

// dst = src, every field (those operator== compares), but a container only when either side holds
// something: a simulator's own state keeps its waves in the lattice, so most of its containers are empty,
// and the look-ahead copies the state at every communication point.
void assign_state(State& dst, const State& src);

inline constexpr std::uint32_t kStateFormatVersion = 4;

// `grid_key` identifies the grid the state belongs to (node count and time step); restoring into a
// simulator with another grid is refused with StateError.
std::vector<std::uint8_t> serialize(const State& s, std::uint64_t grid_key);
State deserialize(const std::uint8_t* data, std::size_t size, std::uint64_t grid_key);

}  // namespace drillstring
