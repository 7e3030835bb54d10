// The coupled axial–torsional side-friction node law (coupled_friction.hpp): the classical law when the
// other component is at rest, the friction disc for sticking, and the smooth resultant law while the other
// component slides.
#include <cmath>

#include "drillstring/coupled_friction.hpp"
#include "harness.hpp"

using namespace drillstring;

TEST(coupled_node_with_the_other_component_at_rest_is_the_coulomb_law) {
    const double M = 7.0, cs = 5.0, cd = 3.0;
    for (double wc : {0.0, 0.5})
        for (double R : {-20.0, -5.0, -4.0, -1.0, 0.0, 3.0, 4.9, 5.0, 5.1, 8.0})
            for (double prev : {-1.0, 0.0, 2.0}) {
                const NodeSolution c = solve_coupled_node(M, R, cs, cd, wc, 0.1, CrossMotion{0.0, 0.0}, prev);
                const double expected = coulomb_node_speed(R, cs, cd, coulomb_constants(cs, cd, M, wc), prev);
                CHECK(c.omega == expected);
                CHECK_NEAR(M * c.omega + c.reaction, R, 1e-12);
            }
}

TEST(coupled_node_sticks_only_inside_the_friction_disc) {
    // The other component holds 60 % of the static capacity: 80 % is left for this one.
    const double M = 7.0, cs = 5.0, cd = 3.0;
    for (double share : {0.6, -0.6})
        for (double R : {-4.5, -4.01, -3.99, -2.0, 0.0, 2.0, 3.99, 4.01, 4.5}) {
            const NodeSolution c = solve_coupled_node(M, R, cs, cd, 0.0, 0.1, CrossMotion{0.0, share}, 0.0);
            CHECK((c.omega == 0.0) == (std::abs(R) <= 0.8 * cs));
            if (c.omega != 0.0) CHECK_NEAR(c.omega, (R - std::copysign(0.8 * cd, R)) / M, 1e-12);
        }
    // A share of 1 leaves nothing: any load slides.
    CHECK(solve_coupled_node(M, 1e-3, cs, cd, 0.0, 0.1, CrossMotion{0.0, 1.0}, 0.0).omega > 0.0);
}

TEST(coupled_node_slides_on_the_resultant_while_the_other_component_moves) {
    const double M = 7.0, cs = 5.0, cd = 3.0, k = 0.1;
    for (double wc : {0.0, 2.0})
        for (double w : {1e-3, 0.05, 0.3, -0.3})
            for (double R : {-20.0, -4.0, -1.0, 0.5, 2.9, 3.1, 6.0, 20.0}) {
                const NodeSolution c = solve_coupled_node(M, R, cs, cd, wc, k, CrossMotion{w, 0.9}, 0.0);
                CHECK_NEAR(M * c.omega + c.reaction, R, 1e-12 * std::abs(R));
                CHECK(c.omega * R > 0.0);  // never stuck while the contact slides
                // The reaction is f(s) along the own component of the sliding velocity.
                const double s = std::hypot(k * c.omega, w);
                double slope = 0.0;
                const double f = side_sliding_torque(s, cs, cd, wc * k, slope);
                CHECK_NEAR(c.reaction, f * k * c.omega / s, 1e-12 * f);
            }
    // As the other component comes to rest the law tends to Coulomb: sliding for |R| > C_d, a creep
    // proportional to w below it.
    for (double w : {1e-6, 1e-8}) {
        const NodeSolution slide = solve_coupled_node(M, 6.0, cs, cd, 0.0, k, CrossMotion{w, 0.0}, 0.0);
        CHECK_NEAR(slide.omega, (6.0 - cd) / M, 10.0 * w);
        const NodeSolution creep = solve_coupled_node(M, 2.0, cs, cd, 0.0, k, CrossMotion{w, 0.0}, 0.0);
        CHECK_NEAR(k * creep.omega, w * 2.0 / std::sqrt(cd * cd - 4.0), 1e-3 * w);
    }
}

TEST(resultant_friction_splits_by_the_direction_cosines) {
    // A contact sliding at (r·ω, v) = (0.4, 0.3) m/s: |F| = F_d, split 0.8 : 0.6.
    const double r = 0.0635, Fd = 1000.0, Fs = 1200.0, omega = 0.4 / r, v = 0.3;
    const double torque = coupled_sliding_reaction(omega, Fs * r, Fd * r, 0.0, r, CrossMotion{v, 0.0});
    const double drag = coupled_sliding_reaction(v, Fs, Fd, 0.0, 1.0, CrossMotion{0.4, 0.0});
    CHECK_NEAR(torque / r, 0.8 * Fd, 1e-9);
    CHECK_NEAR(drag, 0.6 * Fd, 1e-9);
    CHECK_NEAR(std::hypot(torque / r, drag), Fd, 1e-9);
}

TEST(batch_solve_equals_the_node_by_node_solve) {
    // Nodes across both branches (the other component moving or at rest), inside and above the transition
    // band, from warm and cold starts, without friction and with R = 0: the vectorised batch (and the scalar
    // finish of what it leaves) gives the scalar solve's speeds to round-off, and the lattice waves of the
    // node balance.
    const std::size_t segs = 801, nodes = segs + 1;
    const double z = 2.5;  // ζ of every segment
    CoupledNodeLaw law;
    std::vector<double> speed(nodes), cross_speed(nodes), cross_share(nodes), R(nodes, 0.0);
    for (std::size_t j = 0; j < nodes; ++j) {
        const double t = static_cast<double>(j);
        law.M.push_back(5.0 + std::fmod(t * 0.37, 3.0));
        law.c_s.push_back(j % 97 == 5 ? 0.0 : 4.0 + std::fmod(t * 0.11, 2.0));
        law.c_d.push_back(0.6 * law.c_s.back());
        law.k.push_back(j % 4 == 1 ? 0.0635 : 1.0);
        law.transition.push_back(j % 3 ? 0.0 : 2.0);
        const double v_c = law.transition.back() * law.k.back();
        law.drop.push_back(v_c > 0.0 ? (law.c_s.back() - law.c_d.back()) / v_c : 0.0);
        cross_speed[j] = j % 7 == 0 ? 0.0 : std::abs(0.3 * std::sin(t));
        cross_share[j] = 0.5 * std::cos(t);
        R[j] = j % 89 == 3 ? 0.0 : 12.0 * std::sin(1.3 * t);
        speed[j] = j % 5 == 0 ? 0.0 : std::cos(0.7 * t);
    }
    split_coupled_law(law, std::vector<double>(segs, z), {});
    // Step 1 updates the odd nodes; node j balances R_j = c[j−1] − c[j].
    std::vector<double> c(segs, 0.0);
    for (std::size_t j = 1; j < segs; j += 2) c[j - 1] = R[j];
    ParityArray lattice(c), x(speed), w(cross_speed), share(cross_share);
    CoupledScratch scratch;
    scratch.resize(nodes);
    update_coupled_nodes({&law, nullptr, false, segs, nullptr, &w, &share, &scratch}, lattice, x, nullptr, 1, 0);
    for (std::size_t j = 1; j < segs; j += 2) {
        const NodeSolution s = solve_coupled_node(law.M[j], R[j], law.c_s[j], law.c_d[j], law.transition[j], law.k[j],
                                                  CrossMotion{cross_speed[j], cross_share[j]}, speed[j]);
        CHECK_NEAR(x[j], s.omega, 1e-13 * (1.0 + std::abs(s.omega)));
        CHECK((x[j] == 0.0) == (s.omega == 0.0));
        CHECK(lattice[j - 1] == R[j] - 2.0 * z * x[j]);
        CHECK(lattice[j] == 2.0 * z * x[j]);
    }
    for (std::size_t j = 0; j < nodes; j += 2) CHECK(x[j] == speed[j]);  // the other parity untouched
}
