#include "drillstring/axial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "clones.hpp"
#include "drillstring/coupled_friction.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/friction.hpp"
#include "drillstring/limits.hpp"
#include "drillstring/wave.hpp"
#include "drillstring/well_friction.hpp"

namespace drillstring {
namespace {

// Axial side friction force per metre [N/m]: the torsional side-friction torque per metre divided by the
// contact radius OD/2, i.e. μ·(normal force per metre) for the μ·w·sin(inclination) law.
double axial_friction_per_length(const Parameters& p, const Section& s, double x, bool is_static) {
    if (!p.well.empty()) return 0.0;  // from the well instead (apply_well_friction)
    const FrictionProfile& fp = p.side_friction_profile;
    double torque;
    if (!fp.empty()) {
        const auto& ys = is_static ? fp.static_torque : fp.dynamic_torque;
        if (x <= fp.depth.front()) {
            torque = ys.front();
        } else if (x >= fp.depth.back()) {
            torque = ys.back();
        } else {
            const auto it = std::upper_bound(fp.depth.begin(), fp.depth.end(), x);
            const std::size_t i = static_cast<std::size_t>(it - fp.depth.begin());
            const double w = (x - fp.depth[i - 1]) / (fp.depth[i] - fp.depth[i - 1]);
            torque = ys[i - 1] + w * (ys[i] - ys[i - 1]);
        }
    } else {
        const double mu = is_static ? p.side_friction_static_coefficient : p.side_friction_dynamic_coefficient;
        torque = mu * std::abs(s.buoyed_weight_per_length(p.mud_density) * std::sin(p.well_inclination)) *
                 s.contact_radius();
    }
    return torque / s.contact_radius();
}

// The monotone, piecewise-linear node law of the axial bit node:
//   h(v) = M·v + k·max(0, v − v*) + offset + Σ_i J_i·H(v − b_i)  ∋  R,
// H the Heaviside inclusion (H(0) = [0, 1]); jumps sorted by position. Returns v; `part[i]` the part of
// jump i that is active (jumps at the same position are taken up in order).
struct Jump {
    double at, size;
};

double solve_piecewise(double M, double R, double k, double v_star, double offset, Jump* jumps, std::size_t n,
                       double* part) {
    auto c = [&](double v) { return M * v + (k > 0.0 && v > v_star ? k * (v - v_star) : 0.0); };
    auto inv_c = [&](double y) {
        if (k <= 0.0 || y <= M * v_star) return y / M;
        return (y + k * v_star) / (M + k);
    };
    double acc = offset, v = 0.0;
    bool found = false;
    std::size_t i = 0;
    for (; i < n; ++i) {
        const double lower = c(jumps[i].at) + acc;
        if (R < lower) {
            v = inv_c(R - acc);
            found = true;
            break;
        }
        if (R <= lower + jumps[i].size) {
            v = jumps[i].at;
            found = true;
            break;
        }
        acc += jumps[i].size;
    }
    if (!found) v = inv_c(R - acc);
    // Active parts: full below v, none above, the remainder at v.
    double used = offset + c(v);
    for (std::size_t j = 0; j < n; ++j) {
        if (jumps[j].at < v) {
            part[j] = jumps[j].size;
            used += jumps[j].size;
        }
    }
    for (std::size_t j = 0; j < n; ++j) {
        if (jumps[j].at > v) {
            part[j] = 0.0;
        } else if (jumps[j].at == v) {
            part[j] = std::clamp(R - used, 0.0, jumps[j].size);
            used += part[j];
        }
    }
    return v;
}

// The rotation at axial node j (coupled friction).
CrossMotion cross_at(const AxialContact& c, std::size_t j) { return {(*c.cross_speed)[j], (*c.cross_share)[j]}; }

}  // namespace

bool AxialState::operator==(const AxialState& o) const {
    return down == o.down && up == o.up && speed == o.speed && reaction == o.reaction && bit_position == o.bit_position &&
           top_position == o.top_position && hook_load == o.hook_load && bit_weight == o.bit_weight &&
           depth_of_cut == o.depth_of_cut && cutting_delay == o.cutting_delay && contact_force == o.contact_force &&
           bit_torque_capacity == o.bit_torque_capacity && side_friction == o.side_friction &&
           history_angle == o.history_angle &&
           history_position == o.history_position && history_first_step == o.history_first_step;
}

AxialGrid build_axial_grid(const Parameters& p, double dt) {
    std::vector<Section> secs;
    for (const Section& s : p.effective_sections())
        if (s.length > 0.0) secs.push_back(s);
    AxialGrid g;
    double total = 0.0;  // the cell count and its memory, checked before anything is allocated
    for (const Section& s : secs) total += std::max(1.0, std::round(s.axial_travel_time() / dt));
    check_grid_memory(p, total, "axial");
    if (total > static_cast<double>(kMaxNodes)) {
        std::ostringstream os;
        os << "gives more than " << kMaxNodes << " axial cells; increase it";
        throw ParameterError("solver.cell_length", os.str());
    }
    std::vector<std::size_t> cells;
    for (const Section& s : secs)
        cells.push_back(static_cast<std::size_t>(std::max(1.0, std::round(s.axial_travel_time() / dt))));
    g.segments = static_cast<std::size_t>(total);
    g.seg_impedance.resize(g.segments);
    g.seg_length.resize(g.segments);
    std::vector<double> seg_w(g.segments), seg_fs(g.segments), seg_fd(g.segments);
    const double axial_gravity = std::cos(p.well_inclination);
    std::size_t j = 0;
    double depth = 0.0;
    g.node_depth.assign(1, 0.0);
    for (std::size_t k = 0; k < secs.size(); ++k) {
        const Section& s = secs[k];
        const double dx = s.length / static_cast<double>(cells[k]);
        g.sections.push_back({j, cells[k], s.axial_impedance(), dx, static_cast<double>(cells[k]) * dt,
                              s.axial_travel_time()});
        for (std::size_t c = 0; c < cells[k]; ++c, ++j) {
            const double mid = depth + (static_cast<double>(c) + 0.5) * dx;
            g.seg_impedance[j] = s.axial_impedance();
            g.seg_length[j] = dx;
            seg_w[j] = s.buoyed_weight_per_length(p.mud_density) * axial_gravity * dx;
            seg_fs[j] = axial_friction_per_length(p, s, mid, true) * dx;
            seg_fd[j] = axial_friction_per_length(p, s, mid, false) * dx;
            g.node_depth.push_back(depth + static_cast<double>(c + 1) * dx);
        }
        depth += s.length;
        g.node_depth.back() = depth;
    }
    std::vector<double> visc(g.segments);
    for (std::size_t s = 0; s < g.segments; ++s) visc[s] = p.damping_axial_viscous * dt * g.seg_impedance[s];
    g.node_weight = lump_to_nodes(seg_w);
    g.node_static = lump_to_nodes(seg_fs, &g.node_static_above);
    g.node_dynamic = lump_to_nodes(seg_fd, &g.node_dynamic_above);
    g.node_viscous = lump_to_nodes(visc);
    g.total_weight = 0.0;
    for (double w : g.node_weight) g.total_weight += w;
    if (!p.well.empty()) apply_well_friction(p, g);  // weights w_b·t_z and friction from the well
    split_axial_nodes(g);
    return g;
}

AxialState initial_axial_state(const AxialGrid& g) {
    AxialState s;
    const std::size_t n = g.segments;
    s.down.resize(n);
    s.up.resize(n);
    double force = -g.total_weight;  // P just below the hook: −H
    for (std::size_t j = 0; j < n; ++j) {
        force += g.node_weight[j];
        s.down[j] = force;
        s.up[j] = force;
    }
    s.speed.assign(g.nodes(), 0.0);
    s.reaction.assign(g.nodes(), 0.0);
    s.hook_load = g.total_weight;
    return s;
}

namespace {

// Interior node j of one step: α_in = c[j−1], β_in = c[j], R = α_in − β_in + W_j (its lumped weight). With side
// friction (C_s > 0) the speed solves the Coulomb inclusion M·v + Q ∋ R, without it v = R/M; the reaction is
// Q = R − M·v, and the node sends β_out = α_in − 2ζ_{j−1}·v up and α_out = β_in + 2ζ_j·v down. Node i of the
// kernel reads and writes a[i] (slot j−1), b[i] (slot j), its speed w[i] and reaction q[i]; its constants are at
// index i of the other arrays (all contiguous on the parity storage).
//
// The Coulomb speed is coulomb_node_speed(R, C_s, C_d, coulomb_constants(C_s, C_d, M, 0), v_prev) written out,
// the same operations: every candidate is computed and the choices are bit-mask selects (pick, clones.hpp).

template <bool kAnyFree>
static inline __attribute__((always_inline)) void axial_nodes_body(
    double* __restrict a, double* __restrict b, double* __restrict w, double* __restrict q,
    const double* __restrict weight, const double* __restrict cs, const double* __restrict cd,
    const double* __restrict M, const double* __restrict inv_m, const double* __restrict two_za,
    const double* __restrict two_zb, std::size_t m) {
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const double R = alpha - beta + weight[i];
        const double c_s = cs[i], c_d = cd[i], mass = M[i];
        const double r = std::abs(R);
        const double slide_on = std::min(c_d * (1.0 + kSlideOnMargin), c_s);
        const double threshold = pick(R * w[i] > 0.0, slide_on, c_s);
        // Without a band (inv_band = 0, band_edge = C_d) a node at |R| ≤ C_d that passes the threshold gets 0.
        const double u = pick(r <= c_d, (r - c_s) * 0.0, (r - c_d) * inv_m[i]);
        const double sliding = pick(r > threshold, std::copysign(u, R), 0.0);
        const double v = kAnyFree ? pick(c_s > 0.0, sliding, R / mass) : sliding;
        w[i] = v;
        q[i] = R - mass * v;
        a[i] = alpha - two_za[i] * v;
        b[i] = beta + two_zb[i] * v;
    }
}

#define DS_AXIAL_PARAMS                                                                                          \
    (double* a, double* b, double* w, double* q, const double* weight, const double* cs, const double* cd,       \
     const double* M, const double* inv_m, const double* two_za, const double* two_zb, std::size_t m)
#define DS_AXIAL_ARGS (a, b, w, q, weight, cs, cd, M, inv_m, two_za, two_zb, m)
DS_KERNEL void axial_nodes_kernel DS_AXIAL_PARAMS { axial_nodes_body<true> DS_AXIAL_ARGS; }
DS_KERNEL void axial_friction_nodes_kernel DS_AXIAL_PARAMS { axial_nodes_body<false> DS_AXIAL_ARGS; }
DS_DISPATCHED(axial_nodes, DS_AXIAL_PARAMS, DS_AXIAL_ARGS)
DS_DISPATCHED(axial_friction_nodes, DS_AXIAL_PARAMS, DS_AXIAL_ARGS)
#undef DS_AXIAL_PARAMS
#undef DS_AXIAL_ARGS

// Independent partial sums (16 lanes, combined pairwise): no serial chain of additions, and the same
// operations, so the same result, on every instruction set.
DS_KERNEL void sum_values_kernel(const double* __restrict x, std::size_t n, double* __restrict out) {
    constexpr std::size_t kLanes = 16;
    double acc[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
        for (std::size_t k = 0; k < kLanes; ++k) acc[k] += x[i + k];
    for (std::size_t k = 0; i < n; ++i, ++k) acc[k] += x[i];
    for (std::size_t width = kLanes / 2; width > 0; width /= 2)
        for (std::size_t k = 0; k < width; ++k) acc[k] += acc[k + width];
    *out = acc[0];
}
DS_DISPATCHED(sum_values, (const double* x, std::size_t n, double* out), (x, n, out))

}  // namespace

double sum_half(const ParityArray& x, unsigned p) {
    double s = 0.0;
    sum_values(x.half(p), p ? x.size() / 2 : (x.size() + 1) / 2, &s);
    return s;
}

void split_axial_friction(AxialGrid& g) {
    g.lattice_static.assign(g.node_static);
    g.lattice_dynamic.assign(g.node_dynamic);
    g.free_interior_node = false;
    for (std::size_t j = 1; j < g.segments; ++j) g.free_interior_node |= !(g.node_static[j] > 0.0);
}

void split_axial_nodes(AxialGrid& g) {
    const std::size_t n = g.segments;
    // The ends have their own solves (solve_axial_top, solve_axial_bit): their entries are not read.
    std::vector<double> M(n + 1, 1.0), inv_m(n + 1, 1.0), two_za(n + 1, 0.0), two_zb(n + 1, 0.0);
    for (std::size_t j = 1; j < n; ++j) {
        const double za = g.seg_impedance[j - 1], zb = g.seg_impedance[j];
        M[j] = za + zb + g.node_viscous[j];
        inv_m[j] = 1.0 / M[j];
        two_za[j] = 2.0 * za;
        two_zb[j] = 2.0 * zb;
    }
    g.lattice_weight.assign(g.node_weight);
    g.lattice_mass.assign(M);
    g.lattice_inv_mass.assign(inv_m);
    g.lattice_two_z_above.assign(two_za);
    g.lattice_two_z_below.assign(two_zb);
    g.lattice_seg_impedance.assign(g.seg_impedance);
    split_axial_friction(g);
}

void update_axial_interior(const AxialGrid& g, ParityArray& c, ParityArray& speed, ParityArray& reaction,
                           std::int64_t n, unsigned shift, const AxialContact* contact) {
    const std::size_t segs = g.segments, j0 = first_active(1, n, shift);
    if (j0 >= segs) return;
    if (contact) {  // the coupled law, all active interior nodes in one batch (coupled_friction.hpp)
        const CoupledGrid cg{contact->law,          contact->joints,      true,
                             segs,                  &g.lattice_weight,    contact->cross_speed,
                             contact->cross_share,  contact->scratch};
        update_coupled_nodes(cg, c, speed, &reaction, n, shift);
        return;
    }
    // The streams of nodes j0, j0 + 2, ... on the parity storage (as wave.cpp): node j = 2k has its slot j−1 at
    // odd[k−1] and j at even[k], node j = 2k + 1 at even[k] and odd[k]; its own values at index k of its half.
    const unsigned p = j0 & 1u;
    const std::size_t k0 = j0 >> 1, m = (segs - j0 + 1) / 2;
    double* a = p ? c.even() + k0 : c.odd() + k0 - 1;
    double* b = p ? c.odd() + k0 : c.even() + k0;
    auto at = [&](const ParityArray& x) { return x.half(p) + k0; };
    (g.free_interior_node ? axial_nodes : axial_friction_nodes)(
        a, b, speed.half(p) + k0, reaction.half(p) + k0, at(g.lattice_weight), at(g.lattice_static),
        at(g.lattice_dynamic), at(g.lattice_mass), at(g.lattice_inv_mass), at(g.lattice_two_z_above),
        at(g.lattice_two_z_below), m);
}

AxialEndResult solve_axial_top(const Parameters& p, const AxialGrid& g, const Inputs& in, double beta_in,
                               double v_prev, const AxialContact* contact) {
    const double z = g.seg_impedance.front(), d = g.node_viscous.front(), w = g.node_weight.front();
    const double cs = g.node_static.front(), cd = g.node_dynamic.front();
    AxialEndResult r{};
    if (p.axial_top_mode == static_cast<int>(AxialTopMode::HookForce)) {
        // (ζ_0 + d_0)·v + Q = W_0 − H − β_in
        const double M = z + d, R = w - in.hook_force - beta_in;
        if (contact) {
            r.v = solve_coupled_node(M, R, cs, cd, contact->omega_c * contact->radius[0], 1.0, cross_at(*contact, 0),
                                     v_prev, contact->law->stick_band)
                      .omega;
        } else {
            r.v = cs > 0.0 ? coulomb_node_speed(R, cs, cd, coulomb_constants(cs, cd, M, 0.0), v_prev) : R / M;
        }
        r.force = in.hook_force;
        r.side_friction = R - M * r.v;
    } else {
        r.v = in.hoist_velocity;
        const double q = contact ? coupled_sliding_reaction(r.v, cs, cd, contact->omega_c * contact->radius[0], 1.0,
                                                            cross_at(*contact, 0), contact->law->stick_band)
                         : r.v == 0.0 ? 0.0 : sign_of(r.v) * cd;
        r.force = w - beta_in - z * r.v - q - d * r.v;  // the hook holds the top half-cell and the string below
        r.side_friction = q;
    }
    r.outgoing = beta_in + 2.0 * z * r.v;
    return r;
}

DelayedPosition delayed_position(const AxialState& s, double phi_end, double blade_angle, double dt,
                                 std::int64_t step_end) {
    const auto& ph = s.history_angle;
    const auto& xs = s.history_position;
    const std::size_t n = ph.size();
    if (n == 0) return {0.0, 0.0};
    const double target = phi_end - blade_angle;
    // Scan forward from the oldest kept sample (the last bracket, see record_bit_history): k is the last
    // sample before the first one that lies less than a blade angle behind. O(1) per step while the bit
    // turns forward; for a monotone angle it is the newest sample a full blade angle behind.
    if (phi_end - ph[0] >= blade_angle) {
        std::size_t i = 0;
        while (i + 1 < n && phi_end - ph[i + 1] >= blade_angle) ++i;
        const double step_i = static_cast<double>(s.history_first_step + static_cast<std::int64_t>(i));
        if (i + 1 < n && ph[i + 1] > ph[i]) {
            const double th = std::clamp((target - ph[i]) / (ph[i + 1] - ph[i]), 0.0, 1.0);
            return {xs[i] + th * (xs[i + 1] - xs[i]), (static_cast<double>(step_end) - step_i - th) * dt};
        }
        return {xs[i], (static_cast<double>(step_end) - step_i) * dt};
    }
    // The history does not reach back one blade passage: the surface at the oldest sample (at the start,
    // the flat bottom of the hole the bit starts on).
    return {xs.front(), static_cast<double>(step_end - s.history_first_step) * dt};
}

void record_bit_history(AxialState& s, double phi, double x, double blade_angle, double dt,
                        double history_duration, std::int64_t step) {
    if (s.history_angle.empty()) s.history_first_step = step;
    s.history_angle.push_back(phi);
    s.history_position.push_back(x);
    // Prune: keep from the bracket of the next step's search (the last sample before the first one less
    // than a blade angle behind the newest), scanning forward as delayed_position does.
    const std::size_t n = s.history_angle.size();
    std::size_t keep_from = 0;
    if (phi - s.history_angle[0] >= blade_angle)
        while (keep_from + 1 < n && phi - s.history_angle[keep_from + 1] >= blade_angle) ++keep_from;
    const double cap_d = std::ceil(history_duration / dt) + 1.0;
    const std::size_t cap = static_cast<std::size_t>(std::max(2.0, std::min(cap_d, 1e8)));
    if (n - keep_from > cap) keep_from = n - cap;
    for (std::size_t i = 0; i < keep_from; ++i) {
        s.history_angle.pop_front();
        s.history_position.pop_front();
    }
    s.history_first_step += static_cast<std::int64_t>(keep_from);
}

AxialBitResult solve_axial_bit(const Parameters& p, const AxialGrid& g, double alpha_in, double v_prev,
                               double x_prev, const DelayedPosition& delayed, double dt, const AxialContact* coupling) {
    const std::size_t n = g.segments;
    const double z = g.seg_impedance.back(), d = g.node_viscous[n], w = g.node_weight[n];
    double c_side = g.node_dynamic[n];  // sliding friction of the bit half-cell (see docs)
    double drag = 0.0;  // coupled and rotating: the half-cell's drag f(s)/s per unit v, static → dynamic law
    if (coupling) {
        const CrossMotion cross = cross_at(*coupling, n);
        if (cross.speed != 0.0) {
            const double s = std::sqrt(cross.speed * cross.speed + v_prev * v_prev);
            double slope = 0.0;
            const double v_c = coupling->omega_c * coupling->radius[n];
            const double f = coupling->law->stick_band ? (s > v_c ? c_side : g.node_static[n])
                                                       : side_sliding_torque(s, g.node_static[n], c_side, v_c, slope);
            drag = f / s;
            c_side = 0.0;
        } else {
            c_side *= disc_remainder(cross.share);
        }
    }
    const double M = z + d + drag, R = alpha_in + w;
    AxialBitResult out{};
    double part[2] = {0.0, 0.0};
    Jump jumps[2];
    std::size_t nj = 0;
    double offset = 0.0;
    if (c_side > 0.0) {
        jumps[nj++] = {0.0, 2.0 * c_side};
        offset = -c_side;
    }
    double v = 0.0, bit_force = 0.0;
    bool held = false;  // the rigid bottom holds the node (bit.model 1)
    switch (static_cast<BitModel>(p.bit_model)) {
        case BitModel::Regenerative: {
            const double a = p.bit_radius, eps = p.bit_specific_energy, N = static_cast<double>(p.bit_blades);
            const double kc = a * p.bit_cutter_ratio * eps;  // W_c = kc·d
            const double d0 = N * (x_prev + 0.5 * dt * v_prev - delayed.position);
            const double slope = 0.5 * N * dt;  // dd/dv
            const double v_star = -d0 / slope;
            const double wf0 = p.bit_contact_strength * a * p.bit_wearflat_length;
            std::size_t contact = 2;
            if (wf0 > 0.0) {  // at max(0, v*) >= 0: after the side-friction jump at 0
                contact = nj;
                jumps[nj++] = {std::max(0.0, v_star), wf0};
            }
            v = solve_piecewise(M, R, kc * slope, v_star, offset, jumps, nj, part);
            const double wf = contact < 2 ? part[contact] : 0.0;
            const double depth = std::max(0.0, d0 + slope * v);
            bit_force = kc * depth + wf;
            out.depth_of_cut = depth;
            out.end.contact = wf;
            out.torque_capacity = 0.5 * a * a * eps * depth + 0.5 * p.bit_contact_friction * p.bit_geometry_factor * a * wf;
            break;
        }
        case BitModel::VelocityWeakening: {
            // Rigid bottom at X = 0 (no drilling): unilateral, plastic contact.
            v = solve_piecewise(M, R, 0.0, 0.0, offset, jumps, nj, part);
            const double x_new = x_prev + 0.5 * dt * (v_prev + v);
            if (x_new >= 0.0 && v > 0.0) {
                v = 0.0;
                bit_force = R;  // the bottom holds what arrives (the half-cell friction takes none)
                held = true;
            }
            break;
        }
        case BitModel::None:
            v = solve_piecewise(M, R, 0.0, 0.0, offset, jumps, nj, part);
            break;
    }
    out.end.v = v;
    out.end.force = bit_force;
    out.end.side_friction = held ? 0.0 : c_side > 0.0 ? part[0] - c_side : drag * v;
    out.end.outgoing = alpha_in - 2.0 * z * v;
    return out;
}

}  // namespace drillstring
