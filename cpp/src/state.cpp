#include "drillstring/state.hpp"

#include <cstring>
#include <deque>
#include <string>

#include "drillstring/bytes.hpp"
#include "drillstring/errors.hpp"

namespace drillstring {
namespace {

constexpr char kMagic[8] = {'D', 'S', 'S', 'T', 'A', 'T', 'E', '\0'};

using Writer = ByteWriter;  // little-endian, the same bytes on every host (bytes.hpp)
using Reader = ByteReader;

}  // namespace

bool State::operator==(const State& o) const {
    return step == o.step && start_time == o.start_time && down == o.down && up == o.up && speed == o.speed &&
           top_wave_torque == o.top_wave_torque && bit_wave_torque == o.bit_wave_torque &&
           top_torque == o.top_torque && bit_torque == o.bit_torque && top_angle == o.top_angle &&
           bit_angle == o.bit_angle && top_side_friction == o.top_side_friction &&
           bit_side_friction == o.bit_side_friction &&
           top_pending_motor_torque == o.top_pending_motor_torque && inputs.motor_torque == o.inputs.motor_torque &&
           inputs.speed_command == o.inputs.speed_command && inputs.weight_on_bit == o.inputs.weight_on_bit &&
           inputs.hoist_velocity == o.inputs.hoist_velocity && inputs.hook_force == o.inputs.hook_force &&
           axial == o.axial;
}

namespace {
// An empty-to-empty assignment of a vector or deque is still a call and a few branches each.
template <class C>
void assign_held(C& dst, const C& src) {
    if (!src.empty() || !dst.empty()) dst = src;
}
}  // namespace

void assign_state(State& d, const State& s) {
    d.step = s.step;
    d.start_time = s.start_time;
    assign_held(d.down, s.down);
    assign_held(d.up, s.up);
    assign_held(d.speed, s.speed);
    d.top_wave_torque = s.top_wave_torque;
    d.bit_wave_torque = s.bit_wave_torque;
    d.top_torque = s.top_torque;
    d.bit_torque = s.bit_torque;
    d.top_angle = s.top_angle;
    d.bit_angle = s.bit_angle;
    d.top_side_friction = s.top_side_friction;
    d.bit_side_friction = s.bit_side_friction;
    d.top_pending_motor_torque = s.top_pending_motor_torque;
    d.inputs = s.inputs;
    AxialState& a = d.axial;
    const AxialState& b = s.axial;
    assign_held(a.down, b.down);
    assign_held(a.up, b.up);
    assign_held(a.speed, b.speed);
    assign_held(a.reaction, b.reaction);
    a.bit_position = b.bit_position;
    a.top_position = b.top_position;
    a.hook_load = b.hook_load;
    a.bit_weight = b.bit_weight;
    a.depth_of_cut = b.depth_of_cut;
    a.cutting_delay = b.cutting_delay;
    a.contact_force = b.contact_force;
    a.bit_torque_capacity = b.bit_torque_capacity;
    a.side_friction = b.side_friction;
    assign_held(a.history_angle, b.history_angle);
    assign_held(a.history_position, b.history_position);
    a.history_first_step = b.history_first_step;
}

std::vector<std::uint8_t> serialize(const State& s, std::uint64_t grid_key) {
    Writer w;
    w.out.insert(w.out.end(), kMagic, kMagic + 8);
    w.u32(kStateFormatVersion);
    w.u64(grid_key);
    w.u64(static_cast<std::uint64_t>(s.step));
    w.f64(s.start_time);
    w.vec(s.down);
    w.vec(s.up);
    w.vec(s.speed);
    for (double x : {s.top_wave_torque, s.bit_wave_torque, s.top_torque, s.bit_torque, s.top_angle, s.bit_angle,
                     s.top_side_friction, s.bit_side_friction, s.top_pending_motor_torque,
                     s.inputs.motor_torque, s.inputs.speed_command, s.inputs.weight_on_bit,
                     s.inputs.hoist_velocity, s.inputs.hook_force})
        w.f64(x);
    const AxialState& a = s.axial;
    w.vec(a.down);
    w.vec(a.up);
    w.vec(a.speed);
    w.vec(a.reaction);
    for (double x : {a.bit_position, a.top_position, a.hook_load, a.bit_weight, a.depth_of_cut, a.cutting_delay,
                     a.contact_force, a.bit_torque_capacity, a.side_friction})
        w.f64(x);
    w.vec(a.history_angle);
    w.vec(a.history_position);
    w.u64(static_cast<std::uint64_t>(a.history_first_step));
    return std::move(w.out);
}

State deserialize(const std::uint8_t* data, std::size_t size, std::uint64_t grid_key) {
    if (data == nullptr || size < 8 || std::memcmp(data, kMagic, 8) != 0)
        throw StateError("not a drillstring state (bad magic bytes)");
    Reader r{data + 8, size - 8};
    const std::uint32_t version = r.u32();
    if (version != kStateFormatVersion)
        throw StateError("state format version " + std::to_string(version) + " is not supported (expected " +
                         std::to_string(kStateFormatVersion) + ")");
    if (r.u64() != grid_key) throw StateError("state belongs to a simulator with another grid or time step");
    State s;
    s.step = static_cast<std::int64_t>(r.u64());
    s.start_time = r.f64();
    s.down = r.vec();
    s.up = r.vec();
    s.speed = r.vec();
    s.top_wave_torque = r.f64();
    s.bit_wave_torque = r.f64();
    s.top_torque = r.f64();
    s.bit_torque = r.f64();
    s.top_angle = r.f64();
    s.bit_angle = r.f64();
    s.top_side_friction = r.f64();
    s.bit_side_friction = r.f64();
    s.top_pending_motor_torque = r.f64();
    s.inputs.motor_torque = r.f64();
    s.inputs.speed_command = r.f64();
    s.inputs.weight_on_bit = r.f64();
    s.inputs.hoist_velocity = r.f64();
    s.inputs.hook_force = r.f64();
    AxialState& a = s.axial;
    a.down = r.vec();
    a.up = r.vec();
    a.speed = r.vec();
    a.reaction = r.vec();
    for (double* x : {&a.bit_position, &a.top_position, &a.hook_load, &a.bit_weight, &a.depth_of_cut,
                      &a.cutting_delay, &a.contact_force, &a.bit_torque_capacity, &a.side_friction})
        *x = r.f64();
    a.history_angle = r.deq();
    a.history_position = r.deq();
    a.history_first_step = static_cast<std::int64_t>(r.u64());
    if (a.history_angle.size() != a.history_position.size())
        throw StateError("serialised state has bit histories of different lengths");
    if (r.left != 0) throw StateError("serialised state has trailing bytes");
    return s;
}

}  // namespace drillstring
