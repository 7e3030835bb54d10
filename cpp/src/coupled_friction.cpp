#include "drillstring/coupled_friction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "clones.hpp"
#include "drillstring/wave.hpp"

namespace drillstring {
namespace {

// Contact radius per node: OD/2 of the segments on either side, weighted by their half-cell lengths (the
// same halves the node's friction capacity is lumped from).
template <class Span>
std::vector<double> node_radius(const std::vector<Section>& secs, const std::vector<Span>& spans,
                                const std::vector<double>& seg_length) {
    const std::size_t n = seg_length.size();
    std::vector<double> seg_r(n);
    for (std::size_t k = 0; k < spans.size(); ++k)
        for (std::size_t j = spans[k].first_segment; j < spans[k].first_segment + spans[k].cells; ++j)
            seg_r[j] = secs[k].contact_radius();
    std::vector<double> r(n + 1, 0.0), len(n + 1, 0.0);
    for (std::size_t j = 0; j < n; ++j)
        for (std::size_t node : {j, j + 1}) {
            r[node] += 0.5 * seg_length[j] * seg_r[j];
            len[node] += 0.5 * seg_length[j];
        }
    for (std::size_t j = 0; j <= n; ++j) r[j] /= len[j];
    return r;
}

CoupledNodeLaw node_law(const std::vector<double>& M, const std::vector<double>& c_s, const std::vector<double>& c_d,
                        const std::vector<double>& k, const std::vector<double>& transition) {
    CoupledNodeLaw law{M, c_s, c_d, k, transition, std::vector<double>(M.size(), 0.0)};
    for (std::size_t j = 0; j < M.size(); ++j) {
        const double v_c = transition[j] * k[j];
        law.drop[j] = v_c > 0.0 ? (c_s[j] - c_d[j]) / v_c : 0.0;
    }
    return law;
}

// Three Newton steps on g(y) = M·y + f(s)·k·y/s − |R| for every node of [j0, j1), as in solve_coupled_node but
// without its early exit, so the loop has no branches; the size of the last step goes to `step` (infinite
// where the step left the bracket or the slope was not positive).
DS_KERNEL void smooth_newton_kernel(std::size_t j0, std::size_t j1, std::size_t stride, const double* __restrict M, const double* __restrict cs,
                             const double* __restrict cd, const double* __restrict kk, const double* __restrict tr,
                             const double* __restrict drop, const double* __restrict R, const double* __restrict w,
                             const double* __restrict x_prev, double* __restrict y_out, double* __restrict step_out) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (std::size_t j = j0; j < j1; j += stride) {
        const double r = std::abs(R[j]), m = M[j], k = kk[j], ww = w[j] * w[j], v_c = tr[j] * k;
        double lo = 0.0, hi = r / m;
        const double xp = std::abs(x_prev[j]);
        double y = (x_prev[j] * R[j] > 0.0 && xp < hi) ? xp : hi;
        double step = inf;
        for (int it = 0; it < 3; ++it) {
            const double ky = k * y;
            const double s = std::sqrt(ky * ky + ww);
            const double inv_s = 1.0 / s;
            const double dir = ky * inv_s;
            const bool band = s < v_c;
            const double f = band ? cs[j] - drop[j] * s : cd[j];
            const double f_slope = band ? -drop[j] : 0.0;
            const double g = m * y + f * dir - r;
            const double dg = m + f_slope * dir * k * dir + f * k * ww * (inv_s * inv_s * inv_s);
            hi = g > 0.0 ? y : hi;
            lo = g > 0.0 ? lo : y;
            const double newton = y - g / dg;
            const bool inside = dg > 0.0 && newton >= lo && newton <= hi;
            const double next = inside ? newton : 0.5 * (lo + hi);
            step = inside ? std::abs(next - y) : inf;
            y = next;
        }
        y_out[j] = y;
        step_out[j] = step;
    }
}
DS_DISPATCHED(smooth_newton, (std::size_t j0, std::size_t j1, std::size_t stride, const double* M, const double* cs,
               const double* cd, const double* kk, const double* tr, const double* drop, const double* R,
               const double* w, const double* x_prev, double* y_out, double* step_out),
              (j0, j1, stride, M, cs, cd, kk, tr, drop, R, w, x_prev, y_out, step_out))

}  // namespace

// Each depth of `at` (increasing) located between the nodes of `on` (increasing, same end depth).
std::vector<DepthSample> locate_depths(const std::vector<double>& at, const std::vector<double>& on) {
    std::vector<DepthSample> out(at.size());
    const std::size_t last = on.size() - 1;
    std::size_t k = 0;
    for (std::size_t i = 0; i < at.size(); ++i) {
        const double x = at[i];
        while (k + 1 < last && on[k + 1] <= x) ++k;
        if (x >= on[last]) {
            out[i] = {last, 0.0};
        } else if (x <= on[k]) {
            out[i] = {k, 0.0};
        } else {
            out[i] = {k, (x - on[k]) / (on[k + 1] - on[k])};
        }
    }
    return out;
}

double coupled_smooth_reaction(double y, double c_s, double c_d, double omega_c, double k, double w, double& slope) {
    const double ky = k * y;
    const double s = std::sqrt(ky * ky + w * w);
    const double inv_s = 1.0 / s;
    const double dir = ky * inv_s;
    double f_slope = 0.0;
    const double f = side_sliding_torque(s, c_s, c_d, omega_c * k, f_slope);  // at the contact speed
    slope = f_slope * dir * k * dir + f * k * (w * w) * (inv_s * inv_s * inv_s);
    return f * dir;
}

FrictionCoupling build_friction_coupling(const Parameters& p, const Grid& g, const AxialGrid& a) {
    std::vector<Section> secs;
    for (const Section& s : p.effective_sections())
        if (s.length > 0.0) secs.push_back(s);
    FrictionCoupling c;
    c.torsion_radius = node_radius(secs, g.sections, g.seg_length);
    c.axial_radius = node_radius(secs, a.sections, a.seg_length);
    c.axial_at_torsion = locate_depths(g.node_depth, a.node_depth);
    c.torsion_at_axial = locate_depths(a.node_depth, g.node_depth);
    const double wc = p.side_friction_transition_speed;
    const bool band = p.side_friction_model == static_cast<int>(SideFrictionModel::StickBand) && wc > 0.0;
    std::vector<double> m_t(g.nodes(), 0.0), m_a(a.nodes(), 0.0), tr_a(a.nodes());
    for (std::size_t j = 1; j < g.segments; ++j) m_t[j] = g.seg_impedance[j - 1] + g.seg_impedance[j] + g.node_viscous[j];
    for (std::size_t j = 1; j < a.segments; ++j) m_a[j] = a.seg_impedance[j - 1] + a.seg_impedance[j] + a.node_viscous[j];
    for (std::size_t j = 0; j < a.nodes(); ++j) tr_a[j] = wc * c.axial_radius[j];
    c.torsion_law = node_law(m_t, g.node_static, g.node_dynamic, c.torsion_radius, std::vector<double>(g.nodes(), wc));
    c.axial_law = node_law(m_a, a.node_static, a.node_dynamic, std::vector<double>(a.nodes(), 1.0), tr_a);
    c.torsion_law.stick_band = c.axial_law.stick_band = band;

    // Section joints (both grids have a node at each): the half-cells above and below with their own radii.
    auto joint = [&](std::size_t j, std::size_t k, const std::vector<double>& cs, const std::vector<double>& cs_above,
                     const std::vector<double>& cd, const std::vector<double>& cd_above, double cross_radius) {
        return JointContact{band,
                            j,
                            {cs_above[j], cs[j] - cs_above[j]},
                            {cd_above[j], cd[j] - cd_above[j]},
                            {secs[k - 1].contact_radius(), secs[k].contact_radius()},
                            wc,
                            cross_radius};
    };
    for (std::size_t k = 1; k < g.sections.size(); ++k) {
        const std::size_t jt = g.sections[k].first_segment, ja = a.sections[k].first_segment;
        c.torsion_joints.push_back(joint(jt, k, g.node_static, g.node_static_above, g.node_dynamic,
                                         g.node_dynamic_above, 0.0));
        c.axial_joints.push_back(joint(ja, k, a.node_static, a.node_static_above, a.node_dynamic, a.node_dynamic_above,
                                       c.torsion_radius[jt]));
    }
    return c;
}

NodeSolution solve_coupled_node(double M, double R, double c_s, double c_d, double omega_c, double k,
                                const CrossMotion& cross, double x_prev, bool band) {
    if (cross.speed == 0.0) {  // the other component at rest: what its reaction leaves of the disc
        const double scale = disc_remainder(cross.share);
        const double cs = scale * c_s, cd = scale * c_d;
        if (band) {
            const double x = band_node_speed(R, cs, cd, 1.0 / M, omega_c, x_prev);
            return {x, band_reaction(R, x, M, cs, cd, omega_c)};
        }
        const double x = coulomb_node_speed(R, cs, cd, coulomb_constants(cs, cd, M, omega_c), x_prev);
        if (x == 0.0) return {0.0, R};
        double slope = 0.0;
        return {x, sign_of(x) * side_sliding_torque(std::abs(x), cs, cd, omega_c, slope)};
    }
    if (R == 0.0) return {0.0, 0.0};
    const double w = std::abs(cross.speed);
    if (band) {
        // The contact slides (the other component moves): C_s while the contact speed is in the band, C_d beyond;
        // both branches smooth, the hysteresis as in friction.hpp.
        const ContactPart in_part{c_s, c_s, 0.0, k, w}, out_part{c_d, c_d, 0.0, k, w};
        const double v_c = k * omega_c;
        auto contact_speed = [&](double x) { return std::sqrt(k * k * x * x + w * w); };
        const double x_out = solve_smooth_parts(M, R, &out_part, 1, x_prev);
        const bool out_ok = contact_speed(x_out) >= v_c;
        const bool prev_beyond = x_prev * R > 0.0 && contact_speed(x_prev) > v_c;
        if (out_ok && prev_beyond) return {x_out, R - M * x_out};
        const double x_in = solve_smooth_parts(M, R, &in_part, 1, x_prev);
        if (contact_speed(x_in) <= v_c || !out_ok) return {x_in, R - M * x_in};
        return {x_out, R - M * x_out};
    }
    const ContactPart part{c_s, c_d, omega_c, k, w};
    const double x = solve_smooth_parts(M, R, &part, 1, x_prev);
    return {x, R - M * x};  // the node balance gives the reaction
}

double solve_smooth_parts(double M, double R, const ContactPart* parts, std::size_t count, double x_prev) {
    if (R == 0.0) return 0.0;
    // The root y = |x| of g(y) = M·y + Q(y) − |R| in [0, |R|/M] (g(0) < 0 ≤ g(|R|/M) as Q ≥ 0), by Newton
    // safeguarded with bisection, warm-started from the previous speed. Q is smooth, so once a Newton step
    // is below kNewtonStep·y the new iterate is exact to round-off (quadratic convergence).
    constexpr double kNewtonStep = 1e-9;
    const double sgn = sign_of(R), r = std::abs(R);
    double lo = 0.0, hi = r / M;
    double y = (x_prev * sgn > 0.0 && std::abs(x_prev) < hi) ? std::abs(x_prev) : hi;
    for (int it = 0; it < 100; ++it) {
        double q = 0.0, dq = 0.0;
        for (std::size_t h = 0; h < count; ++h) {
            double slope = 0.0;
            q += coupled_smooth_reaction(y, parts[h].c_s, parts[h].c_d, parts[h].omega_c, parts[h].k, parts[h].w, slope);
            dq += slope;
        }
        const double gy = M * y + q - r;
        if (gy == 0.0) break;
        if (gy > 0.0) hi = y; else lo = y;
        const double dg = M + dq;
        double next = dg > 0.0 ? y - gy / dg : 0.5 * (lo + hi);
        const bool newton = next >= lo && next <= hi;
        if (!newton) next = 0.5 * (lo + hi);
        const bool done = (newton && std::abs(next - y) <= kNewtonStep * y) || hi - lo <= 4e-16 * hi;
        y = next;
        if (done) break;
    }
    return sgn * y;
}

void solve_joints(const CoupledNodeLaw& law, const std::vector<JointContact>& joints, bool axial, const double* R,
                  const CrossMotion* cross, double* x, std::int64_t n, unsigned shift) {
    for (const JointContact& jc : joints) {
        const std::size_t j = jc.node;
        if (!active_at(j, n, shift) || cross[j].speed == 0.0) continue;  // at rest: the batch's law with the joint's total capacities
        ContactPart parts[2];
        for (int h = 0; h < 2; ++h) {
            const double r = jc.radius[h], w = std::abs(cross[j].speed);
            parts[h] = axial ? ContactPart{jc.c_s[h], jc.c_d[h], jc.omega_c * r, 1.0, w / jc.cross_radius * r}
                             : ContactPart{jc.c_s[h], jc.c_d[h], jc.omega_c, r, w};
        }
        if (!jc.stick_band) {
            x[j] = solve_smooth_parts(law.M[j], R[j], parts, 2, x[j]);
            continue;
        }
        // The stick band per half-cell: each part's branch from its contact speed at the previous speed, then
        // re-solved while a part's branch is inconsistent with the new speed (a few passes at most).
        auto contact_speed = [](const ContactPart& q, double xx) { return std::sqrt(q.k * q.k * xx * xx + q.w * q.w); };
        bool beyond[2];
        for (int h = 0; h < 2; ++h) beyond[h] = contact_speed(parts[h], x[j]) >= parts[h].k * parts[h].omega_c;
        double xn = x[j];
        for (int pass = 0; pass < 4; ++pass) {
            ContactPart fixed[2];
            for (int h = 0; h < 2; ++h) {
                const double f = beyond[h] ? parts[h].c_d : parts[h].c_s;
                fixed[h] = ContactPart{f, f, 0.0, parts[h].k, parts[h].w};
            }
            xn = solve_smooth_parts(law.M[j], R[j], fixed, 2, x[j]);
            bool changed = false;
            for (int h = 0; h < 2; ++h) {
                const bool b = contact_speed(parts[h], xn) >= parts[h].k * parts[h].omega_c;
                // Hysteresis: a part leaves its branch only when the branch is inconsistent.
                if (beyond[h] && !b) { beyond[h] = false; changed = true; }
                else if (!beyond[h] && b) { beyond[h] = true; changed = true; }
            }
            if (!changed) break;
        }
        x[j] = xn;
    }
}

double coupled_sliding_reaction(double x, double c_s, double c_d, double omega_c, double k, const CrossMotion& cross,
                                bool band) {
    if (x == 0.0) return 0.0;
    double slope = 0.0;
    if (band) {  // a prescribed speed: C_s while the contact speed is in the band, C_d beyond
        const double scale = cross.speed == 0.0 ? disc_remainder(cross.share) : 1.0;
        const double s = std::sqrt(k * k * x * x + cross.speed * cross.speed);
        const double f = scale * (s >= k * omega_c ? c_d : c_s);
        return cross.speed == 0.0 ? sign_of(x) * f : f * k * x / s;
    }
    if (cross.speed == 0.0) {
        const double scale = disc_remainder(cross.share);
        return sign_of(x) * side_sliding_torque(std::abs(x), scale * c_s, scale * c_d, omega_c, slope);
    }
    return sign_of(x) * coupled_smooth_reaction(std::abs(x), c_s, c_d, omega_c, k, std::abs(cross.speed), slope);
}

void solve_coupled_nodes(const CoupledNodeLaw& law, std::size_t j0, std::size_t j1, std::size_t stride,
                         const CrossMotion* cross, const double* x_prev, CoupledScratch& scratch, double* x) {
    double* R = scratch.R.data();
    double* w = scratch.w.data();
    if (law.stick_band) {  // the band's branches need the scalar solve at every node
        for (std::size_t j = j0; j < j1; j += stride)
            x[j] = solve_coupled_node(law.M[j], R[j], law.c_s[j], law.c_d[j], law.transition[j], law.k[j], cross[j],
                                      x_prev[j], true)
                       .omega;
        return;
    }
    for (std::size_t j = j0; j < j1; j += stride) w[j] = cross[j].speed;
    smooth_newton(j0, j1, stride, law.M.data(), law.c_s.data(), law.c_d.data(), law.k.data(), law.transition.data(),
                  law.drop.data(), R, w, x_prev, scratch.y.data(), scratch.step.data());
    constexpr double kConverged = 1e-9;  // as solve_coupled_node: exact to round-off past this step
    for (std::size_t j = j0; j < j1; j += stride) {
        const double y = scratch.y[j];
        if (w[j] != 0.0 && R[j] != 0.0 && scratch.step[j] <= kConverged * y) {
            x[j] = std::copysign(y, R[j]);
        } else {  // on from where the three steps got to (a speed inside the bracket), or the at-rest law
            const double start = w[j] != 0.0 && std::isfinite(y) && y > 0.0 ? std::copysign(y, R[j]) : x_prev[j];
            x[j] = solve_coupled_node(law.M[j], R[j], law.c_s[j], law.c_d[j], law.transition[j], law.k[j], cross[j],
                                      start)
                       .omega;
        }
    }
}

void update_interior_coupled(const Grid& g, const FrictionCoupling& c, ParityArray& lattice, ParityArray& speed,
                             const CrossMotion* cross, CoupledScratch& scratch, std::int64_t n) {
    const std::size_t segs = g.segments, j0 = first_active(1, n);
    double* R = scratch.R.data();
    double* x = scratch.x.data();
    for (std::size_t j = j0; j < segs; j += 2) {
        R[j] = lattice[j - 1] - lattice[j];
        x[j] = speed[j];
    }
    solve_coupled_nodes(c.torsion_law, j0, segs, 2, cross, x, scratch, x);
    solve_joints(c.torsion_law, c.torsion_joints, false, R, cross, x, n, 0);
    for (std::size_t j = j0; j < segs; j += 2) {
        const double alpha = lattice[j - 1], beta = lattice[j], omega = x[j];
        speed[j] = omega;
        lattice[j - 1] = alpha - 2.0 * g.seg_impedance[j - 1] * omega;
        lattice[j] = beta + 2.0 * g.seg_impedance[j] * omega;
    }
}

}  // namespace drillstring
