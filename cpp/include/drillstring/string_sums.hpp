// The outputs that sum over the string (Simulator::outputs), on the parity storage:
// each half (even indices, then odd) is a contiguous stream, summed in 16 independent lanes combined
// pairwise, so the loops vectorise and every instruction set gives the same bits (cpp/src/clones.hpp). The lanes
// fix the order of the additions: it is not node order (the results differ from a node-order sum in the
// last bits), but it is the same on every path and for every caller.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "drillstring/parity_array.hpp"

namespace drillstring {

// The constants the sums read, by parity like the lattice: ζ and 1/(2ζ) per segment, the viscous coefficient
// per node.
struct SumWeights {
    ParityArray impedance, viscous, inv_two_impedance;
};
SumWeights sum_weights(const std::vector<double>& seg_impedance, const std::vector<double>& node_viscous);

// The sums asked for, in one sweep when both are: `friction_sum` = Σ of the interior nodes' (1..N−1) side
// friction at their last update, each node as Simulator::interior_side_friction computes it, at step
// `step` ≥ 2 (every node updated once): the nodes active at that step from the waves they sent, the others
// from the waves their neighbours turned since (the even nodes' sum plus the odd nodes'); `energy_sum` =
// Σ_j c_j²/(2ζ_j) over the segments, each term as c²·(1/(2ζ)), in pairs of segments 2i, 2i + 1. Each sum is the
// same number whether or not the other is taken with it.
void string_sums(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step, bool friction,
                 bool energy, double& friction_sum, double& energy_sum);

// The interior nodes' side friction at their last update, the terms of friction_sum (the same numbers), for the
// nodes j_lo ≤ j ≤ j_hi (those that are interior) into `out` (sized as the nodes; the others left as they are).
void interior_side_frictions(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step,
                             std::size_t j_lo, std::size_t j_hi, ParityArray& out);

// The energy sum alone (the axial lattice's).
double wave_energy_sum(const ParityArray& c, const SumWeights& k);

// The number of values equal to 0 (the nodes at rest: an integer count, the same in any order).
std::size_t count_zeros(const ParityArray& x);

}  // namespace drillstring
