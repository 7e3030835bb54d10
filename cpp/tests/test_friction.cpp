// Side friction as a set-valued inclusion: exact stick, break-away, and the closed-form node law.
#include <algorithm>
#include <cmath>

#include "drillstring/friction.hpp"
#include "drillstring/simulator.hpp"
#include "harness.hpp"
#include "test_helpers.hpp"

using namespace drillstring;

namespace {
Parameters inclined() {
    Parameters p = testing_support::lossless(1500.0, 10.0);
    p.topdrive_mode = static_cast<int>(TopDriveMode::MotorTorque);
    p.topdrive_inertia = 1000.0;
    p.well_inclination = 0.5;
    p.side_friction_static_coefficient = 0.3;
    p.side_friction_dynamic_coefficient = 0.2;
    return p;
}
}  // namespace

TEST(closed_form_node_law_matches_general_solver) {
    const double M = 7.0, cs = 5.0, cd = 3.0;
    for (double wc : {0.0, 0.05, 0.5, 5.0})
        for (double R : {-60.0, -20.0, -8.0, -5.0, -4.0, -3.0, -1.0, 0.0, 1.0, 3.0, 4.9, 5.0, 5.1, 6.0, 8.0, 20.0})
            for (double prev : {-1.0, 0.0, 1e-3, 2.0}) {
                auto f = [&](double u, double& slope) { return side_sliding_torque(u, cs, cd, wc, slope); };
                const NodeSolution g = solve_node(M, R, cs, wc > 0.0 ? cs : cd, cd, f, prev);
                const double closed = coulomb_node_speed(R, cs, cd, coulomb_constants(cs, cd, M, wc), prev);
                CHECK_NEAR(closed, g.omega, 1e-13);
            }
}

TEST(sliding_solve_stops_at_the_round_off_of_its_residual) {
    // A velocity-weakening bit law (f = C_c + (C_s − C_c)·e^(−γu)) sliding slowly against a stiff string: the
    // root u lies far below r/M, so u's ulp is far below what one ulp of r moves it by and the residual cannot
    // resolve it to u's own round-off. The solve must stop there (a few evaluations), not step back and forth
    // between neighbouring doubles up to its iteration limit, and end on a residual at round-off.
    const double M = 57602.32840987965, c_s = 9000.0, c_c = 6000.0, gamma = 0.9;
    int evaluations = 0, most = 0;
    auto f = [&](double u, double& slope) {
        ++evaluations;
        const double e = std::exp(-gamma * u);
        slope = -(c_s - c_c) * gamma * e;
        return c_c + (c_s - c_c) * e;
    };
    double u = -1.0;
    for (int i = 1; i <= 2000; ++i) {
        const double r = c_s + 0.05 * i;  // roots from about 1e-6 to 2e-3 rad/s
        evaluations = 0;
        u = solve_sliding_speed(M, r, c_c, f, u);  // warm-started from the last root, as a node is
        most = std::max(most, evaluations);
        double slope = 0.0;
        const double g = M * u + f(u, slope) - r;
        CHECK(u > 0.0);
        CHECK(std::abs(g) <= 1e-15 * r);
    }
    CHECK(most <= 6);
}

TEST(stuck_node_has_exactly_zero_speed) {
    // M = 10, C_s = 5, C_d = 3.
    auto speed = [](double R, double prev, double wc) {
        return coulomb_node_speed(R, 5.0, 3.0, coulomb_constants(5.0, 3.0, 10.0, wc), prev);
    };
    CHECK(speed(4.0, 0.0, 0.0) == 0.0);
    // ω_c = 0: sliding on at speed (4 − 3)/10 = 0.1 in the same direction...
    CHECK_NEAR(speed(4.0, 1.0, 0.0), 0.1, 1e-15);
    // ...but a transition band makes the friction static-like at low speed: the node sticks.
    CHECK(speed(4.0, 1.0, 0.2) == 0.0);
    // Reversal within the capacity: sticks.
    CHECK(speed(-4.0, 1.0, 0.0) == 0.0);
    // Above the capacity: slides in the direction of R against the dynamic torque...
    CHECK_NEAR(speed(-6.0, 1.0, 0.0), -0.3, 1e-15);
    // ...or, inside the transition band, against f(u) = C_d + (C_s − C_d)(1 − u/ω_c): 10u + 5 − 4u = 6.
    CHECK_NEAR(speed(-6.0, 1.0, 0.5), -1.0 / 6.0, 1e-15);
    // A slip front stopping with R = C_d up to round-off sticks reproducibly.
    CHECK(speed(3.0 * (1.0 + 1e-15), 1.0, 0.0) == 0.0);
}

TEST(torque_below_breakaway_stops_the_string_exactly) {
    // A motor torque the dynamic friction can hold: after the transient every node is stuck with ω = 0
    // exactly (no creep) and the bit never moves.
    Parameters p = inclined();
    Simulator sim(p);
    const double dynamic_total = [&] {
        double s = 0.0;
        for (double x : sim.grid().node_dynamic) s += x;
        return s;
    }();
    Inputs in;
    in.motor_torque = 0.5 * dynamic_total;
    sim.set_inputs(in);
    bool bit_moved = false;
    for (int k = 0; k < 40000; ++k) {
        sim.step();
        bit_moved |= sim.outputs().bit_speed != 0.0;
    }
    CHECK(!bit_moved);
    const double angle = sim.outputs().topdrive_angle;
    CHECK(angle > 0.0);  // the upper string did twist
    sim.step(20000);
    CHECK(sim.outputs().string_stuck_fraction == 1.0);
    CHECK(sim.outputs().topdrive_angle == angle);
    // Segments between stuck nodes keep a lossless two-step ringing; over two steps the reactions balance
    // the motor torque exactly.
    const double q0 = sim.outputs().side_friction_torque;
    sim.step();
    const double q1 = sim.outputs().side_friction_torque;
    CHECK_NEAR(0.5 * (q0 + q1), in.motor_torque, 1e-9 * in.motor_torque);
}

TEST(torque_above_breakaway_turns_the_bit) {
    Parameters p = inclined();
    Simulator sim(p);
    Inputs in;
    in.motor_torque = 1.2 * sim.grid().total_static_capacity();
    sim.set_inputs(in);
    bool bit_moved = false;
    for (int k = 0; k < 40000 && !bit_moved; ++k) {
        sim.step();
        bit_moved = sim.outputs().bit_speed > 0.0;
    }
    CHECK(bit_moved);
}
