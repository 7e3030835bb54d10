#include "drillstring/string_sums.hpp"

#include <algorithm>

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

// The wave energy of segments 2i and 2i + 1, c²/(2ζ) as c²·(1/(2ζ)): the even and the odd half side by side.
struct EnergyStreams {
    const double *c_even, *c_odd, *inv_even, *inv_odd;
};
DS_KERNEL double pair_energy(const EnergyStreams& e, std::size_t i) {
    return e.c_even[i] * e.c_even[i] * e.inv_even[i] + e.c_odd[i] * e.c_odd[i] * e.inv_odd[i];
}

enum class Nodes { None, Fresh, Settled };

// m elements: node i's friction (kNodes) into one set of lanes, pair i's energy (kEnergy) into another. The
// energy lanes see the same operations whether or not the friction is summed alongside.
template <Nodes kNodes, bool kEnergy>
DS_KERNEL void sums_body(const FrictionStreams& f, const EnergyStreams& e, std::size_t m, double* friction,
                         double* energy) {
    auto node = [&f](std::size_t i) __attribute__((always_inline)) {
        return kNodes == Nodes::Fresh ? fresh_friction(f, i) : settled_friction(f, i);
    };
    auto pair = [&e](std::size_t i) __attribute__((always_inline)) { return pair_energy(e, i); };
    double acc_f[kLanes] = {}, acc_e[kLanes] = {};
    std::size_t i = 0;
    for (; i + kLanes <= m; i += kLanes)
        for (std::size_t k = 0; k < kLanes; ++k) {
            if (kNodes != Nodes::None) acc_f[k] += node(i + k);
            if (kEnergy) acc_e[k] += pair(i + k);
        }
    if (kNodes != Nodes::None) {
        add_tail(acc_f, i, m, node);
        *friction = combine_lanes(acc_f);
    }
    if (kEnergy) {
        add_tail(acc_e, i, m, pair);
        *energy = combine_lanes(acc_e);
    }
}

#define DS_SUMS_PARAMS (FrictionStreams f, EnergyStreams e, std::size_t m, double* friction, double* energy)
#define DS_SUMS_ARGS (f, e, m, friction, energy)
DS_KERNEL void fresh_sums_kernel DS_SUMS_PARAMS { sums_body<Nodes::Fresh, false> DS_SUMS_ARGS; }
DS_KERNEL void settled_sums_kernel DS_SUMS_PARAMS { sums_body<Nodes::Settled, false> DS_SUMS_ARGS; }
DS_KERNEL void fresh_energy_sums_kernel DS_SUMS_PARAMS { sums_body<Nodes::Fresh, true> DS_SUMS_ARGS; }
DS_KERNEL void settled_energy_sums_kernel DS_SUMS_PARAMS { sums_body<Nodes::Settled, true> DS_SUMS_ARGS; }
DS_KERNEL void energy_sums_kernel DS_SUMS_PARAMS { sums_body<Nodes::None, true> DS_SUMS_ARGS; }
DS_DISPATCHED(fresh_sums, DS_SUMS_PARAMS, DS_SUMS_ARGS)
DS_DISPATCHED(settled_sums, DS_SUMS_PARAMS, DS_SUMS_ARGS)
DS_DISPATCHED(fresh_energy_sums, DS_SUMS_PARAMS, DS_SUMS_ARGS)
DS_DISPATCHED(settled_energy_sums, DS_SUMS_PARAMS, DS_SUMS_ARGS)
DS_DISPATCHED(energy_sums, DS_SUMS_PARAMS, DS_SUMS_ARGS)
#undef DS_SUMS_PARAMS
#undef DS_SUMS_ARGS

// Each node's friction (kNodes) into out: the terms of the sums above, one by one.
template <Nodes kNodes>
DS_KERNEL void frictions_body(const FrictionStreams& f, std::size_t m, double* __restrict out) {
    for (std::size_t i = 0; i < m; ++i) out[i] = kNodes == Nodes::Fresh ? fresh_friction(f, i) : settled_friction(f, i);
}
#define DS_FRICTIONS_PARAMS (FrictionStreams f, std::size_t m, double* out)
#define DS_FRICTIONS_ARGS (f, m, out)
DS_KERNEL void fresh_frictions_kernel DS_FRICTIONS_PARAMS { frictions_body<Nodes::Fresh> DS_FRICTIONS_ARGS; }
DS_KERNEL void settled_frictions_kernel DS_FRICTIONS_PARAMS { frictions_body<Nodes::Settled> DS_FRICTIONS_ARGS; }
DS_DISPATCHED(fresh_frictions, DS_FRICTIONS_PARAMS, DS_FRICTIONS_ARGS)
DS_DISPATCHED(settled_frictions, DS_FRICTIONS_PARAMS, DS_FRICTIONS_ARGS)
#undef DS_FRICTIONS_PARAMS
#undef DS_FRICTIONS_ARGS

// Where index j of a parity array lives: its half and the position in it.
const double* at(const ParityArray& x, std::size_t j) { return x.half(j & 1u) + (j >> 1); }

}  // namespace

std::size_t count_zeros(const ParityArray& x) {
    std::size_t n = 0;
    count_zeros(x.even(), x.size(), &n);  // the whole storage: the even half, then the odd
    return n;
}

SumWeights sum_weights(const std::vector<double>& seg_impedance, const std::vector<double>& node_viscous) {
    std::vector<double> inv(seg_impedance.size());
    for (std::size_t j = 0; j < inv.size(); ++j) inv[j] = 1.0 / (2.0 * seg_impedance[j]);
    return {ParityArray(seg_impedance), ParityArray(node_viscous), ParityArray(inv)};
}

namespace {

FrictionStreams friction_streams(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::size_t j0) {
    return FrictionStreams{at(c, j0 - 1), at(c, j0), at(w, j0 - 1), at(w, j0), at(w, j0 + 1),
                           at(k.impedance, j0 - 1), at(k.impedance, j0), at(k.viscous, j0)};
}

}  // namespace

void interior_side_frictions(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step,
                             std::size_t j_lo, std::size_t j_hi, ParityArray& out) {
    const std::size_t n = c.size();  // segments; interior nodes 1..n − 1
    const std::size_t last = std::min(j_hi, n - 1);
    const unsigned fresh = static_cast<unsigned>(step & 1);
    for (unsigned p = 0; p < 2; ++p) {
        std::size_t j0 = std::max<std::size_t>(j_lo, p ? 1 : 2);
        if ((j0 & 1u) != p) ++j0;  // the first node of parity p
        if (n < 2 || j0 > last) continue;
        (fresh == p ? fresh_frictions : settled_frictions)(friction_streams(c, w, k, j0), (last - j0) / 2 + 1,
                                                           out.half(p) + (j0 >> 1));
    }
}

void string_sums(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step, bool friction,
                 bool energy, double& friction_sum, double& energy_sum) {
    const std::size_t n = c.size();  // segments; interior nodes 1..n − 1
    const unsigned fresh = static_cast<unsigned>(step & 1);  // active_at(j, step) for j of step's parity
    // The odd nodes j = 2i + 1 read slots 2i and 2i + 1: the pairs of segments the energy takes, in the same
    // sweep. An odd count of segments leaves the last (even) one, added at the end.
    const EnergyStreams e{c.even(), c.odd(), k.inv_two_impedance.even(), k.inv_two_impedance.odd()};
    const std::size_t pairs = n / 2;
    double sum[2] = {0.0, 0.0}, pair_sum = 0.0;
    auto streams = [&](std::size_t j0) { return friction_streams(c, w, k, j0); };
    if (friction && n >= 3)  // the even interior nodes 2, 4, ...
        (fresh == 0 ? fresh_sums : settled_sums)(streams(2), e, (n - 3) / 2 + 1, &sum[0], nullptr);
    if (friction && n >= 2) {  // the odd ones 1, 3, ..., n/2 of them
        if (energy)
            (fresh == 1 ? fresh_energy_sums : settled_energy_sums)(streams(1), e, pairs, &sum[1], &pair_sum);
        else
            (fresh == 1 ? fresh_sums : settled_sums)(streams(1), e, pairs, &sum[1], nullptr);
    } else if (energy) {
        energy_sums(FrictionStreams{}, e, pairs, nullptr, &pair_sum);
    }
    if (friction) friction_sum = sum[0] + sum[1];
    if (energy) {
        if (n & 1u) {
            const double last = c.even()[pairs];
            pair_sum += last * last * k.inv_two_impedance.even()[pairs];
        }
        energy_sum = pair_sum;
    }
}

double wave_energy_sum(const ParityArray& c, const SumWeights& k) {
    double unused = 0.0, energy = 0.0;
    string_sums(c, c, k, 0, false, true, unused, energy);
    return energy;
}

}  // namespace drillstring
