// Axial waves (axial.enabled = 1): travel time, reflection at an impedance jump, static hook load, state.
#include <cmath>

#include "drillstring/simulator.hpp"
#include "drillstring/state.hpp"
#include "harness.hpp"
#include "test_helpers.hpp"

using namespace drillstring;

namespace {

Parameters axial_case() {
    Parameters p = testing_support::lossless();
    p.axial_enabled = 1;
    p.axial_top_mode = static_cast<int>(AxialTopMode::HoistVelocity);
    p.damping_axial_viscous = 0.0;
    return p;
}

}  // namespace

TEST(axial_travel_time_is_exact_to_half_a_step_per_section) {
    Parameters p = axial_case();
    p.sections = {{"steel", 1234.0, 0.127, 0.108, 7850.0, 79.3e9, 0.0}, {"alloy", 321.0, 0.16, 0.07, 2800.0, 26e9, 72e9}};
    Simulator sim(p);
    const AxialGrid& g = sim.axial_grid();
    double grid_time = 0.0, exact = 0.0;
    for (const AxialSectionSpan& s : g.sections) {
        CHECK(std::abs(s.grid_travel_time - s.exact_travel_time) <= 0.5 * sim.dt() * (1 + 1e-12));
        grid_time += s.grid_travel_time;
        exact += s.exact_travel_time;
    }
    CHECK_NEAR(g.sections[0].impedance, p.sections[0].area() * std::sqrt(210e9 * 7850.0), 1e-9);
    CHECK_NEAR(g.sections[1].impedance, p.sections[1].area() * std::sqrt(72e9 * 2800.0), 1e-9);
    Inputs in;
    in.hoist_velocity = 0.1;
    sim.set_inputs(in);
    double arrival = -1.0;
    for (int n = 0; n < 100000 && arrival < 0.0; ++n) {
        sim.step();
        if (std::abs(sim.outputs().bit_rate_of_penetration) > 1e-6) arrival = sim.time();
    }
    CHECK(arrival > 0.0);
    // The command acts during the first step and leaves the top at t = dt.
    CHECK(std::abs(arrival - sim.dt() - grid_time) <= 1e-9);
    CHECK(std::abs(arrival - exact) <= 0.5 * sim.dt() * static_cast<double>(g.sections.size()));
}

TEST(axial_reflection_and_transmission_at_impedance_jump) {
    Parameters p = axial_case();
    p.pipe_length = 500.0;
    p.bha_length = 300.0;
    Simulator sim(p);
    const State rest = sim.state();  // static hanging state: the pulse is the difference (the model is linear)
    // At rest α = β = P; the lattice keeps one of them per segment (the other reads 0).
    auto rest_force = [&](std::size_t j) { return rest.axial.down[j] + rest.axial.up[j]; };
    const AxialGrid& g = sim.axial_grid();
    const double z1 = g.sections[0].impedance, z2 = g.sections[1].impedance;
    const std::size_t joint = g.sections[1].first_segment;
    Inputs in;
    in.hoist_velocity = 1.0;
    sim.set_inputs(in);
    // Until the axial top node has been active once (its lattice is shifted by N_a + N).
    const bool top_at_first_step = ((g.segments + sim.grid().segments + 1) & 1u) == 0;
    sim.step(top_at_first_step ? 1 : 2);
    in.hoist_velocity = 0.0;
    sim.set_inputs(in);
    const double incident = sim.state().axial.down[0] - rest_force(0);
    CHECK_NEAR(incident, 2.0 * z1, 1e-9 * z1);
    sim.step(static_cast<std::int64_t>(joint));
    const State s = sim.state();
    CHECK_NEAR((s.axial.down[joint] - rest_force(joint)) / incident, 2.0 * z2 / (z1 + z2), 1e-9);
    CHECK_NEAR((s.axial.up[joint - 1] - rest_force(joint - 1)) / incident, (z2 - z1) / (z2 + z1), 1e-9);
}

TEST(static_hook_load_is_buoyed_weight_minus_weight_on_bit) {
    Parameters p = axial_case();
    p.pipe_length = 2000.0;
    p.bha_length = 200.0;
    p.bit_model = static_cast<int>(BitModel::VelocityWeakening);  // with axial: a rigid bottom at the start depth
    p.damping_axial_viscous = 1.0;
    Simulator sim(p);
    const AxialGrid& g = sim.axial_grid();
    double weight = 0.0;
    for (const Section& s : p.effective_sections()) weight += s.buoyed_weight_per_length(p.mud_density) * s.length;
    CHECK_NEAR(g.total_weight, weight, 1e-9 * weight);
    CHECK_NEAR(sim.outputs().hook_load, weight, 1e-9 * weight);  // hanging, bit just touching
    CHECK_NEAR(sim.outputs().bit_weight, 0.0, 1e-9 * weight);
    Inputs in;
    in.hoist_velocity = 0.05;  // lower the block 5 cm: the bit takes weight
    sim.set_inputs(in);
    sim.advance_to(1.0);
    in.hoist_velocity = 0.0;
    sim.set_inputs(in);
    sim.advance_to(60.0);
    // Segments whose two end nodes are at rest keep a lossless two-step ringing (as in the torsional
    // grid): the mean over two steps is the static force.
    const Outputs o = sim.outputs();
    sim.step();
    const Outputs o2 = sim.outputs();
    CHECK(o.bit_weight > 1e3);
    CHECK_NEAR(0.5 * (o.hook_load + o2.hook_load + o.bit_weight + o2.bit_weight), weight, 1e-9 * weight);
    CHECK_NEAR(o.bit_rate_of_penetration, 0.0, 1e-12);
    CHECK_NEAR(o.bit_depth, 0.0, 1e-12);
}

TEST(axial_state_round_trips_through_serialisation) {
    Parameters p = axial_case();
    p.axial_enabled = 1;
    p.bit_model = static_cast<int>(BitModel::Regenerative);
    p.topdrive_mode = static_cast<int>(TopDriveMode::PrescribedSpeed);
    Simulator sim(p);
    Inputs in;
    in.hoist_velocity = 0.005;
    in.speed_command = 8.0;
    sim.set_inputs(in);
    sim.advance_to(3.0);
    const auto bytes = sim.serialize_state();
    Simulator copy(p);
    copy.deserialize_state(bytes.data(), bytes.size());
    CHECK(copy.state() == sim.state());
    sim.step(500);
    copy.step(500);
    CHECK(copy.state() == sim.state());
    CHECK(copy.outputs().bit_weight == sim.outputs().bit_weight);
}
