// Coulomb friction at a node as a set-valued inclusion, solved exactly (seeds 000/001).
//
// Two laws (side_friction.model): the ramp (0) below, and the stick band (1) further down.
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
#include <limits>

namespace drillstring {

struct NodeSolution {
    double omega;     // rad/s
    double reaction;  // Q, N·m
};

inline double sign_of(double x) { return x >= 0.0 ? 1.0 : -1.0; }

// Root u > 0 of M·u + f(u) = r, bracketed in [0, hi] with g(0+) < 0 ≤ g(hi). Safeguarded Newton;
// with several roots (a strongly velocity-weakening f) the one reached from `guess` is taken.
// Done when the step is at round-off of u, or when the residual is at the round-off of its own terms: g is then
// noise, and at a speed far below r/M (the terms M·u and f(u) near r, u's ulp far below r's ulp over g') Newton
// would step back and forth between neighbouring doubles whose residuals are ±1 ulp of r. The speed returned is
// then the last one f was evaluated at.
template <class F>
double solve_sliding_speed(double M, double r, double f_min, F&& f_and_slope, double guess = -1.0) {
    constexpr double kResidualUlps = 4.0 * std::numeric_limits<double>::epsilon();
    double lo = 0.0, hi = std::max(0.0, (r - f_min) / M);
    double u = (guess > 0.0 && guess < hi) ? guess : hi;  // warm start from the previous speed
    for (int it = 0; it < 100; ++it) {
        double slope = 0.0;
        const double mu = M * u, f = f_and_slope(u, slope);
        const double g = mu + f - r;
        if (std::abs(g) <= kResidualUlps * (mu + std::abs(f) + r)) return u;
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

// ---------------------------------------------------------------------------------------------------------
// The stick band (side_friction.model 1, seeds 000/001): while |ω| < ω_c the friction is set-valued in
// [−C_s, C_s] — the node sticks (ω = 0) when |R| ≤ C_s, otherwise it slides against C_s — and beyond ω_c it is
// C_d. Solved implicitly in the new speed, branch by branch:
//   stick   ω = 0,                      consistent iff |R| ≤ C_s;
//   band    u = (|R| − C_s)/M,          consistent iff 0 < u ≤ ω_c;
//   beyond  u = (|R| − C_d)/M,          consistent iff u ≥ ω_c.
// One of stick/band is always consistent. Where beyond is consistent too (|R| within C_s − C_d below
// C_s + M·ω_c) the law is hysteretic: the node keeps the branch of its previous step — beyond if it was
// sliding faster than ω_c in the direction of R, else stick/band. (The band includes its edge, so a node that
// reaches ω_c exactly at the end of a step has had C_s over that step.) With ω_c = 0 the band is empty and the
// law is the ramp law's classical Coulomb limit (the caller uses coulomb_node_speed then).

// Whether a previous speed selects the beyond branch for a node pushed by R.
inline bool was_beyond(double R, double omega_prev, double omega_c) {
    return R * omega_prev > 0.0 && std::abs(omega_prev) > omega_c;
}

inline double band_node_speed(double R, double c_s, double c_d, double inv_m, double omega_c, double omega_prev) {
    const double a = std::abs(R);
    const double u_out = (a - c_d) * inv_m, u_band = (a - c_s) * inv_m;
    const bool out_ok = u_out >= omega_c;
    const bool slides = a > c_s;                        // stick inconsistent
    const bool band_ok = slides && u_band <= omega_c;
    const bool beyond = out_ok && (was_beyond(R, omega_prev, omega_c) || (slides && !band_ok));
    const double u = beyond ? u_out : slides ? u_band : 0.0;
    return u > 0.0 ? std::copysign(u, R) : 0.0;
}

// The reaction of the band law at a speed it solved for (R when stuck; the node balance at the band edge,
// where either branch may have given it).
inline double band_reaction(double R, double omega, double M, double c_s, double c_d, double omega_c) {
    if (omega == 0.0) return R;
    const double u = std::abs(omega);
    return u == omega_c ? R - M * omega : sign_of(omega) * (u > omega_c ? c_d : c_s);
}

// General node with the stick band and a further smooth law (the bit, or the coupled contact): the sliding
// torque of the band branch `f_band(u, slope)` and of the beyond branch `f_out(u, slope)` for u > 0, with lower
// bounds f_min_band, f_min_out; the band is contact_speed(u) ≤ v_c, the beyond branch contact_speed(u) ≥ v_c
// (contact_speed(u) = u for a node of its own; with the other component moving, the resultant). The node sticks
// while |R| ≤ c_static (if can_stick) unless the beyond branch is consistent and was the previous one.
template <class FB, class FO, class Speed>
NodeSolution solve_band_node(double M, double R, double c_static, bool can_stick, double f_min_band, double f_min_out,
                             FB&& f_band, FO&& f_out, Speed&& contact_speed, double v_c, double omega_prev) {
    const double a = std::abs(R), s = sign_of(R);
    const double guess = std::abs(omega_prev);
    const bool prev_beyond = R * omega_prev > 0.0 && contact_speed(guess) > v_c;
    double slope = 0.0;
    const double u_out = a > f_min_out ? solve_sliding_speed(M, a, f_min_out, f_out, guess) : 0.0;
    const bool out_ok = u_out > 0.0 && contact_speed(u_out) >= v_c;
    if (can_stick && a <= c_static) {
        if (prev_beyond && out_ok) return {s * u_out, s * f_out(u_out, slope)};
        return {0.0, R};
    }
    const double u_band = a > f_min_band ? solve_sliding_speed(M, a, f_min_band, f_band, guess) : 0.0;
    const bool band_ok = u_band > 0.0 && contact_speed(u_band) <= v_c;
    if (out_ok && (prev_beyond || !band_ok)) return {s * u_out, s * f_out(u_out, slope)};
    if (u_band > 0.0) return {s * u_band, s * f_band(u_band, slope)};
    return {0.0, R};
}

}  // namespace drillstring
