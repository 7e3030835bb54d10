// Coulomb friction at a node as a set-valued inclusion, solved exactly (seeds 000/001).
//
// Every node solves the scalar problem  M·ω + Q(ω) = R  with M > 0 and
//   Q = s·f(|ω|)          when sliding (s = sgn ω, f ≥ 0 the sliding torque),
//   Q ∈ [−C_s, C_s]       when stuck (ω = 0 exactly).
// Side friction slides with f(u) = C_d + (C_s − C_d)·max(0, 1 − u/ω_c): the friction falls from its static
// value at rest to the dynamic value at the transition speed ω_c (seeds 000/001: F_d above ω_c, within
// [−F_c, F_c] below it), the velocity weakening of the side forces. With ω_c = 0 it is the classical
// static/dynamic Coulomb law, f = C_d for any u > 0.
// A stuck node stays stuck while |R| ≤ C_s. A sliding node keeps sliding in its direction s while
// s·R > f(0+) (only possible for ω_c = 0, where f(0+) = C_d < C_s); otherwise |R| ≤ C_s sticks it and
// |R| > C_s makes it slide in the direction of R. See docs/numerics.md.
#pragma once
#include <algorithm>
#include <cmath>

namespace drillstring {

struct NodeSolution {
    double omega;     // rad/s
    double reaction;  // Q, N·m
};

inline double sign_of(double x) { return x >= 0.0 ? 1.0 : -1.0; }

// Root u > 0 of M·u + f(u) = r, bracketed in [0, hi] with g(0+) < 0 ≤ g(hi). Safeguarded Newton;
// with several roots (a strongly velocity-weakening f) the one reached from `guess` is taken.
template <class F>
double solve_sliding_speed(double M, double r, double f_min, F&& f_and_slope, double guess = -1.0) {
    double lo = 0.0, hi = std::max(0.0, (r - f_min) / M);
    double u = (guess > 0.0 && guess < hi) ? guess : hi;  // warm start from the previous speed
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

// Relative margin above f(0+) for sliding on: a node whose sliding speed would be at round-off level of
// R/M sticks, so that a slip front that stops with R = f(0+) in exact arithmetic sticks reproducibly.
inline constexpr double kSlideOnMargin = 1e-9;

// General node: static capacity c_s, sliding torque f(u) given with its slope by `f_and_slope(u, slope)`,
// f0 = f(0+) ≤ c_s and f_min ≤ f(u) for all u; `guess` a starting speed magnitude for the root search.
template <class F>
NodeSolution solve_node(double M, double R, double c_s, double f0, double f_min, F&& f_and_slope,
                        double omega_prev, double guess = -1.0) {
    double s;
    if (std::abs(R) <= c_s) {
        if (omega_prev == 0.0) return {0.0, R};
        s = sign_of(omega_prev);
        if (s * R <= f0 * (1.0 + kSlideOnMargin)) return {0.0, R};
    } else {
        s = sign_of(R);
    }
    const double u = solve_sliding_speed(M, s * R, f_min, f_and_slope, guess);
    double slope = 0.0;
    return {s * u, s * f_and_slope(u, slope)};
}

// The side-friction sliding torque f(u) and its slope.
inline double side_sliding_torque(double u, double c_s, double c_d, double omega_c, double& slope) {
    if (omega_c > 0.0 && u < omega_c) {
        slope = -(c_s - c_d) / omega_c;
        return c_d + (c_s - c_d) * (1.0 - u / omega_c);
    }
    slope = 0.0;
    return c_d;
}

// The side-friction law in closed form, branch-free so the interior loop vectorises. Constants of a node
// (shared along a section with uniform friction):
//   slide_on   = C_s for ω_c > 0, else min(C_d·(1 + margin), C_s): |R| above it keeps a node sliding on
//   band_edge  = C_d + M·ω_c: for |R| up to it the speed lies in the transition band, u = (|R| − C_s)/(M − k),
//                k = (C_s − C_d)/ω_c; above it u = (|R| − C_d)/M
// The node slides iff |R| exceeds slide_on (when R keeps the previous direction) or C_s (when stuck or
// reversing). This equals solve_node with side_sliding_torque.
struct CoulombConstants {
    double slide_on, band_edge, inv_band, inv_m;
};

inline CoulombConstants coulomb_constants(double c_s, double c_d, double M, double omega_c) {
    CoulombConstants k{};
    k.inv_m = 1.0 / M;
    if (omega_c > 0.0) {
        k.slide_on = c_s;
        k.band_edge = c_d + M * omega_c;
        const double denom = M * omega_c - (c_s - c_d);  // > 0 whenever the band branch is taken
        k.inv_band = denom > 0.0 ? omega_c / denom : 0.0;
    } else {
        k.slide_on = std::min(c_d * (1.0 + kSlideOnMargin), c_s);
        k.band_edge = c_d;  // never reached by a sliding node
        k.inv_band = 0.0;
    }
    return k;
}

inline double coulomb_node_speed(double R, double c_s, double c_d, const CoulombConstants& k, double omega_prev) {
    const double a = std::abs(R);
    const double threshold = (R * omega_prev > 0.0) ? k.slide_on : c_s;
    const double u = a <= k.band_edge ? (a - c_s) * k.inv_band : (a - c_d) * k.inv_m;
    return a > threshold ? std::copysign(u, R) : 0.0;
}

// The same for ω_c = 0 (no transition band): the band branch can never be taken, so it is left out of
// the hot loop. Equal to coulomb_node_speed whenever k came from coulomb_constants(..., omega_c = 0).
inline double coulomb_node_speed_no_band(double R, double c_s, double c_d, const CoulombConstants& k,
                                         double omega_prev) {
    const double a = std::abs(R);
    const double threshold = (R * omega_prev > 0.0) ? k.slide_on : c_s;
    return a > threshold ? std::copysign((a - c_d) * k.inv_m, R) : 0.0;
}

}  // namespace drillstring
