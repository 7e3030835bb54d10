// Wave transport: travel time, reflection/transmission at an impedance jump, lossless energy and shape.
#include <algorithm>
#include <cmath>

#include "drillstring/simulator.hpp"
#include "harness.hpp"
#include "test_helpers.hpp"

using namespace drillstring;

TEST(travel_time_is_exact) {
    // Sections of different material (different wave speeds): the speed step at the top reaches the free
    // bit exactly Σ n_i·dt later, and Σ n_i·dt = Σ L_i/c_i (the grid's time step makes the total exact).
    Parameters p = testing_support::lossless();
    p.sections = {{"steel", 1234.0, 0.127, 0.108, 7850.0, 79.3e9}, {"alloy", 321.0, 0.16, 0.07, 2800.0, 26e9}};
    Simulator sim(p);
    const double exact = p.sections[0].travel_time() + p.sections[1].travel_time();
    Inputs in;
    in.speed_command = 1.0;
    sim.set_inputs(in);
    double start = -1.0, arrival = -1.0;
    for (int n = 0; n < 100000 && arrival < 0.0; ++n) {
        sim.step();
        if (start < 0.0 && sim.outputs().topdrive_speed != 0.0) start = sim.time();
        if (sim.outputs().bit_speed != 0.0) arrival = sim.time();
    }
    CHECK(arrival > 0.0);
    CHECK_NEAR(arrival - start, static_cast<double>(sim.grid().segments) * sim.dt(), 1e-9 * exact);
    CHECK_NEAR(static_cast<double>(sim.grid().segments) * sim.dt(), exact, 1e-12 * exact);
}

TEST(reflection_and_transmission_at_impedance_jump) {
    Parameters p = testing_support::lossless();
    p.pipe_length = 500.0;
    p.bha_length = 300.0;
    Simulator sim(p);
    const double z1 = sim.grid().sections[0].impedance, z2 = sim.grid().sections[1].impedance;
    const std::size_t joint = sim.grid().sections[1].first_segment;
    // A speed pulse at the top for one update (the top node is active at even steps) launches α = 2·ζ1·Ω
    // into segment 0.
    Inputs in;
    in.speed_command = 1.0;
    sim.set_inputs(in);
    sim.step(2);
    in.speed_command = 0.0;
    sim.set_inputs(in);
    const double incident = sim.state().down[0];
    CHECK_NEAR(incident, 2.0 * z1, 1e-9 * z1);
    // After `joint` more steps the pulse has crossed the joint: transmitted α just below, reflected β above.
    sim.step(static_cast<std::int64_t>(joint));
    CHECK_NEAR(sim.state().down[joint] / incident, 2.0 * z2 / (z1 + z2), 1e-12);
    CHECK_NEAR(sim.state().up[joint - 1] / incident, (z2 - z1) / (z2 + z1), 1e-12);
}

TEST(lossless_pulse_keeps_shape_and_energy_over_100_round_trips) {
    Parameters p = testing_support::lossless(1000.0, 10.0);
    Simulator sim(p);
    State s = sim.state();
    const std::size_t n = s.down.size();
    for (std::size_t j = 0; j < n; j += 2) {  // a smooth down-going pulse in the upper third (α at even j at step 0)
        const double x = (static_cast<double>(j) - 20.0) / 5.0;
        s.down[j] = 1000.0 * std::exp(-x * x);
    }
    sim.set_state(s);
    const double e0 = sim.outputs().string_energy;
    // Fixed top reflects α → β unchanged, free bit β = −α: after an even number of round trips (2N steps
    // each) the pulse is back, unchanged.
    sim.step(static_cast<std::int64_t>(100 * 2 * n));
    double worst = 0.0;
    for (std::size_t j = 0; j < n; ++j) worst = std::max(worst, std::abs(sim.state().down[j] - s.down[j]));
    CHECK(worst <= 1e-9 * 1000.0);
    CHECK_NEAR(sim.outputs().string_energy, e0, 1e-12 * e0);
}

TEST(lumped_inertias_reflect_without_numerical_loss) {
    // Top-drive inertia (no motor torque) and bit inertia: the trapezoidal rule is an all-pass reflection,
    // so the energy neither drifts nor decays over many round trips.
    Parameters p = testing_support::lossless(1000.0, 10.0);
    p.topdrive_mode = static_cast<int>(TopDriveMode::MotorTorque);
    p.topdrive_inertia = 500.0;
    p.bit_inertia = 50.0;
    Simulator sim(p);
    State s = sim.state();
    for (std::size_t j = 0; j < s.down.size(); j += 2) {
        const double x = (static_cast<double>(j) - 50.0) / 3.0;
        s.down[j] = 1000.0 * std::exp(-x * x);
    }
    sim.set_state(s);
    const double e0 = sim.outputs().string_energy;
    double lo = e0, hi = e0;
    for (int k = 0; k < 200; ++k) {
        sim.step(100);
        const double e = sim.outputs().string_energy;
        lo = std::min(lo, e);
        hi = std::max(hi, e);
    }
    CHECK((hi - lo) <= 1e-10 * e0);  // round-off only
}
