#include "drillstring/wave.hpp"

#include "drillstring/friction.hpp"

// The uniform-section loop is the hot path. It is branch-free (friction.hpp) so the compiler vectorises
// it; on x86-64 with GNU ifunc support it is also compiled for AVX2 and chosen at run time, so the
// default build runs on any x86-64.
#if defined(__GNUC__) && defined(__x86_64__) && defined(__ELF__) && !defined(__clang__) && \
    !defined(DRILLSTRING_NO_DISPATCH)
#define DS_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define DS_CLONES
#endif

namespace drillstring {
namespace {

// Nodes j in [j0, j1) with impedance z on both sides; 1/M and ω_c shared.
DS_CLONES void uniform_nodes(const double* __restrict a_in, const double* __restrict b_in, double* __restrict a_out,
                             double* __restrict b_out, double* __restrict w, const double* __restrict cs,
                             const double* __restrict cd, double z, double inv_m, double omega_c, std::size_t j0,
                             std::size_t j1) {
    const double two_z = 2.0 * z;
    for (std::size_t j = j0; j < j1; ++j) {
        const double alpha = a_in[j - 1], beta = b_in[j];
        const double same = sliding_on_threshold(cs[j], cd[j], inv_m, omega_c);
        const double omega = coulomb_node_speed(alpha - beta, inv_m, cs[j], cd[j], same, w[j]);
        w[j] = omega;
        a_out[j] = beta + two_z * omega;
        b_out[j - 1] = alpha - two_z * omega;
    }
}

// The same with side friction uniform along the section (a constant inclination): two fewer memory
// streams per node.
DS_CLONES void uniform_nodes_const_friction(const double* __restrict a_in, const double* __restrict b_in,
                                            double* __restrict a_out, double* __restrict b_out,
                                            double* __restrict w, double cs, double cd, double z, double inv_m,
                                            double omega_c, std::size_t j0, std::size_t j1) {
    const double two_z = 2.0 * z, same = sliding_on_threshold(cs, cd, inv_m, omega_c);
    for (std::size_t j = j0; j < j1; ++j) {
        const double alpha = a_in[j - 1], beta = b_in[j];
        const double omega = coulomb_node_speed(alpha - beta, inv_m, cs, cd, same, w[j]);
        w[j] = omega;
        a_out[j] = beta + two_z * omega;
        b_out[j - 1] = alpha - two_z * omega;
    }
}

// A section joint: impedance za above, zb below.
void joint_node(const Grid& g, const WaveBuffers& buf, std::size_t j, double omega_c) {
    const double za = g.seg_impedance[j - 1], zb = g.seg_impedance[j];
    const double alpha = buf.a_in[j - 1], beta = buf.b_in[j];
    const double inv_m = 1.0 / (za + zb + g.node_viscous[j]);
    const double cs = g.node_static[j], cd = g.node_dynamic[j];
    const double omega =
        coulomb_node_speed(alpha - beta, inv_m, cs, cd, sliding_on_threshold(cs, cd, inv_m, omega_c), buf.speed[j]);
    buf.speed[j] = omega;
    buf.a_out[j] = beta + 2.0 * zb * omega;
    buf.b_out[j - 1] = alpha - 2.0 * za * omega;
}

}  // namespace

void update_interior(const Grid& g, const WaveBuffers& buf, double omega_c) {
    for (std::size_t k = 0; k < g.sections.size(); ++k) {
        const SectionSpan& s = g.sections[k];
        if (k > 0) joint_node(g, buf, s.first_segment, omega_c);
        const std::size_t j0 = s.first_segment + 1, j1 = s.first_segment + s.cells;
        if (j0 >= j1) continue;
        const double inv_m = 1.0 / (2.0 * s.impedance + g.node_viscous[j0]);
        if (s.uniform_friction) {
            uniform_nodes_const_friction(buf.a_in, buf.b_in, buf.a_out, buf.b_out, buf.speed, g.node_static[j0],
                                         g.node_dynamic[j0], s.impedance, inv_m, omega_c, j0, j1);
            continue;
        }
        uniform_nodes(buf.a_in, buf.b_in, buf.a_out, buf.b_out, buf.speed, g.node_static.data(),
                      g.node_dynamic.data(), s.impedance, inv_m, omega_c, j0, j1);
    }
}

}  // namespace drillstring
