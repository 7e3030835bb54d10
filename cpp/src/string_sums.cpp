#include "drillstring/string_sums.hpp"

#include "clones.hpp"

namespace drillstring {

namespace {

constexpr std::size_t kLanes = 16;

// The lanes added pairwise (8 + 8, 4 + 4, 2 + 2, 1 + 1): their fixed combination. Constant bounds, so the
// lanes stay in registers.
DS_KERNEL double combine_lanes(double* acc) {
    for (std::size_t k = 0; k < 8; ++k) acc[k] += acc[k + 8];
    for (std::size_t k = 0; k < 4; ++k) acc[k] += acc[k + 4];
    for (std::size_t k = 0; k < 2; ++k) acc[k] += acc[k + 2];
    return acc[0] + acc[1];
}

// The last m % 16 values: computed one by one into a block padded with −0.0 (x + −0.0 = x for every x, −0.0
// included), then added as a whole block, element i still into lane i mod 16. The lanes are never indexed
// with a run-time index, which would put them in memory.
template <class Value>
DS_KERNEL void add_tail(double* acc, std::size_t i, std::size_t m, Value value) {
    double block[kLanes];
    for (std::size_t k = 0; k < kLanes; ++k) block[k] = -0.0;
    for (std::size_t k = 0; i + k < m; ++k) block[k] = value(i + k);
    for (std::size_t k = 0; k < kLanes; ++k) acc[k] += block[k];
}

// Σ c² over m values; element i goes to lane i mod 16.
DS_KERNEL void squares_kernel(const double* __restrict c, std::size_t m, double* __restrict out) {
    double acc[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= m; i += kLanes)
        for (std::size_t k = 0; k < kLanes; ++k) acc[k] += c[i + k] * c[i + k];
    add_tail(acc, i, m, [c](std::size_t e) __attribute__((always_inline)) { return c[e] * c[e]; });
    *out = combine_lanes(acc);
}
DS_DISPATCHED(squares, (const double* c, std::size_t m, double* out), (c, m, out))

// The number of zeros among n values, in 16 lanes of counts.
DS_KERNEL void count_zeros_kernel(const double* __restrict x, std::size_t n, std::size_t* __restrict out) {
    std::uint64_t acc[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= n; i += kLanes)
        for (std::size_t k = 0; k < kLanes; ++k) acc[k] += x[i + k] == 0.0 ? 1u : 0u;
    std::uint64_t count = 0;
    for (; i < n; ++i) count += x[i] == 0.0 ? 1u : 0u;
    for (std::size_t k = 0; k < kLanes; ++k) count += acc[k];
    *out = static_cast<std::size_t>(count);
}
DS_DISPATCHED(count_zeros, (const double* x, std::size_t n, std::size_t* out), (x, n, out))

// The streams of m interior nodes j of one parity, by the index i of node j in its half: the lattice slots
// j − 1 (above) and j (below), the speeds of nodes j − 1, j, j + 1, ζ of segments j − 1 and j, node j's
// viscous coefficient.
struct FrictionStreams {
    const double *c_above, *c_below, *w_above, *w, *w_below, *z_above, *z_below, *viscous;
};

// Nodes active at the last step: above/below are the waves they sent (Simulator::interior_side_friction with
// fresh = true, the same operations).
DS_KERNEL double fresh_friction(const FrictionStreams& f, std::size_t i) {
    const double w = f.w[i];
    const double above = f.c_above[i] + f.z_above[i] * w;
    const double below = f.c_below[i] - f.z_below[i] * w;
    return above - below - f.viscous[i] * w;
}

// The other nodes: what they sent, recovered from the waves their neighbours turned since (fresh = false).
// 2ζ·ω as ζ·ω doubled: the same number (a factor 2 is exact), one stream fewer.
DS_KERNEL double settled_friction(const FrictionStreams& f, std::size_t i) {
    const double w = f.w[i];
    const double za = f.z_above[i] * f.w_above[i], zb = f.z_below[i] * f.w_below[i];
    const double above = (f.c_above[i] - (za + za)) + f.z_above[i] * w;
    const double below = (f.c_below[i] + (zb + zb)) - f.z_below[i] * w;
    return above - below - f.viscous[i] * w;
}

template <bool kFresh>
DS_KERNEL void friction_half_body(FrictionStreams f, std::size_t m, double* out) {
    double acc[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= m; i += kLanes)
        for (std::size_t k = 0; k < kLanes; ++k) acc[k] += kFresh ? fresh_friction(f, i + k) : settled_friction(f, i + k);
    add_tail(acc, i, m, [&f](std::size_t e) __attribute__((always_inline)) {
        return kFresh ? fresh_friction(f, e) : settled_friction(f, e);
    });
    *out = combine_lanes(acc);
}
DS_KERNEL void fresh_friction_half_kernel(FrictionStreams f, std::size_t m, double* out) {
    friction_half_body<true>(f, m, out);
}
DS_KERNEL void settled_friction_half_kernel(FrictionStreams f, std::size_t m, double* out) {
    friction_half_body<false>(f, m, out);
}
DS_DISPATCHED(fresh_friction_half, (FrictionStreams f, std::size_t m, double* out), (f, m, out))
DS_DISPATCHED(settled_friction_half, (FrictionStreams f, std::size_t m, double* out), (f, m, out))

// Where index j of a parity array lives: its half and the position in it.
const double* at(const ParityArray& x, std::size_t j) { return x.half(j & 1u) + (j >> 1); }

}  // namespace

std::size_t count_zeros(const ParityArray& x) {
    std::size_t n = 0;
    count_zeros(x.even(), x.size(), &n);  // the whole storage: the even half, then the odd
    return n;
}

SumWeights sum_weights(const std::vector<double>& seg_impedance, const std::vector<double>& node_viscous) {
    SumWeights k{ParityArray(seg_impedance), ParityArray(node_viscous), {}};
    const std::size_t n = seg_impedance.size();
    for (unsigned p = 0; p < 2; ++p) {
        const double* z = k.impedance.half(p);
        const std::size_t m = p ? n / 2 : (n + 1) / 2;
        for (std::size_t i = 0; i < m; ++i) {
            const double two_z = 2.0 * z[i];  // exact
            if (k.runs[p].empty() || k.runs[p].back().two_impedance != two_z)
                k.runs[p].push_back({i, i + 1, two_z});
            else
                k.runs[p].back().end = i + 1;
        }
    }
    return k;
}

double wave_energy_sum(const ParityArray& c, const SumWeights& k) {
    double half_sum[2] = {0.0, 0.0};
    for (unsigned p = 0; p < 2; ++p)
        for (const ImpedanceRun& r : k.runs[p]) {
            double squares_sum = 0.0;
            squares(c.half(p) + r.begin, r.end - r.begin, &squares_sum);
            half_sum[p] += squares_sum / r.two_impedance;
        }
    return half_sum[0] + half_sum[1];
}

double interior_friction_sum(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step) {
    const std::size_t n = c.size();  // segments; interior nodes 1..n − 1
    const unsigned fresh = static_cast<unsigned>(step & 1);  // active_at(j, step) for j of step's parity
    double sum[2] = {0.0, 0.0};
    for (unsigned p = 0; p < 2; ++p) {
        const std::size_t j0 = p ? 1 : 2;  // the first interior node of parity p
        if (n < j0 + 1) continue;
        const std::size_t m = (n - 1 - j0) / 2 + 1;
        const FrictionStreams f{at(c, j0 - 1), at(c, j0), at(w, j0 - 1), at(w, j0), at(w, j0 + 1),
                                at(k.impedance, j0 - 1), at(k.impedance, j0), at(k.viscous, j0)};
        (p == fresh ? fresh_friction_half : settled_friction_half)(f, m, &sum[p]);
    }
    return sum[0] + sum[1];
}

}  // namespace drillstring
