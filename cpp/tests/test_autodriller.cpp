// The autodriller (drillstring/autodriller.hpp): the velocity-form loops and their sample grid, the most
// restrictive loop winning with the velocity and rate limits, the parameter checks, the table and the state.
#include <cmath>
#include <set>
#include <string>

#include "drillstring/autodriller.hpp"
#include "drillstring/errors.hpp"
#include "harness.hpp"

using namespace drillstring;

namespace {
// Unfiltered, no limits in the way: the loops' arithmetic shows.
AutoDrillerParameters plain() {
    AutoDrillerParameters p;
    p.sample_period = 0.5;
    p.filter_time = 0.0;
    p.max_acceleration = 0.0;
    p.max_velocity = 10.0;
    p.min_velocity = -10.0;
    p.wob_kp = 1e-6;
    p.wob_ki = 1e-7;
    p.torque_kp = 1e-5;
    p.torque_ki = 1e-6;
    return p;
}
AutoDrillerInputs at(double wob_sp, double hook, double torque = 0.0, double depth = 0.0) {
    AutoDrillerInputs in;
    in.setpoint_weight_on_bit = wob_sp;
    in.hook_load = hook;
    in.torque = torque;
    in.bit_depth = depth;
    return in;
}
}  // namespace

TEST(autodriller_wob_loop_is_a_pi_with_reset_feedback_on_the_start_time_grid) {
    AutoDriller a(plain(), 1.0);
    CHECK(a.output() == 0.0);
    const double lag = std::exp(-0.5 * 1e-7 / 1e-6);  // e^{−T/T_i}, T_i = K_p/K_i = 10 s
    // First sample at t0 = 1: H_off = 1e6 taken from it, W = 0, e = 1e4: v = K_p·e + R, R = 0.
    const double v0 = a.step(1.0, at(1e4, 1e6));
    CHECK(a.state().off_bottom_hook_load == 1e6);
    CHECK(v0 == 1e-6 * 1e4);
    double reset = v0 + (0.0 - v0) * lag;
    CHECK(a.state().reset_wob == reset);
    CHECK(a.step(1.3, at(1e4, 0.0)) == v0);  // between instants: held
    // t = 1.5: W = 1e6 − 995e3 = 5e3, e = 5e3.
    const double v1 = a.step(1.5, at(1e4, 995e3));
    CHECK(v1 == 1e-6 * 5e3 + reset);
    reset = v1 + (reset - v1) * lag;
    CHECK(a.state().loop == static_cast<int>(AutoDrillerLoop::WeightOnBit));
    // t = 2.7: instants 2.0 and 2.5 due, each with the same inputs.
    const double v2 = 1e-6 * 5e3 + reset;
    reset = v2 + (reset - v2) * lag;
    CHECK(a.step(2.7, at(1e4, 995e3)) == 1e-6 * 5e3 + reset);
    CHECK(a.state().samples == 4);
    // Alone and unlimited the loop is a PI: at a constant error the velocity grows by K_p(1 − lag)·e per
    // sample once the reset has caught up (here e = 5e3: the ramp of an integral gain ≈ K_i).
    AutoDriller r(plain());
    double prev = r.step(0.0, at(5e3, 0.0)), step = 0.0;
    for (int k = 1; k < 400; ++k) {
        const double v = r.step(0.5 * k, at(5e3, 0.0));
        step = v - prev;
        prev = v;
    }
    CHECK(std::fabs(step - 1e-6 * (1.0 - lag) * 5e3) < 1e-12);
}

TEST(autodriller_most_restrictive_loop_wins_then_the_limits) {
    AutoDrillerParameters p = plain();
    p.torque_limit = 5e3;
    AutoDriller a(p);
    a.step(0.0, at(1e4, 1e6, 4e3));  // WOB and torque loops both propose 0.01: a tie keeps the first, WOB
    CHECK(a.state().loop == static_cast<int>(AutoDrillerLoop::WeightOnBit));
    a.step(0.5, at(1e4, 1e6, 6e3));  // torque over the limit: the torque loop wins and slows the block
    CHECK(a.state().loop == static_cast<int>(AutoDrillerLoop::Torque));
    CHECK(a.output() < 0.0);
    // A loop far from its limit proposes far above the applied velocity: noise on it is not selected.
    a.step(1.0, at(1e4, 1e6, 1e3));
    CHECK(a.state().loop == static_cast<int>(AutoDrillerLoop::WeightOnBit));
    // ROP mode with the WOB set-point as a limit: 0 disables it.
    p = plain();
    p.mode = static_cast<int>(AutoDrillerMode::RateOfPenetration);
    p.rop_kp = 1.0;
    p.rop_ki = 0.0;
    AutoDriller r(p);
    AutoDrillerInputs in = at(0.0, 1e6);
    in.setpoint_rate_of_penetration = 0.01;
    CHECK(r.step(0.0, in) == 0.01);
    CHECK(r.state().loop == static_cast<int>(AutoDrillerLoop::RateOfPenetration));
    // velocity and rate limits, and no windup: the reset follows the velocity applied
    p = plain();
    p.max_velocity = 1e-3;
    p.max_acceleration = 1e-3;  // 5e-4 per sample
    AutoDriller l(p);
    CHECK(l.step(0.0, at(1e5, 1e6)) == 5e-4);   // the loop asks 0.1: rate limit
    CHECK(l.step(0.5, at(1e5, 1e6)) == 1e-3);   // velocity limit
    CHECK(l.step(1.0, at(1e5, 1e6)) == 1e-3);
    CHECK(l.state().reset_wob < 1e-3);          // not wound up beyond the velocity applied
    // set-point reached: the proposal is the reset (< 5e-4), the rate limit holds the block at 5e-4
    CHECK(std::fabs(l.step(1.5, at(1e5, 9e5)) - 5e-4) < 1e-18);
}

TEST(autodriller_parameters_are_checked_naming_them_and_their_range) {
    AutoDrillerParameters p;
    p.sample_period = 0.0;
    CHECK_THROWS_NAMING(AutoDriller{p}, ParameterError, "autodriller.sample_period: must be in (0, 3600], got 0");
    p = AutoDrillerParameters{};
    p.mode = 2;
    CHECK_THROWS_NAMING(AutoDriller{p}, ParameterError, "autodriller.mode: must be in [0, 1], got 2");
    p = AutoDrillerParameters{};
    p.wob_kp = 0.0;
    CHECK_THROWS_NAMING(AutoDriller{p}, ParameterError, "autodriller.wob_kp: must be in (0, 1]");
    p = AutoDrillerParameters{};
    p.min_velocity = 0.5;
    CHECK_THROWS_NAMING(AutoDriller{p}, ParameterError, "autodriller.min_velocity: must be at most");
    p = AutoDrillerParameters{};
    p.torque_limit = NAN;
    CHECK_THROWS_NAMING(AutoDriller{p}, ParameterError, "autodriller.torque_limit: must be finite");
    AutoDrillerParameters q;
    CHECK_THROWS_NAMING(set_autodriller_parameter(q, *find_autodriller_variable("autodriller.mode"), 0.5),
                        ParameterError, "autodriller.mode: must be an integer");
    AutoDriller a(q, 2.0);
    AutoDrillerInputs in;
    in.hook_load = INFINITY;
    CHECK_THROWS_NAMING(a.step(2.0, in), ParameterError, "measured.hook_load: must be finite");
    CHECK_THROWS_NAMING(a.step(1.0, AutoDrillerInputs{}), ParameterError, "time: must not be before the start time");
    a.step(3.0, AutoDrillerInputs{});
    CHECK_THROWS_NAMING(a.step(2.5, AutoDrillerInputs{}), ParameterError, "time: must not go back");
    CHECK_THROWS_NAMING(a.step(1e7, AutoDrillerInputs{}), ParameterError, "more than 1e7 sample periods");
}

TEST(autodriller_table_is_unique_and_maps_onto_the_parameters) {
    std::set<std::string> names;
    int inputs = 0, outputs = 0;
    const AutoDrillerParameters defaults;
    for (std::size_t i = 0; i < autodriller_variable_count(); ++i) {
        const AutoDrillerVariable& v = autodriller_variables()[i];
        CHECK(names.insert(v.name).second);
        CHECK(find_autodriller_variable(v.name) == &v);
        if (v.causality == AutoDrillerCausality::Parameter) {
            CHECK((v.parameter != nullptr) != (v.integer_parameter != nullptr));
            CHECK(get_autodriller_parameter(defaults, v) == v.start);
        }
        inputs += v.causality == AutoDrillerCausality::Input;
        outputs += v.causality == AutoDrillerCausality::Output;
    }
    CHECK(inputs == 6 && outputs == 5);
    for (const char* n : {"setpoint.weight_on_bit", "setpoint.rate_of_penetration", "measured.hook_load",
                          "measured.torque", "measured.bit_depth", "hoist.velocity", "autodriller.mode",
                          "autodriller.torque_limit", "autodriller.off_bottom_hook_load", "autodriller.sample_period"})
        CHECK(find_autodriller_variable(n) != nullptr);
    validate(defaults);
}

TEST(autodriller_state_round_trips_through_serialisation) {
    AutoDrillerParameters p;
    p.torque_limit = 6e3;
    AutoDriller a(p, 0.25);
    auto inputs = [](int k) {
        return at(3e4, 1.2e6 - 2e3 * k, 5e3 + 2e3 * std::sin(0.4 * k), 1e-3 * k);
    };
    for (int k = 0; k < 37; ++k) a.step(0.25 + 0.07 * k, inputs(k));
    const auto bytes = serialize(a.state());
    AutoDriller b(p, 0.0);
    b.set_state(deserialize_autodriller_state(bytes.data(), bytes.size()));
    CHECK(b.state() == a.state());
    for (int k = 37; k < 80; ++k) CHECK(a.step(0.25 + 0.07 * k, inputs(k)) == b.step(0.25 + 0.07 * k, inputs(k)));
    CHECK(a.state() == b.state());
    auto cut = bytes;
    cut.pop_back();
    CHECK_THROWS_NAMING(deserialize_autodriller_state(cut.data(), cut.size()), StateError, "truncated");
    auto bad = bytes;
    bad[0] = 'X';
    CHECK_THROWS_NAMING(deserialize_autodriller_state(bad.data(), bad.size()), StateError, "bad magic");
    AutoDrillerState s = a.state();
    s.output = 1.0;  // above autodriller.max_velocity
    CHECK_THROWS_NAMING(b.set_state(s), StateError, "outside");
    s = a.state();
    s.loop = 7;
    CHECK_THROWS_NAMING(b.set_state(s), StateError, "unknown loop");
    s = a.state();
    s.torque = NAN;
    CHECK_THROWS_NAMING(b.set_state(s), StateError, "non-finite");
}
