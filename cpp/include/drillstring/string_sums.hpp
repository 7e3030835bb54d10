// The outputs that sum over the string (Simulator::outputs), on the parity storage:
// each half (even indices, then odd) is a contiguous stream, summed in 16 independent lanes combined
// pairwise, so the loops vectorise and every instruction set gives the same bits (clones.hpp). The lanes
// fix the order of the additions: it is not node order (the results differ from a node-order sum in the
// last bits), but it is the same on every path and for every caller.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "drillstring/parity_array.hpp"

namespace drillstring {

// A stretch [begin, end) of one half of the segments with one impedance (a section's cells, in the order of
// the half).
struct ImpedanceRun {
    std::size_t begin, end;
    double two_impedance;  // 2ζ
};

// The constants the sums read, by parity like the lattice: ζ per segment, the viscous coefficient per node,
// and each half's runs of one impedance.
struct SumWeights {
    ParityArray impedance, viscous;
    std::vector<ImpedanceRun> runs[2];
};
SumWeights sum_weights(const std::vector<double>& seg_impedance, const std::vector<double>& node_viscous);

// Σ_j c_j²/(2ζ_j) over the segments, as Σ over each half's runs of (Σ c²)/(2ζ): one division per run (a
// section), not per segment. The even half's sum plus the odd half's.
double wave_energy_sum(const ParityArray& c, const SumWeights& k);

// Σ of the interior nodes' (1..N−1) side friction at their last update, each node as
// Simulator::interior_side_friction computes it, at step `step` ≥ 2 (every node updated once): the nodes
// active at that step from the waves they sent, the others from the waves their neighbours turned since.
// The even nodes' sum plus the odd nodes'.
double interior_friction_sum(const ParityArray& c, const ParityArray& w, const SumWeights& k, std::int64_t step);

// The number of values equal to 0 (the nodes at rest: an integer count, the same in any order).
std::size_t count_zeros(const ParityArray& x);

}  // namespace drillstring
