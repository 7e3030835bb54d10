#include "drillstring/coupled_friction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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
    CoupledNodeLaw law{M, c_s, c_d, k, transition, std::vector<double>(M.size(), 0.0), false, {}};
    for (std::size_t j = 0; j < M.size(); ++j) {
        const double v_c = transition[j] * k[j];
        law.drop[j] = v_c > 0.0 ? (c_s[j] - c_d[j]) / v_c : 0.0;
    }
    return law;
}

// A batch pass takes one Halley step per node (moving_nodes_body): from the predicted speed it leaves round-off at
// nearly every node of a well-resolved string (the problems are well conditioned, the friction's slope far below
// M); where it does not, further passes take more (update_coupled_nodes).
constexpr int kBatchPasses = 4;  // at most, before the scalar finish
constexpr double kConverged = 1e-9;  // as solve_smooth_parts: exact to round-off past this step
constexpr double kRoundOff = 5e-17;   // or when the error the last step leaves is below this share of the speed

// 12·g'²·s¹⁰ times the error a Halley step δ leaves less kRoundOff of the new speed y, from bounds over the step:
// g2 ≥ |g''|·s⁵ and g3 ≥ |g'''|·s⁵, g1 ≤ g', s_min2 ≤ s², sq ≥ s (moving_nodes_body). ≤ 0: done.
inline double error_bound(double g2, double g3, double g1, double s_min2, double sq, double step, double y) {
    const double s4 = s_min2 * s_min2;
    return (3.0 * g2 * g2 + 2.0 * g1 * g3 * s4 * sq) * (step * step * step) -
           12.0 * kRoundOff * (g1 * g1) * (s4 * s4 * s_min2) * y;
}

// A run of consecutive active nodes of one grid: node i reads its slots a[i] (j−1) and b[i] (j), its previous
// speed x[i] and its constants at index i.
struct BatchStreams {
    double *a, *b, *x, *q;  // q: the reactions (axial), else nullptr
    const double *x_up, *x_down;  // the speeds of nodes j − 1 and j + 1 (the other parity)
    const double *weight;   // axial: W_j, else nullptr
    const double *w, *share, *M, *inv_m, *cs, *cd, *k, *transition, *vc2, *drop, *two_za, *two_zb, *joint;
    double *y, *flag, *root;
};

#define DS_BATCH_POINTERS                                                                                       \
    double *__restrict a, double *__restrict b, double *__restrict x, double *__restrict q,                     \
        const double *__restrict x_up, const double *__restrict x_down,                                         \
        const double *__restrict weight, const double *__restrict w_other, const double *__restrict share,      \
        const double *__restrict M, const double *__restrict inv_m, const double *__restrict cs,                \
        const double *__restrict cd, const double *__restrict kk, const double *__restrict transition,          \
        const double *__restrict vc2, const double *__restrict drop, const double *__restrict two_za,           \
        const double *__restrict two_zb, const double *__restrict joint, double *__restrict y_out,              \
        double *__restrict flag, double *__restrict root
#define DS_BATCH_FIELDS                                                                                          \
    s.a, s.b, s.x, s.q, s.x_up, s.x_down, s.weight, s.w, s.share, s.M, s.inv_m, s.cs, s.cd, s.k, s.transition, s.vc2, s.drop,      \
        s.two_za, s.two_zb, s.joint, s.y, s.flag, s.root

// The other component moving (w > 0): the smooth branch by a Halley step on g = M·y + f(s)·k·y/s − |R|. f is
// piecewise linear in s, so in each branch g = M·y − d·k·y + c·k·y/s − |R|: its curvature is the direction
// cosine's, g' = M − d·k + c·k·w²/s³, g'' = −3·c·k³·y·w²/s⁵, g''' = −3·c·k³·w²·(w² − 4k²y²)/s⁷. With G = g·s³ and
// G' = g'·s³ the step 2g·g'/(2g'² − g·g'') is 2·G·G'·s²/(2·G'²·s² + 3·c·k²·(k·y)·w²·G): one square root and one
// division, as a Newton step, but cubic. Where the node is done it writes x[i], a[i], b[i] (and q[i]), else
// flag[i] = 1 and y[i] = where the step got to. A step δ leaves an error of about |3g''² − 2g'·g'''|·δ³/(12g'²):
// done when a bound of that is below kRoundOff of y (or the step itself below kConverged).
//
// kAgain: a further step for the nodes still flagged, from where they got to (the others are left as they are).
template <bool kAxial, bool kAgain>
static inline __attribute__((always_inline)) void moving_nodes_body(std::size_t m, DS_BATCH_POINTERS) {
    (void)share, (void)transition, (void)q;  // the resting law's
    constexpr double inf = std::numeric_limits<double>::infinity();
    // Two loops: the start and its contact speed's square root first, then the step. In one loop the chain
    // sqrt → division → tests is longer than the out-of-order window can hide across iterations; split, each
    // loop's iterations overlap (the same operations: the second loop recomputes s² from the same numbers).
    for (std::size_t i = 0; i < m; ++i) {
        const double R = kAxial ? a[i] - b[i] + weight[i] : a[i] - b[i];
        const double r = std::abs(R), mass = M[i], k = kk[i], w = w_other[i];
        // Predicted with the friction of the node's last update: R − Q_prev over M, Q_prev recovered from the slots
        // and the neighbours' speeds (what they sent since: wave.hpp), so off only by the change of the friction
        // over the step, a small share of M·Δx (the friction's slope is far below M). Else from the lower bound
        // (|R| − C_s)/M.
        const double predicted =
            (two_za[i] * x_up[i] + two_zb[i] * x_down[i] + (mass - two_za[i] - two_zb[i]) * x[i]) * inv_m[i];
        const double y = kAgain ? y_out[i]
                                : pick(predicted * R > 0.0 && std::abs(predicted) < r * inv_m[i], std::abs(predicted),
                                       std::max(0.0, (r - cs[i]) * inv_m[i]));
        const double ky = k * y;
        root[i] = std::sqrt(ky * ky + w * w);
        if (!kAgain) y_out[i] = y;
    }
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const double R = kAxial ? alpha - beta + weight[i] : alpha - beta;
        const double r = std::abs(R), mass = M[i], k = kk[i], w = w_other[i], w2 = w * w, c_s = cs[i], c_d = cd[i];
        const double d_band = drop[i], v2 = vc2[i], xp = x[i];
        const double free_speed = r * inv_m[i];  // also the bracket's top: the friction only brakes
        double lo = 0.0, hi = free_speed;
        double y = y_out[i];
        const double ky = k * y;
        const double s2 = ky * ky + w2;
        const double sq = root[i], s3 = sq * s2;
        const bool band = s2 < v2;
        const double c = pick(band, c_s, c_d), d = pick(band, d_band, 0.0);
        const double F = mass * y - d * ky - r;
        const double G = F * s3 + c * ky * s2;               // g·s³
        const double G1 = (mass - d * k) * s3 + c * k * w2;  // g'·s³
        const double curve = 3.0 * c * k * k * w2;           // −g''·s⁵/(k·y)
        const bool above = G > 0.0;  // past the root
        hi = pick(above, y, hi);
        lo = pick(above, lo, y);
        const double den = 2.0 * G1 * G1 * s2 + curve * ky * G;
        const double halley = y - 2.0 * G * G1 * s2 / den;
        const bool inside = std::min(G1, den) > 0.0 && halley >= lo && halley <= hi;  // g' > 0 too
        const double next = pick(inside, halley, 0.5 * (lo + hi));
        const double step = pick(inside, std::abs(next - y), inf);
        // The error bound over [y_min, y_top], the step and once more its length beyond (the root lies within
        // about a step of next): |g''| and |g'''| grow as s falls, so both are taken with the least contact speed
        // there, g'' with the largest k·y, g' at its least, M − d·k (|g'''|·s⁷ ≤ 3·c·k³·w²·4s²). It holds while
        // that interval does not cross the band's edge (a kink of g).
        const double y_min = std::max(0.0, std::min(y, next) - step), y_top = std::max(y, next) + step;
        const double ky_min = k * y_min, ky_top = k * y_top, s_min2 = ky_min * ky_min + w2;
        const double g1 = mass - d * k;
        const double edge = s2 - v2;  // each end on the same side of the edge as y: a product > 0
        const bool smooth = std::min(g1, std::min(edge * (s_min2 - v2), edge * (ky_top * ky_top + w2 - v2))) > 0.0;
        const double left = pick(smooth, error_bound(curve * ky_top, 4.0 * k * curve, g1, s_min2, sq, step, next), inf);
        y = next;
        // Without friction (C_s = 0) the node is free; R = 0 leaves it at rest.
        const bool solved = step <= kConverged * y || left <= 0.0;
        const bool pending = !kAgain || flag[i] != 0.0;
        const bool done = pending && joint[i] == 0.0 && (r == 0.0 || c_s <= 0.0 || solved);
        const double y_new = pick(c_s <= 0.0, free_speed, y);
        const double v = pick(r > 0.0, std::copysign(y_new, R), 0.0);
        x[i] = pick(done, v, xp);
        a[i] = pick(done, alpha - two_za[i] * v, alpha);
        b[i] = pick(done, beta + two_zb[i] * v, beta);
        if (kAxial) q[i] = pick(done, R - mass * v, q[i]);
        y_out[i] = pick(pending, y, y_out[i]);
        flag[i] = pick(pending && !done, 1.0, 0.0);
    }
}

// The other component at rest (w = 0): the law of friction.hpp with both capacities scaled by sqrt(1 − q²), in
// closed form (coulomb_node_speed with coulomb_constants written out, the same operations, branch-free).
template <bool kAxial>
static inline __attribute__((always_inline)) void resting_nodes_body(std::size_t m, DS_BATCH_POINTERS) {
    (void)x_up, (void)x_down, (void)w_other, (void)kk, (void)vc2, (void)drop, (void)joint,
        (void)y_out;  // the moving law's
    // The disc's remainder first, in a loop of its own (as moving_nodes_body: the square root's latency then
    // overlaps across iterations).
    for (std::size_t i = 0; i < m; ++i) root[i] = std::sqrt(std::max(0.0, 1.0 - share[i] * share[i]));
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const double R = kAxial ? alpha - beta + weight[i] : alpha - beta;
        const double scale = root[i];
        const double c_s = scale * cs[i], c_d = scale * cd[i], mass = M[i], wc = transition[i], r = std::abs(R);
        const bool band = wc > 0.0;
        const double slide_on = pick(band, c_s, std::min(c_d * (1.0 + kSlideOnMargin), c_s));
        const double band_edge = pick(band, c_d + mass * wc, c_d);
        const double denom = mass * wc - (c_s - c_d);
        const double inv_band = pick(band && denom > 0.0, wc / denom, 0.0);
        const double threshold = pick(R * x[i] > 0.0, slide_on, c_s);
        const double u = pick(r <= band_edge, (r - c_s) * inv_band, (r - c_d) * inv_m[i]);
        const double v = pick(r > threshold, std::copysign(u, R), 0.0);
        x[i] = v;
        a[i] = alpha - two_za[i] * v;
        b[i] = beta + two_zb[i] * v;
        if (kAxial) q[i] = R - mass * v;
        flag[i] = 0.0;  // done: no scalar finish
    }
}
#define DS_BATCH_PARAMS (std::size_t m, const BatchStreams& s)
#define DS_BATCH_ARGS (m, s)
DS_KERNEL void torsion_moving_kernel DS_BATCH_PARAMS { moving_nodes_body<false, false>(m, DS_BATCH_FIELDS); }
DS_KERNEL void axial_moving_kernel DS_BATCH_PARAMS { moving_nodes_body<true, false>(m, DS_BATCH_FIELDS); }
DS_KERNEL void torsion_moving_again_kernel DS_BATCH_PARAMS { moving_nodes_body<false, true>(m, DS_BATCH_FIELDS); }
DS_KERNEL void axial_moving_again_kernel DS_BATCH_PARAMS { moving_nodes_body<true, true>(m, DS_BATCH_FIELDS); }
DS_KERNEL void torsion_resting_kernel DS_BATCH_PARAMS { resting_nodes_body<false>(m, DS_BATCH_FIELDS); }
DS_KERNEL void axial_resting_kernel DS_BATCH_PARAMS { resting_nodes_body<true>(m, DS_BATCH_FIELDS); }
DS_DISPATCHED(torsion_moving, DS_BATCH_PARAMS, DS_BATCH_ARGS)
DS_DISPATCHED(axial_moving, DS_BATCH_PARAMS, DS_BATCH_ARGS)
DS_DISPATCHED(torsion_moving_again, DS_BATCH_PARAMS, DS_BATCH_ARGS)
DS_DISPATCHED(axial_moving_again, DS_BATCH_PARAMS, DS_BATCH_ARGS)
DS_DISPATCHED(torsion_resting, DS_BATCH_PARAMS, DS_BATCH_ARGS)
DS_DISPATCHED(axial_resting, DS_BATCH_PARAMS, DS_BATCH_ARGS)
#undef DS_BATCH_PARAMS
#undef DS_BATCH_ARGS
#undef DS_BATCH_POINTERS
#undef DS_BATCH_FIELDS

// The streams from node i of the run on.
BatchStreams shifted(const BatchStreams& s, std::size_t i) {
    auto at = [i](auto* p) { return p ? p + i : p; };
    return {at(s.a),  at(s.b),      at(s.x),          at(s.q),      at(s.x_up),   at(s.x_down), at(s.weight), at(s.w),
            at(s.share), at(s.M),   at(s.inv_m),      at(s.cs),     at(s.cd),     at(s.k),
            at(s.transition), at(s.vc2), at(s.drop),  at(s.two_za), at(s.two_zb), at(s.joint),
            at(s.y),  at(s.flag),   at(s.root)};
}

DS_KERNEL void sample_speeds_kernel(std::size_t m, const std::size_t* __restrict lower,
                                    const std::size_t* __restrict upper, const double* __restrict weight,
                                    const double* __restrict source, double* __restrict out) {
    for (std::size_t i = 0; i < m; ++i) {
        const double u = std::abs((1.0 - weight[i]) * source[lower[i]] + weight[i] * source[upper[i]]);
        out[i] = pick(u < kContactRestSpeed, 0.0, u);
    }
}
DS_DISPATCHED(sample_speeds, (std::size_t m, const std::size_t* lower, const std::size_t* upper,
                              const double* weight, const double* source, double* out),
              (m, lower, upper, weight, source, out))

// capacity_share, branch-free: the same number.
DS_KERNEL double share_of(double reaction, double c_s) {
    const bool held = c_s > 0.0;
    const double q = reaction / pick(held, c_s, 1.0);
    return pick(held, std::min(std::max(q, -1.0), 1.0), 0.0);
}

DS_KERNEL void sample_shares_kernel(std::size_t m, const std::size_t* __restrict lower,
                                    const std::size_t* __restrict upper, const double* __restrict weight,
                                    const double* __restrict reaction, const double* __restrict c_s,
                                    double* __restrict share) {
    for (std::size_t i = 0; i < m; ++i) {
        const double below = share_of(reaction[lower[i]], c_s[lower[i]]);
        const double above = share_of(reaction[upper[i]], c_s[upper[i]]);
        share[i] = pick(weight[i] == 0.0, below, (1.0 - weight[i]) * below + weight[i] * above);
    }
}
DS_DISPATCHED(sample_shares, (std::size_t m, const std::size_t* lower, const std::size_t* upper, const double* weight,
                              const double* reaction, const double* c_s, double* share),
              (m, lower, upper, weight, reaction, c_s, share))

ParitySamples parity_samples(const std::vector<DepthSample>& at, std::size_t source_nodes) {
    ParitySamples s;
    const std::size_t n = at.size();
    s.lower.resize(n);
    s.upper.resize(n);
    std::vector<double> weight(n);
    for (std::size_t j = 0; j < n; ++j) {
        const std::size_t slot = ParityArray::slot_of(j, n);
        s.lower[slot] = ParityArray::slot_of(at[j].lower, source_nodes);
        s.upper[slot] = at[j].weight == 0.0 ? s.lower[slot] : ParityArray::slot_of(at[j].lower + 1, source_nodes);
        weight[j] = at[j].weight;
    }
    s.weight.assign(weight);
    return s;
}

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
    split_coupled_law(c.torsion_law, g.seg_impedance, c.torsion_joints);
    split_coupled_law(c.axial_law, a.seg_impedance, c.axial_joints);
    c.torsion_radius_by_parity.assign(c.torsion_radius);
    c.axial_on_torsion = parity_samples(c.axial_at_torsion, a.nodes());
    c.torsion_on_axial = parity_samples(c.torsion_at_axial, g.nodes());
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

double solve_joint(const CoupledNodeLaw& law, const JointContact& jc, bool axial, double R, const CrossMotion& cross,
                   double x_start) {
    const std::size_t j = jc.node;
    ContactPart parts[2];
    for (int h = 0; h < 2; ++h) {
        const double r = jc.radius[h], w = std::abs(cross.speed);
        parts[h] = axial ? ContactPart{jc.c_s[h], jc.c_d[h], jc.omega_c * r, 1.0, w / jc.cross_radius * r}
                         : ContactPart{jc.c_s[h], jc.c_d[h], jc.omega_c, r, w};
    }
    if (!jc.stick_band) return solve_smooth_parts(law.M[j], R, parts, 2, x_start);
    // The stick band per half-cell: each part's branch from its contact speed at the start, then re-solved
    // while a part's branch is inconsistent with the new speed (a few passes at most).
    auto contact_speed = [](const ContactPart& q, double xx) { return std::sqrt(q.k * q.k * xx * xx + q.w * q.w); };
    bool beyond[2];
    for (int h = 0; h < 2; ++h) beyond[h] = contact_speed(parts[h], x_start) >= parts[h].k * parts[h].omega_c;
    double xn = x_start;
    for (int pass = 0; pass < 4; ++pass) {
        ContactPart fixed[2];
        for (int h = 0; h < 2; ++h) {
            const double f = beyond[h] ? parts[h].c_d : parts[h].c_s;
            fixed[h] = ContactPart{f, f, 0.0, parts[h].k, parts[h].w};
        }
        xn = solve_smooth_parts(law.M[j], R, fixed, 2, x_start);
        bool changed = false;
        for (int h = 0; h < 2; ++h) {
            const bool b = contact_speed(parts[h], xn) >= parts[h].k * parts[h].omega_c;
            // Hysteresis: a part leaves its branch only when the branch is inconsistent.
            if (beyond[h] != b) {
                beyond[h] = b;
                changed = true;
            }
        }
        if (!changed) break;
    }
    return xn;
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

void split_coupled_law(CoupledNodeLaw& law, const std::vector<double>& seg_impedance,
                       const std::vector<JointContact>& joints) {
    const std::size_t nodes = law.M.size();
    std::vector<double> inv_m(nodes, 0.0), vc2(nodes), za(nodes, 0.0), zb(nodes, 0.0), joint(nodes, 0.0);
    for (std::size_t j = 0; j < nodes; ++j) {
        inv_m[j] = law.M[j] > 0.0 ? 1.0 / law.M[j] : 0.0;  // the ends (M = 0 here) have their own solves
        const double v_c = law.transition[j] * law.k[j];
        vc2[j] = v_c * v_c;
        if (j > 0) za[j] = 2.0 * seg_impedance[j - 1];
        if (j < seg_impedance.size()) zb[j] = 2.0 * seg_impedance[j];
    }
    for (std::size_t i = 0; i < joints.size(); ++i) joint[joints[i].node] = static_cast<double>(i + 1);
    CoupledLattice& l = law.lattice;
    l.M.assign(law.M);
    l.inv_M.assign(inv_m);
    l.k.assign(law.k);
    l.transition.assign(law.transition);
    l.contact_transition_sq.assign(vc2);
    l.two_z_above.assign(za);
    l.two_z_below.assign(zb);
    l.joint.assign(joint);
    l.c_s.assign(law.c_s);
    l.c_d.assign(law.c_d);
    l.drop.assign(law.drop);
}

void sample_contact_speeds(const ParitySamples& s, unsigned p, std::size_t k0, std::size_t m, const double* source,
                           double* out) {
    const std::size_t off = static_cast<std::size_t>(s.weight.half(p) - s.weight.even()) + k0;
    sample_speeds(m, s.lower.data() + off, s.upper.data() + off, s.weight.half(p) + k0, source, out);
}

void sample_capacity_shares(const ParitySamples& s, unsigned p, std::size_t k0, std::size_t m, const double* reaction,
                            const double* c_s, double* share) {
    const std::size_t off = static_cast<std::size_t>(s.weight.half(p) - s.weight.even()) + k0;
    sample_shares(m, s.lower.data() + off, s.upper.data() + off, s.weight.half(p) + k0, reaction, c_s, share);
}

namespace {

// The raw bits of x[i]: 0 exactly for +0.0 (flags are 0.0 or 1.0; speeds at rest are +0.0, see cross_motion).
inline std::uint64_t bits(const double* x, std::size_t i) {
    std::uint64_t u;
    std::memcpy(&u, x + i, sizeof u);
    return u;
}

// The end of the run from i on of nodes whose speed w is (rest) or is not 0, four at a time where it can.
std::size_t run_end(const double* w, std::size_t i, std::size_t m, bool rest) {
    std::size_t e = i + 1;
    for (; e + 4 <= m; e += 4) {
        const bool zero0 = bits(w, e) == 0, zero1 = bits(w, e + 1) == 0, zero2 = bits(w, e + 2) == 0,
                   zero3 = bits(w, e + 3) == 0;
        if (rest ? !(zero0 && zero1 && zero2 && zero3) : (zero0 || zero1 || zero2 || zero3)) break;
    }
    while (e < m && (bits(w, e) == 0) == rest) ++e;
    return e;
}

std::size_t count_flagged(const double* flag, std::size_t m) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < m; ++i) n += bits(flag, i) != 0;
    return n;
}

// The first flagged node from i on (m if none), eight at a time.
std::size_t next_flagged(const double* flag, std::size_t i, std::size_t m) {
    for (; i + 8 <= m; i += 8) {
        std::uint64_t any = 0;
        for (std::size_t h = 0; h < 8; ++h) any |= bits(flag, i + h);
        if (any) break;
    }
    while (i < m && bits(flag, i) == 0) ++i;
    return i;
}

}  // namespace

std::size_t rest_run_end(const double* w, std::size_t i, std::size_t m, bool rest) { return run_end(w, i, m, rest); }

void update_coupled_nodes(const CoupledGrid& g, ParityArray& c, ParityArray& speed, ParityArray* reaction,
                          std::int64_t n, unsigned shift) {
    const std::size_t segs = g.segments, j0 = first_active(1, n, shift);
    if (j0 >= segs) return;
    // The streams of nodes j0, j0 + 2, ... on the parity storage (as wave.cpp): node j = 2k has its slot j−1 at
    // odd[k−1] and j at even[k], node j = 2k + 1 at even[k] and odd[k]; its own values at index k of its half.
    const unsigned p = j0 & 1u;
    const std::size_t k0 = j0 >> 1, m = (segs - j0 + 1) / 2;
    double* a = p ? c.even() + k0 : c.odd() + k0 - 1;
    double* b = p ? c.odd() + k0 : c.even() + k0;
    auto at = [&](const ParityArray& x) { return x.half(p) + k0; };
    const CoupledNodeLaw& law = *g.law;
    const CoupledLattice& l = law.lattice;
    // Node j's neighbours j − 1, j + 1 in the other half: j = 2k + 1 at even[k], even[k + 1]; j = 2k at odd[k − 1], odd[k].
    const double* x_up = p ? speed.even() + k0 : speed.odd() + k0 - 1;
    const BatchStreams st{a,
                          b,
                          speed.half(p) + k0,
                          reaction ? reaction->half(p) + k0 : nullptr,
                          x_up,
                          x_up + 1,
                          g.weight ? at(*g.weight) : nullptr,
                          at(*g.cross_speed),
                          at(*g.cross_share),
                          at(l.M),
                          at(l.inv_M),
                          at(l.c_s),
                          at(l.c_d),
                          at(l.k),
                          at(l.transition),
                          at(l.contact_transition_sq),
                          at(l.drop),
                          at(l.two_z_above),
                          at(l.two_z_below),
                          at(l.joint),
                          g.scratch->y.data(),
                          g.scratch->flag.data(),
                          g.scratch->root.data()};
    double* x = st.x;
    double* q = st.q;
    const double* weight = st.weight;
    const double* w = st.w;
    const double* share = st.share;
    const double* joint = st.joint;
    double* y = st.y;
    double* flag = st.flag;
    if (!law.stick_band) {
        // Runs of nodes whose other component moves, and of nodes where it rests (a stuck stretch), each
        // vectorised; the resting law needs no scalar finish.
        for (std::size_t i = 0; i < m;) {
            const bool rest = bits(w, i) == 0;
            const std::size_t e = run_end(w, i, m, rest);
            const BatchStreams run = shifted(st, i);
            if (rest) {
                (g.axial ? axial_resting : torsion_resting)(e - i, run);
            } else {
                // One Halley step for every node; further vectorised ones while more than a sixteenth of the run
                // needs them (a scalar finish costs about as much as a vector step for sixteen nodes).
                (g.axial ? axial_moving : torsion_moving)(e - i, run);
                for (int pass = 1; pass < kBatchPasses && 16 * count_flagged(flag + i, e - i) > e - i; ++pass)
                    (g.axial ? axial_moving_again : torsion_moving_again)(e - i, run);
            }
            i = e;
        }
    }
    // The rest node by node: the band's branches (model 1), joints whose other component moves, and nodes the
    // batch's steps left unconverged (on from where they got to).
    for (std::size_t i = 0; i < m; ++i) {
        if (!law.stick_band) {
            i = next_flagged(flag, i, m);
            if (i == m) break;
        }
        const double alpha = a[i], beta = b[i];
        const double R = weight ? alpha - beta + weight[i] : alpha - beta;
        const CrossMotion cross{w[i], share[i]};
        const bool band = law.stick_band;
        const double start = !band && cross.speed != 0.0 && std::isfinite(y[i]) && y[i] > 0.0 ? std::copysign(y[i], R)
                                                                                              : x[i];
        double v =
            solve_coupled_node(st.M[i], R, st.cs[i], st.cd[i], st.transition[i], st.k[i], cross, start, band).omega;
        if (joint[i] != 0.0 && cross.speed != 0.0)
            v = solve_joint(law, (*g.joints)[static_cast<std::size_t>(joint[i]) - 1], g.axial, R, cross, v);
        x[i] = v;
        a[i] = alpha - st.two_za[i] * v;
        b[i] = beta + st.two_zb[i] * v;
        if (q) q[i] = R - st.M[i] * v;
    }
}

}  // namespace drillstring
