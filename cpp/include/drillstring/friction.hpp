// Coulomb friction at a node as a set-valued inclusion, solved exactly (seeds 000/001).
//
// Every node solves the scalar problem  M·ω + Q(ω) = R  with M > 0 and
//   Q = s·f(|ω|)          when sliding (s = sgn ω, f ≥ 0 the sliding torque),
//   Q ∈ [−C_s, C_s]       when stuck (ω = 0 exactly).
// A stuck node stays stuck while |R| ≤ C_s. A sliding node keeps its direction while the solution in that
// direction exceeds the stick band ω_c; when it would fall below ω_c (or reverse) and |R| ≤ C_s, it sticks.
// When |R| > C_s the node slides in the direction of R. See docs/numerics.md.
#pragma once
#include <algorithm>
#include <cmath>

namespace drillstring {

struct NodeSolution {
    double omega;     // rad/s
    double reaction;  // Q, N·m
};

inline double sign_of(double x) { return x >= 0.0 ? 1.0 : -1.0; }

// Root u > 0 of M·u + f(u) = r, bracketed in [0, hi] with g(0+) < 0 ≤ g(hi). Safeguarded Newton.
template <class F>
double solve_sliding_speed(double M, double r, double f_min, F&& f_and_slope) {
    double lo = 0.0, hi = std::max(0.0, (r - f_min) / M);
    double u = hi;
    for (int it = 0; it < 100; ++it) {
        double slope = 0.0;
        const double g = M * u + f_and_slope(u, slope) - r;
        if (g == 0.0) return u;
        if (g > 0.0) hi = u; else lo = u;
        const double dg = M + slope;
        double next = (dg > 0.0) ? u - g / dg : 0.5 * (lo + hi);
        if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - u) <= 4e-16 * std::abs(u) || hi - lo <= 4e-16 * hi) return next;
        u = next;
    }
    return u;
}

// General node: static capacity c_s, sliding torque f(u) given with its slope by `f_and_slope(u, slope)`,
// f0 = f(0+) ≤ c_s and f_min ≤ f(u) for all u.
template <class F>
NodeSolution solve_node(double M, double R, double c_s, double f0, double f_min, F&& f_and_slope,
                        double omega_prev, double omega_c) {
    if (std::abs(R) <= c_s) {
        if (omega_prev == 0.0) return {0.0, R};
        const double s = sign_of(omega_prev);
        if (s * R <= f0) return {0.0, R};
        const double u = solve_sliding_speed(M, s * R, f_min, f_and_slope);
        if (u <= omega_c) return {0.0, R};
        double slope = 0.0;
        return {s * u, s * f_and_slope(u, slope)};
    }
    const double s = sign_of(R);
    const double u = solve_sliding_speed(M, std::abs(R), f_min, f_and_slope);
    double slope = 0.0;
    return {s * u, s * f_and_slope(u, slope)};
}

// The same law for a constant sliding torque c_d (side friction only), in closed form and branch-free so
// the interior loop vectorises. The node slides iff |R| exceeds a threshold that depends only on whether
// R keeps the previous direction of motion:
//   R·ω_prev > 0 (sliding on):        threshold = min(c_d + ω_c·M, c_s)  (u > ω_c, or break-away anyway)
//   otherwise (stuck, or reversing):  threshold = c_s                     (static capacity)
// and then ω = (R − c_d·sgn R)/M. This equals solve_node for constant f (bit-identical for ω_c = 0).
inline double sliding_on_threshold(double c_s, double c_d, double inv_m, double omega_c) {
    return std::min(c_d + omega_c / inv_m, c_s);
}
inline double coulomb_node_speed(double R, double inv_m, double c_s, double c_d, double threshold_same,
                                 double omega_prev) {
    const double threshold = (R * omega_prev > 0.0) ? threshold_same : c_s;
    return std::abs(R) > threshold ? (R - std::copysign(c_d, R)) * inv_m : 0.0;
}

}  // namespace drillstring
