#include "drillstring/wave.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "clones.hpp"
#include "drillstring/friction.hpp"

// The uniform-section loops are the hot path: branch-free (friction.hpp) and dispatched at run time
// (clones.hpp). Node j owns the slots c[j−1], c[j] for the step.

namespace drillstring {

void lattice_to_waves(const std::vector<double>& c, std::int64_t n, unsigned shift, std::vector<double>& down,
                      std::vector<double>& up) {
    down.assign(c.size(), 0.0);
    up.assign(c.size(), 0.0);
    for (std::size_t j = 0; j < c.size(); ++j) (active_at(j, n, shift) ? down : up)[j] = c[j];
}

void waves_to_lattice(const std::vector<double>& down, const std::vector<double>& up, std::int64_t n, unsigned shift,
                      std::vector<double>& c) {
    c.assign(down.size(), 0.0);
    for (std::size_t j = 0; j < down.size(); ++j) c[j] = active_at(j, n, shift) ? down[j] : up[j];
}

namespace {

// The kernels run over m active nodes of one section: node i reads α_in = a[i] (its slot j−1) and β_in = b[i]
// (its slot j) and its previous speed w[i], and writes back β_out, α_out and its speed. On the parity storage
// a, b and w are contiguous (wave.hpp), so the loops vectorise without shuffles.

// What every kernel writes for node i once it has its speed ω: ω, and the waves it sends, α_in − 2ζω into the
// segment above (a[i]) and β_in + 2ζω into the one below (b[i]).
DS_KERNEL void send(double* __restrict a, double* __restrict b, double* __restrict w, std::size_t i, double alpha,
                    double beta, double omega, double two_z) {
    const double push = two_z * omega;
    w[i] = omega;
    a[i] = alpha - push;
    b[i] = beta + push;
}

// Impedance z on both sides and per-node side friction cs, cd.
DS_KERNEL void uniform_nodes_kernel(double* __restrict a, double* __restrict b, double* __restrict w,
                                    const double* __restrict cs, const double* __restrict cd, double z, double M,
                                    double omega_c, std::size_t m) {
    const double two_z = 2.0 * z;
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const CoulombConstants k = coulomb_constants(cs[i], cd[i], M, omega_c);
        send(a, b, w, i, alpha, beta, coulomb_node_speed(alpha - beta, cs[i], cd[i], k, w[i]), two_z);
    }
}
DS_DISPATCHED(uniform_nodes,
              (double* a, double* b, double* w, const double* cs, const double* cd, double z, double M, double omega_c,
               std::size_t m),
              (a, b, w, cs, cd, z, M, omega_c, m))

// Side friction uniform along the section (a constant inclination): the law's constants are shared and the loop
// streams only the lattice waves and the speeds. With a transition band (ω_c > 0) the sliding threshold is C_s
// whatever the previous speed (slide_on = C_s), so that speed is not read: coulomb_node_speed with the
// threshold written as C_s, the same operations.
DS_KERNEL void band_ramp_nodes_kernel(double* __restrict a, double* __restrict b, double* __restrict w, double cs,
                                      double cd, double z, CoulombConstants k, std::size_t m) {
    const double two_z = 2.0 * z;
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const double R = alpha - beta, r = std::abs(R);
        const bool in_band = r <= k.band_edge;  // the operands chosen first: one subtraction and product, not two
        const double u = (r - (in_band ? cs : cd)) * (in_band ? k.inv_band : k.inv_m);
        send(a, b, w, i, alpha, beta, r > cs ? std::copysign(u, R) : 0.0, two_z);
    }
}
DS_DISPATCHED(band_ramp_nodes,
              (double* a, double* b, double* w, double cs, double cd, double z, const CoulombConstants& k, std::size_t m),
              (a, b, w, cs, cd, z, k, m))

// The same without a transition band (ω_c = 0, classical Coulomb): the band branch is left out.
DS_KERNEL void coulomb_nodes_kernel(double* __restrict a, double* __restrict b, double* __restrict w, double cs,
                                    double cd, double z, CoulombConstants k, std::size_t m) {
    const double two_z = 2.0 * z;
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        send(a, b, w, i, alpha, beta, coulomb_node_speed_no_band(alpha - beta, cs, cd, k, w[i]), two_z);
    }
}
DS_DISPATCHED(coulomb_nodes,
              (double* a, double* b, double* w, double cs, double cd, double z, const CoulombConstants& k, std::size_t m),
              (a, b, w, cs, cd, z, k, m))

// The same for ordered capacities, 0 ≤ C_d ≤ C_s, and 1/M > 0 (coulomb_nodes_any checks): a sliding node then has
// |R| > C_d (its threshold, C_s or min(C_d·(1 + margin), C_s), is at least C_d), so (|R| − C_d)·(1/M) ≥ +0 and
// copysign((|R| − C_d)·(1/M), R) = (R − copysign(C_d, R))·(1/M) bit for bit, rounding to nearest being symmetric:
// one vector operation fewer per node.
DS_KERNEL void coulomb_ordered_nodes_kernel(double* __restrict a, double* __restrict b, double* __restrict w,
                                            double cs, double cd, double z, CoulombConstants k, std::size_t m) {
    const double two_z = 2.0 * z;
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        const double R = alpha - beta, r = std::abs(R);
        const double threshold = (R * w[i] > 0.0) ? k.slide_on : cs;
        send(a, b, w, i, alpha, beta, r > threshold ? (R - std::copysign(cd, R)) * k.inv_m : 0.0, two_z);
    }
}
DS_DISPATCHED(coulomb_ordered_nodes,
              (double* a, double* b, double* w, double cs, double cd, double z, const CoulombConstants& k, std::size_t m),
              (a, b, w, cs, cd, z, k, m))

// coulomb_nodes, by the shorter form where its conditions hold (capacities from friction coefficients always
// meet them: μ_d ≤ μ_s is checked with the parameters).
void coulomb_nodes_any(double* a, double* b, double* w, double cs, double cd, double z, const CoulombConstants& k,
                       std::size_t m) {
    if (cd >= 0.0 && cs >= cd && k.inv_m > 0.0)
        coulomb_ordered_nodes(a, b, w, cs, cd, z, k, m);
    else
        coulomb_nodes(a, b, w, cs, cd, z, k, m);
}

// The stick band (side_friction.model 1) with per-node side friction.
DS_KERNEL void band_nodes_kernel(double* __restrict a, double* __restrict b, double* __restrict w,
                                 const double* __restrict cs, const double* __restrict cd, double z, double inv_m,
                                 double omega_c, std::size_t m) {
    const double two_z = 2.0 * z;
    for (std::size_t i = 0; i < m; ++i) {
        const double alpha = a[i], beta = b[i];
        send(a, b, w, i, alpha, beta, band_node_speed(alpha - beta, cs[i], cd[i], inv_m, omega_c, w[i]), two_z);
    }
}
DS_DISPATCHED(band_nodes,
              (double* a, double* b, double* w, const double* cs, const double* cd, double z, double inv_m,
               double omega_c, std::size_t m),
              (a, b, w, cs, cd, z, inv_m, omega_c, m))

// A section joint: impedance za above, zb below. `law`: coulomb_constants of the node (its inv_m is 1/M).
void joint_node(const Grid& g, ParityArray& c, ParityArray& w, std::size_t j, double omega_c, bool stick_band,
                const CoulombConstants& law) {
    const double za = g.seg_impedance[j - 1], zb = g.seg_impedance[j];
    const double alpha = c[j - 1], beta = c[j];
    const double cs = g.node_static[j], cd = g.node_dynamic[j];
    const double omega = stick_band ? band_node_speed(alpha - beta, cs, cd, law.inv_m, omega_c, w[j])
                                    : coulomb_node_speed(alpha - beta, cs, cd, law, w[j]);
    w[j] = omega;
    c[j - 1] = alpha - 2.0 * za * omega;
    c[j] = beta + 2.0 * zb * omega;
}

// The streams of active nodes j0, j0 + 2, ... (j0 ≥ 1) on the parity storage: node j = 2k has its slot j−1 at
// odd[k−1] and j at even[k]; node j = 2k + 1 has them at even[k] and odd[k]. Its speed and capacities are at
// index k of the half of its own parity.
struct NodeStreams {
    double *a, *b, *w;
    const double *cs, *cd;
};

NodeStreams streams_from(const Grid& g, ParityArray& c, ParityArray& speed, std::size_t j0) {
    const unsigned p = j0 & 1u;
    const std::size_t k0 = j0 >> 1;
    double* a = p ? c.even() + k0 : c.odd() + k0 - 1;
    double* b = p ? c.odd() + k0 : c.even() + k0;
    return {a, b, speed.half(p) + k0, g.lattice_static.half(p) + k0, g.lattice_dynamic.half(p) + k0};
}

}  // namespace

const CoulombConstants& SectionLaws::computed(std::size_t entry, const double (&key)[4]) {
    if (entry >= entries_.size()) entries_.resize(entry + 1);
    Entry& e = entries_[entry];
    std::memcpy(e.key, key, sizeof key);
    e.law = coulomb_constants(key[0], key[1], key[2], key[3]);
    e.valid = true;
    return e.law;
}

void update_interior_range(const Grid& g, ParityArray& c, ParityArray& speed, double omega_c, bool stick_band,
                           std::int64_t n, std::size_t lo, std::size_t hi, SectionLaws& laws) {
    stick_band = stick_band && omega_c > 0.0;  // without a band: the classical Coulomb law of the ramp model
    for (std::size_t k = 0; k < g.sections.size(); ++k) {
        const SectionSpan& s = g.sections[k];
        const std::size_t joint = s.first_segment;
        if (k > 0 && joint >= lo && joint < hi && active_at(joint, n)) {
            const double M = g.seg_impedance[joint - 1] + g.seg_impedance[joint] + g.node_viscous[joint];
            const CoulombConstants& law = laws.at(2 * k + 1, g.node_static[joint], g.node_dynamic[joint], M, omega_c);
            joint_node(g, c, speed, joint, omega_c, stick_band, law);
        }
        const std::size_t j0 = first_active(std::max(lo, s.first_segment + 1), n);
        const std::size_t j1 = std::min(hi, s.first_segment + s.cells);
        if (j0 >= j1) continue;
        const std::size_t m = (j1 - j0 + 1) / 2;  // active nodes j0, j0 + 2, ... < j1
        const NodeStreams at = streams_from(g, c, speed, j0);
        const std::size_t first = s.first_segment + 1;
        const double M = 2.0 * s.impedance + g.node_viscous[first];
        // The constants of the first interior node: those of the whole section when its friction is uniform.
        const double cs = g.node_static[first], cd = g.node_dynamic[first];
        if (stick_band) {
            const double inv_m = laws.at(2 * k, cs, cd, M, omega_c).inv_m;
            band_nodes(at.a, at.b, at.w, at.cs, at.cd, s.impedance, inv_m, omega_c, m);
        } else if (s.uniform_friction) {
            const CoulombConstants& law = laws.at(2 * k, cs, cd, M, omega_c);
            if (omega_c > 0.0)
                band_ramp_nodes(at.a, at.b, at.w, cs, cd, s.impedance, law, m);
            else
                coulomb_nodes_any(at.a, at.b, at.w, cs, cd, s.impedance, law, m);
        } else {
            uniform_nodes(at.a, at.b, at.w, at.cs, at.cd, s.impedance, M, omega_c, m);
        }
    }
}

}  // namespace drillstring
