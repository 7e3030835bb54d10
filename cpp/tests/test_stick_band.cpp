// The stick band (side_friction.model 1, seeds 000/001): set-valued in [−C_s, C_s] while |ω| ≤ ω_c, C_d beyond,
// solved implicitly in the new speed with the branch of the previous step where two are consistent.
#include <cmath>

#include "drillstring/coupled_friction.hpp"
#include "drillstring/friction.hpp"
#include "harness.hpp"

using namespace drillstring;

TEST(stick_band_node_below_static_capacity_stays_exactly_at_rest) {
    const double M = 10.0, cs = 5.0, cd = 3.0, wc = 0.5;
    for (double prev : {0.0, 0.1, 0.5, -0.3})  // at rest, or sliding inside the band
        for (double R : {4.999999999, -4.999999999, 0.0, 2.0}) CHECK(band_node_speed(R, cs, cd, 1.0 / M, wc, prev) == 0.0);
    // A node sliding beyond ω_c keeps sliding on C_d while that is consistent, even below C_s (hysteresis) —
    // possible only when the band is narrower than C_s − C_d in torque (M·ω_c < C_s − C_d): here M·ω_c = 1.
    CHECK(band_node_speed(4.9, cs, 3.0, 1.0 / 2.0, wc, 1.0) == (4.9 - 3.0) / 2.0);
}

TEST(stick_band_branches_and_hysteresis) {
    const double M = 10.0, cs = 5.0, cd = 3.0, wc = 0.5, inv = 1.0 / M;  // band: R in (5, 10]; beyond: R ≥ 8
    CHECK_NEAR(band_node_speed(6.0, cs, cd, inv, wc, 0.0), 0.1, 1e-15);      // band only: against C_s
    CHECK_NEAR(band_node_speed(12.0, cs, cd, inv, wc, 0.0), 0.9, 1e-15);     // beyond only: C_d
    CHECK_NEAR(band_node_speed(-12.0, cs, cd, inv, wc, 0.0), -0.9, 1e-15);
    // Both consistent for R in [8, 10]: the previous branch decides.
    CHECK_NEAR(band_node_speed(9.0, cs, cd, inv, wc, 0.2), 0.4, 1e-15);   // was in the band: stays (C_s)
    CHECK_NEAR(band_node_speed(9.0, cs, cd, inv, wc, 0.7), 0.6, 1e-15);   // was beyond: stays (C_d)
    CHECK_NEAR(band_node_speed(9.0, cs, cd, inv, wc, -0.7), 0.4, 1e-15);  // beyond the other way: through the band
    CHECK_NEAR(band_reaction(9.0, 0.4, M, cs, cd, wc), cs, 1e-15);
    CHECK_NEAR(band_reaction(9.0, 0.6, M, cs, cd, wc), cd, 1e-15);
    // The general solver with a smooth extra law (none here) agrees with the closed form.
    for (double R : {-12.0, -9.0, -6.0, -4.0, 0.0, 4.0, 5.5, 8.0, 9.0, 10.0, 12.0})
        for (double prev : {-0.7, -0.2, 0.0, 0.2, 0.7}) {
            auto fb = [&](double, double& slope) { slope = 0.0; return cs; };
            auto fo = [&](double, double& slope) { slope = 0.0; return cd; };
            auto speed = [](double u) { return u; };
            const NodeSolution g = solve_band_node(M, R, cs, true, cs, cd, fb, fo, speed, wc, prev);
            CHECK_NEAR(g.omega, band_node_speed(R, cs, cd, inv, wc, prev), 1e-13);
        }
}

TEST(rigid_inertia_on_a_stick_band_under_a_ramp_torque_matches_the_closed_form) {
    // I·dω/dt = k·t − Q: stuck until k·t = C_s (t1 = 1), then sliding on C_s up to ω_c (t2 = t1 + sqrt(2Iω_c/k) =
    // 2), then on C_d. The trapezoidal rule on the torque with the friction implicit is exact for this
    // piecewise-quadratic ω when t1 and t2 lie on the step grid.
    const double I = 50.0, k = 100.0, cs = 100.0, cd = 50.0, wc = 1.0, h = 1.0 / 64.0;
    auto exact = [&](double t) {
        if (t <= 1.0) return 0.0;
        if (t <= 2.0) return k * (t - 1.0) * (t - 1.0) / (2.0 * I);
        return wc + (0.5 * k * (t * t - 4.0) - cd * (t - 2.0)) / I;
    };
    const double M = I / h;
    double omega = 0.0, worst = 0.0;
    for (int n = 0; n < 4 * 64; ++n) {
        const double t0 = n * h, t1 = (n + 1) * h;
        const double R = I * omega / h + 0.5 * k * (t0 + t1);
        omega = band_node_speed(R, cs, cd, 1.0 / M, wc, omega);
        worst = std::fmax(worst, std::abs(omega - exact(t1)));
        if (t1 <= 1.0) CHECK(omega == 0.0);
    }
    CHECK(worst <= 1e-12 * exact(4.0));
}

TEST(coupled_stick_band_slides_on_the_resultant_with_the_branch_of_the_contact_speed) {
    // The other component moves at w: no sticking; C_s along the resultant while |u| ≤ r·ω_c, C_d beyond.
    const double M = 10.0, cs = 5.0, cd = 3.0, wc = 1.0, r = 0.1;
    const CrossMotion slow{0.05, 0.0}, fast{0.5, 0.0};
    const NodeSolution a = solve_coupled_node(M, 6.0, cs, cd, wc, r, slow, 0.0, true);
    const double sa = std::hypot(r * a.omega, slow.speed);
    CHECK(sa <= r * wc);
    CHECK_NEAR(a.reaction, cs * r * a.omega / sa, 1e-9);
    const NodeSolution b = solve_coupled_node(M, 6.0, cs, cd, wc, r, fast, 0.0, true);  // contact beyond r·ω_c
    const double sb = std::hypot(r * b.omega, fast.speed);
    CHECK_NEAR(b.reaction, cd * r * b.omega / sb, 1e-9);
    // With the other component at rest: the closed-form band law.
    const NodeSolution c = solve_coupled_node(M, 6.0, cs, cd, wc, r, CrossMotion{0.0, 0.0}, 0.0, true);
    CHECK_NEAR(c.omega, band_node_speed(6.0, cs, cd, 1.0 / M, wc, 0.0), 1e-15);
}
