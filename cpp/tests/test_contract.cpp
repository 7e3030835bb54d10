// The variable table, validation messages, state round trip, modes by transfer matrices.
#include <cmath>
#include <set>
#include <string>

#include "drillstring/errors.hpp"
#include "drillstring/modes.hpp"
#include "drillstring/simulator.hpp"
#include "drillstring/variables.hpp"
#include "harness.hpp"
#include "test_helpers.hpp"

using namespace drillstring;

TEST(variable_table_names_are_unique_and_accessible) {
    std::set<std::string> names;
    for (std::size_t i = 0; i < variable_count(); ++i) {
        const VariableInfo& v = variable_table()[i];
        CHECK(names.insert(v.name).second);
        CHECK(find_variable(value_reference(i)) == &v);
        CHECK(find_variable(v.name) == &v);
        const int set = (v.real_parameter != nullptr) + (v.integer_parameter != nullptr) + (v.input != nullptr) +
                        (v.output != nullptr);
        CHECK(set == 1);
    }
    for (const char* n : {"topdrive.motor_torque", "topdrive.speed_command", "bit.weight_on_bit", "topdrive.speed",
                          "topdrive.torque", "bit.speed", "bit.torque", "topdrive.mode", "solver.cell_length"})
        CHECK(find_variable(n) != nullptr);
    CHECK(instantiation_token() == instantiation_token());
    CHECK(instantiation_token().size() == 38);
}

TEST(invalid_parameters_name_the_parameter) {
    Parameters p;
    p.pipe_inner_diameter = 0.2;  // ≥ outer
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "pipe.inner_diameter");
    p = Parameters{};
    p.pipe_length = -1.0;
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "pipe.length");
    p = Parameters{};
    p.material_density = std::nan("");
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "material.density");
    p = Parameters{};
    p.side_friction_dynamic_coefficient = 0.5;  // > static
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "side_friction.dynamic_coefficient");
    p = Parameters{};
    p.topdrive_mode = 3;
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "topdrive.mode");
    p = Parameters{};
    p.solver_cell_length = 1e-6;
    CHECK_THROWS_NAMING(Simulator{p}, ParameterError, "solver.cell_length");
    Simulator sim{Parameters{}};
    Inputs in;
    in.weight_on_bit = -1.0;
    CHECK_THROWS_NAMING(sim.set_inputs(in), ParameterError, "bit.weight_on_bit");
    in = Inputs{};
    in.motor_torque = std::nan("");
    CHECK_THROWS_NAMING(sim.set_inputs(in), ParameterError, "topdrive.motor_torque");
}

TEST(serialised_state_restores_bit_for_bit) {
    Parameters p;
    p.well_inclination = 0.4;
    p.bit_model = 1;
    p.bit_inertia = 30.0;
    Simulator a(p);
    Inputs in;
    in.motor_torque = 15000.0;
    in.weight_on_bit = 50000.0;
    a.set_inputs(in);
    a.step(3000);
    const auto bytes = a.serialize_state();
    const State copy = a.state();
    a.step(2000);
    const Outputs first = a.outputs();
    Simulator b(p);
    b.deserialize_state(bytes.data(), bytes.size());
    CHECK(b.state() == copy);
    b.step(2000);
    CHECK(b.outputs().bit_speed == first.bit_speed);
    CHECK(b.outputs().topdrive_torque == first.topdrive_torque);
    CHECK(b.state() == a.state());
    // A state of another grid is refused.
    Parameters q = p;
    q.solver_cell_length = 5.0;
    Simulator c(q);
    CHECK_THROWS_NAMING(c.deserialize_state(bytes.data(), bytes.size()), StateError, "grid");
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + 40);
    CHECK_THROWS_NAMING(b.deserialize_state(cut.data(), cut.size()), StateError, "truncated");
}

TEST(assign_state_copies_every_field) {
    // assign_state (the look-ahead's copy) skips only empty-to-empty container assignments: into a default
    // state and into one whose containers hold other values, it gives a state equal to the source, whose
    // every field differs from the default.
    State s;
    s.step = 7;
    s.start_time = 0.5;
    s.down = {1.0, 2.0};
    s.up = {3.0};
    s.speed = {4.0, 5.0, 6.0};
    double x = 10.0;
    for (double* f : {&s.top_wave_torque, &s.bit_wave_torque, &s.top_torque, &s.bit_torque, &s.top_angle,
                      &s.bit_angle, &s.top_side_friction, &s.bit_side_friction, &s.top_pending_motor_torque,
                      &s.inputs.motor_torque, &s.inputs.speed_command, &s.inputs.weight_on_bit,
                      &s.inputs.hoist_velocity, &s.inputs.hook_force, &s.axial.bit_position, &s.axial.top_position,
                      &s.axial.hook_load, &s.axial.bit_weight, &s.axial.depth_of_cut, &s.axial.cutting_delay,
                      &s.axial.contact_force, &s.axial.bit_torque_capacity, &s.axial.side_friction})
        *f = x++;
    s.axial.down = {1.5};
    s.axial.up = {2.5};
    s.axial.speed = {3.5};
    s.axial.reaction = {4.5};
    s.axial.history_angle = {0.1, 0.2};
    s.axial.history_position = {0.3, 0.4};
    s.axial.history_first_step = 3;
    State fresh;
    assign_state(fresh, s);
    CHECK(fresh == s);
    State held = s;
    held.speed = {9.0};
    held.axial.history_angle = {9.0};
    State empty;
    assign_state(held, empty);
    CHECK(held == empty);
}

TEST(time_is_start_plus_steps_times_dt) {
    Simulator sim(Parameters{}, 12.5);
    sim.step(1000001);
    CHECK(sim.time() == 12.5 + 1000001.0 * sim.dt());
    CHECK(sim.advance_to(sim.time() + 10.5 * sim.dt()) == 10);
}

TEST(transfer_matrix_matches_closed_form_for_one_section) {
    // Clamped top, bit inertia: kL·tan(kL) = ρJL/I_B.
    const Section s{"pipe", 1172.0, 0.127, 0.10861, 7983.0, 79.3e9};
    const double ib = 89.0, rhs = s.density * s.polar_moment() * s.length / ib;
    const auto w = natural_frequencies({s}, TopCondition::Clamped, 0.0, ib, 4);
    CHECK(w.size() == 4);
    for (double omega : w) {
        const double kl = omega / s.wave_speed() * s.length;
        CHECK_NEAR(kl * std::tan(kl), rhs, 1e-8 * rhs);
    }
    // Splitting the section in two identical halves changes nothing.
    Section h = s;
    h.length = s.length / 2;
    const auto w2 = natural_frequencies({h, h}, TopCondition::Clamped, 0.0, ib, 4);
    for (std::size_t i = 0; i < w.size(); ++i) CHECK_NEAR(w2[i], w[i], 1e-9 * w[i]);
}
