// Interior nodes on the diamond lattice of the characteristics.
//
// At Courant number 1 node j at step n+1 depends only on nodes j ± 1 at step n, so the nodes with j + n
// even and those with j + n odd form two independent solutions. The core computes one of them: at step n
// the nodes with j + n even are active (docs/numerics.md, "One sublattice"). Node j, active at step n+1,
// receives α_in from node j−1 and β_in from node j+1 (both active at step n), solves
// (ζ_a + ζ_b + d_j)·ω + Q(ω) = α_in − β_in with the Coulomb inclusion (friction.hpp) and sends
// α_out = β_in + 2ζ_b·ω down, β_out = α_in − 2ζ_a·ω up.
//
// Storage: at any step every segment carries exactly one wave, the one the active node at either end just sent
// into it: c[j] is α if node j was active at the last step, β if node j+1 was. Node j reads α_in = c[j−1] and
// β_in = c[j] and writes β_out into c[j−1] and α_out into c[j]: in place, and the nodes of one step touch
// disjoint pairs of slots. Both grids keep c and the node speeds by parity (parity_array.hpp), so the slots
// j−1 of one step's nodes are consecutive in one half and the slots j in the other.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "friction.hpp"
#include "grid.hpp"
#include "parity_array.hpp"

namespace drillstring {

// Whether node j is active at step n on a lattice whose nodes are shifted by `shift` (0 or 1).
inline bool active_at(std::size_t j, std::int64_t n, unsigned shift = 0) {
    return ((static_cast<std::uint64_t>(n) + j + shift) & 1u) == 0;
}

// α and β per segment at step n: the lattice wave where it is of that kind, 0 where the segment carries the
// other one (down[j] = c[j] iff node j is active at n, up[j] = c[j] iff node j+1 is).
void lattice_to_waves(const std::vector<double>& c, std::int64_t n, unsigned shift, std::vector<double>& down,
                      std::vector<double>& up);
// The inverse, a projection: per segment the wave of the kind the lattice carries there at step n (a full-grid
// state, both α and β given, keeps the one of its sublattice).
void waves_to_lattice(const std::vector<double>& down, const std::vector<double>& up, std::int64_t n, unsigned shift,
                      std::vector<double>& c);

// The constants of the friction law (friction.hpp) at a section's first interior node (all of them, when its
// friction is uniform) and at its joint with the section above, kept from one call of update_interior_range to
// the next: they take divisions, and a paired step (Simulator::step_pair) updates a section in many chunks. Each
// entry keeps the bits of the values it was computed from and is computed again when any differs (a well's
// capacities follow the tension), so it always equals computing it afresh.
class SectionLaws {
public:
    const CoulombConstants& at(std::size_t entry, double c_s, double c_d, double M, double omega_c) {
        // The bits, not the values: -0.0 and 0.0 may give different constants, and a NaN is never equal to itself.
        // Value by value from registers (a key array on the stack compared as one block stalls on store forwarding).
        if (entry < entries_.size()) {
            const Entry& e = entries_[entry];
            if (e.valid && (same_bits(e.key[0], c_s) & same_bits(e.key[1], c_d) & same_bits(e.key[2], M) &
                            same_bits(e.key[3], omega_c)))
                return e.law;
        }
        const double key[4] = {c_s, c_d, M, omega_c};
        return computed(entry, key);
    }

private:
    static bool same_bits(double x, double y) {
        std::uint64_t a, b;
        std::memcpy(&a, &x, sizeof a);
        std::memcpy(&b, &y, sizeof b);
        return a == b;
    }
    struct Entry {
        bool valid = false;
        double key[4] = {};  // c_s, c_d, M, ω_c
        CoulombConstants law{};
    };
    std::vector<Entry> entries_;
    const CoulombConstants& computed(std::size_t entry, const double (&key)[4]);  // and kept
};

// Updates the active interior nodes of step `n` (the step being made) among [j0, j1) (1 ≤ j0, j1 ≤ N) in place.
// Nodes of one step are independent, so a step may be done in pieces, in any order of pieces.
// `stick_band`: side_friction.model 1 (friction.hpp), else the ramp law. `laws`: the constants kept between
// calls (any SectionLaws, also a new one: the results are the same).
void update_interior_range(const Grid& g, ParityArray& c, ParityArray& speed, double omega_c, bool stick_band,
                           std::int64_t n, std::size_t j0, std::size_t j1, SectionLaws& laws);
inline void update_interior(const Grid& g, ParityArray& c, ParityArray& speed, double omega_c, bool stick_band,
                            std::int64_t n, SectionLaws& laws) {
    update_interior_range(g, c, speed, omega_c, stick_band, n, 1, g.segments, laws);
}

// The first node ≥ j that is active at step n.
inline std::size_t first_active(std::size_t j, std::int64_t n, unsigned shift = 0) {
    return active_at(j, n, shift) ? j : j + 1;
}

}  // namespace drillstring
