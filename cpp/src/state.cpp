#include "drillstring/state.hpp"

#include <cstring>
#include <deque>
#include <string>

#include "drillstring/errors.hpp"

namespace drillstring {
namespace {

constexpr char kMagic[8] = {'D', 'S', 'S', 'T', 'A', 'T', 'E', '\0'};

// Little-endian writer/reader; the byte order of the host is checked at run time so the format is the
// same on every platform.
bool host_is_little_endian() {
    const std::uint16_t x = 1;
    unsigned char c;
    std::memcpy(&c, &x, 1);
    return c == 1;
}

struct Writer {
    std::vector<std::uint8_t> out;
    void raw(const void* p, std::size_t n) {
        const auto* b = static_cast<const std::uint8_t*>(p);
        if (host_is_little_endian()) {
            out.insert(out.end(), b, b + n);
        } else {
            for (std::size_t i = 0; i < n; ++i) out.push_back(b[n - 1 - i]);
        }
    }
    void u32(std::uint32_t v) { raw(&v, 4); }
    void u64(std::uint64_t v) { raw(&v, 8); }
    void f64(double v) { raw(&v, 8); }
    void vec(const std::vector<double>& v) {
        u64(v.size());
        for (double x : v) f64(x);
    }
    void deq(const std::deque<double>& v) {
        u64(v.size());
        for (double x : v) f64(x);
    }
};

struct Reader {
    const std::uint8_t* p;
    std::size_t left;
    void raw(void* dst, std::size_t n) {
        if (n > left) throw StateError("serialised state is truncated");
        auto* d = static_cast<std::uint8_t*>(dst);
        if (host_is_little_endian()) {
            std::memcpy(d, p, n);
        } else {
            for (std::size_t i = 0; i < n; ++i) d[i] = p[n - 1 - i];
        }
        p += n;
        left -= n;
    }
    std::uint32_t u32() { std::uint32_t v; raw(&v, 4); return v; }
    std::uint64_t u64() { std::uint64_t v; raw(&v, 8); return v; }
    double f64() { double v; raw(&v, 8); return v; }
    std::vector<double> vec() {
        const std::uint64_t n = u64();
        if (n > left / 8) throw StateError("serialised state is truncated");
        std::vector<double> v(n);
        for (auto& x : v) x = f64();
        return v;
    }
    std::deque<double> deq() {
        const std::vector<double> v = vec();
        return {v.begin(), v.end()};
    }
};

}  // namespace

bool State::operator==(const State& o) const {
    return step == o.step && start_time == o.start_time && down == o.down && up == o.up && speed == o.speed &&
           top_wave_torque == o.top_wave_torque && bit_wave_torque == o.bit_wave_torque &&
           top_torque == o.top_torque && bit_torque == o.bit_torque && top_angle == o.top_angle &&
           bit_angle == o.bit_angle && top_side_friction == o.top_side_friction &&
           bit_side_friction == o.bit_side_friction && inputs.motor_torque == o.inputs.motor_torque &&
           inputs.speed_command == o.inputs.speed_command && inputs.weight_on_bit == o.inputs.weight_on_bit &&
           inputs.hoist_velocity == o.inputs.hoist_velocity && inputs.hook_force == o.inputs.hook_force &&
           axial == o.axial;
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
                     s.top_side_friction, s.bit_side_friction,
                     s.inputs.motor_torque, s.inputs.speed_command, s.inputs.weight_on_bit,
                     s.inputs.hoist_velocity, s.inputs.hook_force})
        w.f64(x);
    const AxialState& a = s.axial;
    w.vec(a.down);
    w.vec(a.up);
    w.vec(a.speed);
    for (double x : {a.bit_position, a.top_position, a.hook_load, a.bit_weight, a.depth_of_cut, a.cutting_delay,
                     a.contact_force, a.bit_torque_capacity})
        w.f64(x);
    w.deq(a.history_angle);
    w.deq(a.history_position);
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
    s.inputs.motor_torque = r.f64();
    s.inputs.speed_command = r.f64();
    s.inputs.weight_on_bit = r.f64();
    s.inputs.hoist_velocity = r.f64();
    s.inputs.hook_force = r.f64();
    AxialState& a = s.axial;
    a.down = r.vec();
    a.up = r.vec();
    a.speed = r.vec();
    for (double* x : {&a.bit_position, &a.top_position, &a.hook_load, &a.bit_weight, &a.depth_of_cut,
                      &a.cutting_delay, &a.contact_force, &a.bit_torque_capacity})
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
