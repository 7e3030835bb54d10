#include "drillstring/well_friction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "clones.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/wave.hpp"
#include "drillstring/well.hpp"

namespace drillstring {
namespace {

std::vector<Section> solver_sections(const Parameters& p) {
    std::vector<Section> secs;
    for (const Section& s : p.effective_sections())
        if (s.length > 0.0) secs.push_back(s);
    return secs;
}

// The friction factors at measured depth md: the hole interval's where it sets them, else the case's.
void friction_factors(const Parameters& p, double md, double& mu_s, double& mu_d) {
    mu_s = p.side_friction_static_coefficient;
    mu_d = p.side_friction_dynamic_coefficient;
    if (const HoleInterval* h = hole_interval_at(p.well, md)) {
        if (h->static_friction >= 0.0) mu_s = h->static_friction;
        if (h->dynamic_friction >= 0.0) mu_d = h->dynamic_friction;
    }
}

// Per segment of a grid whose sections are `spans` (first_segment, cells) over `secs`: the contact at the
// segment midpoint, premultiplied by m² with m = μ_s·k·Δx/2, k the contact radius (torsional) or 1 (axial).
template <class Span>
SegmentContact segment_contact(const Parameters& p, const std::vector<Span>& spans, const std::vector<double>& node_depth,
                               const std::vector<double>& seg_length, bool torsional) {
    const std::vector<Section> secs = solver_sections(p);
    const Trajectory trajectory(p.well);
    const std::size_t n = seg_length.size();
    SegmentContact c;
    for (auto* v : {&c.a, &c.b, &c.c, &c.dynamic_ratio, &c.weight}) v->assign(n, 0.0);
    for (std::size_t k = 0; k < spans.size(); ++k) {
        const Section& s = secs[k];
        const double wb = s.buoyed_weight_per_length(p.mud_density);
        const double radius = torsional ? s.contact_radius() : 1.0;
        for (std::size_t j = spans[k].first_segment; j < spans[k].first_segment + spans[k].cells; ++j) {
            const double mid = 0.5 * (node_depth[j] + node_depth[j + 1]);
            const WellPoint point = trajectory.at(mid);
            const NormalForceGeometry geo = normal_force_geometry(point);
            double mu_s = 0.0, mu_d = 0.0;
            friction_factors(p, mid, mu_s, mu_d);
            const double m = mu_s * radius * 0.5 * seg_length[j];
            const double m2 = m * m;
            c.a[j] = m2 * geo.curvature_squared;
            c.b[j] = m2 * 2.0 * wb * geo.curvature_down;
            c.c[j] = m2 * wb * wb * geo.sin2_inclination;
            c.dynamic_ratio[j] = mu_s > 0.0 ? mu_d / mu_s : 0.0;
            c.weight[j] = wb * point.tangent.z() * seg_length[j];
        }
    }
    return c;
}

// One square root per segment; branch-free so that it vectorises (clones.hpp).
DS_KERNEL void half_cells_kernel(std::size_t n, const double* __restrict a, const double* __restrict b,
                          const double* __restrict c, const double* __restrict ratio, const double* __restrict tension,
                          double* __restrict hs, double* __restrict hd) {
    for (std::size_t j = 0; j < n; ++j) {
        const double t = tension[j];
        // ≥ 0 exactly (a squared norm); the clamp only removes round-off below zero.
        const double s = std::sqrt(std::max(0.0, (a[j] * t + b[j]) * t + c[j]));
        hs[j] = s;
        hd[j] = ratio[j] * s;
    }
}
DS_DISPATCHED(half_cells, (std::size_t n, const double* a, const double* b, const double* c, const double* ratio,
               const double* tension, double* hs, double* hd),
              (n, a, b, c, ratio, tension, hs, hd))

// Segment k carries the wave the node active at the last step sent into it: α = P + ζv from node k (down), or
// β = P − ζv from node k + 1 (up). On the parity storage the segments of one parity are one stream, and so are
// the speeds of the active nodes: node k of the segments sent from above, node k + 1 of those sent from below.
// The tension is written in index order (stride 2 from the kernel's view: t points at the segment's slot).
DS_KERNEL void tension_from_above_kernel(std::size_t m, const double* __restrict z, const double* __restrict c,
                                         const double* __restrict v, double* __restrict t) {
    for (std::size_t i = 0; i < m; ++i) t[2 * i] = z[i] * v[i] - c[i];
}
DS_DISPATCHED(tension_from_above, (std::size_t m, const double* z, const double* c, const double* v, double* t),
              (m, z, c, v, t))
DS_KERNEL void tension_from_below_kernel(std::size_t m, const double* __restrict z, const double* __restrict c,
                                         const double* __restrict v, double* __restrict t) {
    for (std::size_t i = 0; i < m; ++i) t[2 * i] = -(c[i] + z[i] * v[i]);
}
DS_DISPATCHED(tension_from_below, (std::size_t m, const double* z, const double* c, const double* v, double* t),
              (m, z, c, v, t))

// The node capacities from the half-cells: node j gets segment j−1's half (its part `above`) and segment j's;
// with a coupled node law (law_cs non-null) also its copies of C_s, C_d and the fall (C_s − C_d)/(k·ω_c).
DS_KERNEL void lump_nodes_kernel(std::size_t segs, const double* __restrict hs, const double* __restrict hd,
                          double* __restrict ns, double* __restrict nd, double* __restrict as, double* __restrict ad) {
    for (std::size_t j = 1; j < segs; ++j) {
        ns[j] = hs[j - 1] + hs[j];
        nd[j] = hd[j - 1] + hd[j];
        as[j] = hs[j - 1];
        ad[j] = hd[j - 1];
    }
}
DS_DISPATCHED(lump_nodes, (std::size_t segs, const double* hs, const double* hd, double* ns, double* nd, double* as,
               double* ad),
              (segs, hs, hd, ns, nd, as, ad))

// With a coupled node law: the node capacities in index order (lump_nodes' sums) and then the law's lattice from
// them in one pass over the node pairs 2k, 2k + 1 (both halves at index k): C_s, C_d and the fall
// (C_s − C_d)·inv_v on the parity storage.
DS_KERNEL void lump_pairs_kernel(std::size_t segs, const double* __restrict hs, const double* __restrict hd,
                                 double* __restrict ns, double* __restrict nd) {
    for (std::size_t j = 1; j < segs; ++j) {
        ns[j] = hs[j - 1] + hs[j];
        nd[j] = hd[j - 1] + hd[j];
    }
}
DS_DISPATCHED(lump_pairs, (std::size_t segs, const double* hs, const double* hd, double* ns, double* nd),
              (segs, hs, hd, ns, nd))

DS_KERNEL void split_law_kernel(std::size_t pairs, const double* __restrict ns, const double* __restrict nd,
                                const double* __restrict inv_v, double* __restrict cs_even, double* __restrict cd_even,
                                double* __restrict drop_even, double* __restrict cs_odd, double* __restrict cd_odd,
                                double* __restrict drop_odd) {
    for (std::size_t k = 0; k < pairs; ++k) {
        const double s0 = ns[2 * k], d0 = nd[2 * k], s1 = ns[2 * k + 1], d1 = nd[2 * k + 1];
        cs_even[k] = s0;
        cd_even[k] = d0;
        drop_even[k] = (s0 - d0) * inv_v[2 * k];
        cs_odd[k] = s1;
        cd_odd[k] = d1;
        drop_odd[k] = (s1 - d1) * inv_v[2 * k + 1];
    }
}
DS_DISPATCHED(split_law,
              (std::size_t pairs, const double* ns, const double* nd, const double* inv_v, double* cs_even,
               double* cd_even, double* drop_even, double* cs_odd, double* cd_odd, double* drop_odd),
              (pairs, ns, nd, inv_v, cs_even, cd_even, drop_even, cs_odd, cd_odd, drop_odd))

std::vector<double> inverse_contact_speed(const CoupledNodeLaw& law) {
    std::vector<double> inv(law.k.size(), 0.0);
    for (std::size_t j = 0; j < inv.size(); ++j) {
        const double v_c = law.transition[j] * law.k[j];
        inv[j] = v_c > 0.0 ? 1.0 / v_c : 0.0;
    }
    return inv;
}

void refresh_joints(std::vector<JointContact>& joints, const std::vector<double>& hs, const std::vector<double>& hd) {
    for (JointContact& jc : joints) {
        const std::size_t j = jc.node;  // a section joint: an interior node, segments j−1 above and j below
        jc.c_s[0] = hs[j - 1];
        jc.c_s[1] = hs[j];
        jc.c_d[0] = hd[j - 1];
        jc.c_d[1] = hd[j];
    }
}

std::vector<double> midpoints(const std::vector<double>& node_depth) {
    std::vector<double> mid(node_depth.size() - 1);
    for (std::size_t j = 0; j < mid.size(); ++j) mid[j] = 0.5 * (node_depth[j] + node_depth[j + 1]);
    return mid;
}

}  // namespace

void validate_well_friction(const Parameters& p) {
    for (const HoleInterval& h : p.well.intervals) {
        const double mu_s = h.static_friction >= 0.0 ? h.static_friction : p.side_friction_static_coefficient;
        const double mu_d = h.dynamic_friction >= 0.0 ? h.dynamic_friction : p.side_friction_dynamic_coefficient;
        if (mu_d > mu_s) {
            std::ostringstream os;
            os << "interval [" << h.top << ", " << h.bottom << "] m" << (h.name.empty() ? "" : " (" + h.name + ")")
               << ": the dynamic friction factor " << mu_d << " exceeds the static one " << mu_s
               << " (an unset factor is side_friction.static/dynamic_coefficient); it must be in [0, " << mu_s << "]";
            throw ParameterError("well.intervals", os.str());
        }
    }
}

SegmentContact torsion_segment_contact(const Parameters& p, const Grid& g) {
    return segment_contact(p, g.sections, g.node_depth, g.seg_length, true);
}

SegmentContact axial_segment_contact(const Parameters& p, const AxialGrid& g) {
    return segment_contact(p, g.sections, g.node_depth, g.seg_length, false);
}

void half_cell_capacities(const SegmentContact& s, const double* tension, double* half_static, double* half_dynamic) {
    half_cells(s.segments(), s.a.data(), s.b.data(), s.c.data(), s.dynamic_ratio.data(), tension, half_static,
               half_dynamic);
}

void static_tension(const SegmentContact& s, double weight_on_bit, double* tension) {
    // T at segment k's midpoint: −W + ½w_k + Σ_{i>k} w_i (the midpoint rule of ∫_s^L w_b·t_z ds'); the same as
    // the hanging axial grid's segment force, whose nodes carry half of each adjacent segment's weight.
    const std::size_t n = s.segments();
    double below = -weight_on_bit;  // tension just above the bottom end of segment k
    for (std::size_t k = n; k-- > 0;) {
        tension[k] = below + 0.5 * s.weight[k];
        below += s.weight[k];
    }
}

void axial_segment_tension(const AxialGrid& g, const ParityArray& c, const ParityArray& v, std::int64_t n,
                           unsigned shift, double* tension) {
    const std::size_t segs = g.segments;
    const unsigned p = active_at(0, n, shift) ? 0u : 1u;  // the parity of the nodes active at step n
    for (unsigned q = 0; q < 2; ++q) {  // the segments 2i + q
        const std::size_t m = q ? segs / 2 : (segs + 1) / 2;
        const double* z = g.lattice_seg_impedance.half(q);
        // From below: node 2i + q + 1 is at index i + q of its half.
        if (q == p)
            tension_from_above(m, z, c.half(q), v.half(p), tension + q);
        else
            tension_from_below(m, z, c.half(q), v.half(p) + q, tension + q);
    }
}

void lump_half_cells(const std::vector<double>& hs, const std::vector<double>& hd, std::vector<double>& node_static,
                     std::vector<double>& node_dynamic, std::vector<double>& node_static_above,
                     std::vector<double>& node_dynamic_above) {
    const std::size_t n = hs.size();
    for (auto* v : {&node_static, &node_dynamic, &node_static_above, &node_dynamic_above}) v->resize(n + 1);
    node_static[0] = hs[0];
    node_dynamic[0] = hd[0];
    node_static_above[0] = node_dynamic_above[0] = 0.0;
    lump_nodes(n, hs.data(), hd.data(), node_static.data(), node_dynamic.data(), node_static_above.data(),
               node_dynamic_above.data());
    node_static[n] = node_static_above[n] = hs[n - 1];
    node_dynamic[n] = node_dynamic_above[n] = hd[n - 1];
}

void apply_well_friction(const Parameters& p, Grid& g) {
    const SegmentContact c = torsion_segment_contact(p, g);
    std::vector<double> tension(c.segments()), hs(c.segments()), hd(c.segments());
    static_tension(c, 0.0, tension.data());
    half_cell_capacities(c, tension.data(), hs.data(), hd.data());
    lump_half_cells(hs, hd, g.node_static, g.node_dynamic, g.node_static_above, g.node_dynamic_above);
}

void apply_well_friction(const Parameters& p, AxialGrid& g) {
    const SegmentContact c = axial_segment_contact(p, g);
    std::vector<double> tension(c.segments()), hs(c.segments()), hd(c.segments());
    static_tension(c, 0.0, tension.data());
    half_cell_capacities(c, tension.data(), hs.data(), hd.data());
    lump_half_cells(hs, hd, g.node_static, g.node_dynamic, g.node_static_above, g.node_dynamic_above);
    g.node_weight = lump_to_nodes(c.weight);
    g.total_weight = 0.0;
    for (double w : g.node_weight) g.total_weight += w;
}

WellFriction build_well_friction(const Parameters& p, const Grid& g, const AxialGrid* a) {
    WellFriction w;
    w.torsion = torsion_segment_contact(p, g);
    w.torsion_tension.assign(g.segments, 0.0);
    std::size_t most = g.segments;
    if (a) {
        w.axial = axial_segment_contact(p, *a);
        w.axial_tension.assign(a->segments, 0.0);
        const std::vector<DepthSample> at = locate_depths(midpoints(g.node_depth), midpoints(a->node_depth));
        for (const DepthSample& d : at) {  // as sample_at, without its branch
            w.torsion_lower.push_back(d.lower);
            w.torsion_upper.push_back(d.weight == 0.0 ? d.lower : d.lower + 1);
            w.torsion_weight.push_back(d.weight);
        }
        most = std::max(most, a->segments);
    }
    w.half_static.assign(most, 0.0);
    w.half_dynamic.assign(most, 0.0);
    return w;
}

namespace {

DS_KERNEL void interpolate_kernel(std::size_t n, const std::size_t* __restrict lower, const std::size_t* __restrict upper,
                           const double* __restrict weight, const double* __restrict x, double* __restrict out) {
    for (std::size_t j = 0; j < n; ++j) out[j] = (1.0 - weight[j]) * x[lower[j]] + weight[j] * x[upper[j]];
}
DS_DISPATCHED(interpolate, (std::size_t n, const std::size_t* lower, const std::size_t* upper, const double* weight,
               const double* x, double* out),
              (n, lower, upper, weight, x, out))

}  // namespace

void interpolate_torsion_tension(WellFriction& w) {
    interpolate(w.torsion_tension.size(), w.torsion_lower.data(), w.torsion_upper.data(), w.torsion_weight.data(),
                w.axial_tension.data(), w.torsion_tension.data());
}

namespace {

// The coupled path of a refresh: node capacities and the law's lattice from the n half-cells. The parts from the
// half-cell above (node_static_above) keep their construction values: only the joints need them, and
// refresh_joints updates those from the half-cells.
template <class G>
void lump_into_law(std::size_t n, const double* hs, const double* hd, const double* inv_v, G& g, CoupledLattice& l) {
    g.node_static.resize(n + 1);
    g.node_dynamic.resize(n + 1);
    double* ns = g.node_static.data();
    double* nd = g.node_dynamic.data();
    ns[0] = hs[0];
    nd[0] = hd[0];
    lump_pairs(n, hs, hd, ns, nd);
    ns[n] = hs[n - 1];
    nd[n] = hd[n - 1];
    const std::size_t nodes = n + 1, pairs = nodes / 2;
    split_law(pairs, ns, nd, inv_v, l.c_s.even(), l.c_d.even(), l.drop.even(), l.c_s.odd(), l.c_d.odd(), l.drop.odd());
    if (nodes & 1u) {  // the last node, even, has no partner
        l.c_s.even()[pairs] = ns[n];
        l.c_d.even()[pairs] = nd[n];
        l.drop.even()[pairs] = (ns[n] - nd[n]) * inv_v[n];
    }
}

template <class G>
void refresh(const SegmentContact& c, const std::vector<double>& tension, WellFriction& w, G& g,
             CoupledNodeLaw* law, std::vector<double>* inv_speed, std::vector<JointContact>* joints) {
    const std::size_t n = c.segments();
    // Sized for the larger grid (build_well_friction); the independent path's lumping takes the size as n.
    if (!law || w.half_static.size() < n) {
        w.half_static.resize(n);
        w.half_dynamic.resize(n);
    }
    half_cell_capacities(c, tension.data(), w.half_static.data(), w.half_dynamic.data());
    if (law) {
        if (inv_speed->size() != law->k.size()) *inv_speed = inverse_contact_speed(*law);
        lump_into_law(n, w.half_static.data(), w.half_dynamic.data(), inv_speed->data(), g, law->lattice);
        refresh_joints(*joints, w.half_static, w.half_dynamic);
    } else {
        lump_half_cells(w.half_static, w.half_dynamic, g.node_static, g.node_dynamic, g.node_static_above,
                        g.node_dynamic_above);
    }
}

}  // namespace

void refresh_torsion_capacities(WellFriction& w, Grid& g, FrictionCoupling* coupling) {
    refresh(w.torsion, w.torsion_tension, w, g, coupling ? &coupling->torsion_law : nullptr,
            &w.torsion_inv_contact_speed, coupling ? &coupling->torsion_joints : nullptr);
    if (!coupling) split_node_friction(g);  // the coupled batch reads its own lattice (refreshed above)
}

void refresh_axial_capacities(WellFriction& w, AxialGrid& a, FrictionCoupling* coupling) {
    refresh(w.axial, w.axial_tension, w, a, coupling ? &coupling->axial_law : nullptr, &w.axial_inv_contact_speed,
            coupling ? &coupling->axial_joints : nullptr);
    if (!coupling) split_axial_friction(a);
}

}  // namespace drillstring
