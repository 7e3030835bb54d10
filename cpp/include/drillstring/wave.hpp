// Interior nodes: transport along the characteristics followed by the node solve with side friction.
//
// At Courant number 1 the wave update is an exact shift: node j receives α_in = a[j−1] from above and
// β_in = b[j] from below. It then solves (ζ_a + ζ_b + d_j)·ω + Q(ω) = α_in − β_in with the Coulomb
// inclusion (friction.hpp) and scatters a[j] ← β_in + 2ζ_b·ω, b[j−1] ← α_in − 2ζ_a·ω.
// The friction is the node's source term; the transport itself carries no physics but the shift.
//
// Storage (WaveStore): because transport is a shift, α is kept in a buffer whose window moves one slot
// towards the front each step and β in one whose window moves one slot towards the back. Node j then
// reads and writes the same two slots, A[j] and B[j] below, in place: one buffer each, no copy per step.
#pragma once
#include <cstddef>
#include <vector>

#include "grid.hpp"

namespace drillstring {

class WaveStore {
public:
    void assign(const std::vector<double>& down, const std::vector<double>& up);
    std::size_t segments() const { return n_; }
    double down(std::size_t j) const { return a_[ao_ + j]; }  // α in segment j
    double up(std::size_t j) const { return b_[bo_ + j]; }    // β in segment j
    std::vector<double> down_vector() const;
    std::vector<double> up_vector() const;

    // Windows for one step. A[j], j = 1..N: α_n[j−1] on entry (A[N] arrives at the bit), α_{n+1}[j] on
    // exit; A[0] receives α_{n+1}[0] from the top. B[j], j = 0..N−1: β_n[j] on entry (B[0] arrives at the
    // top), β_{n+1}[j−1] on exit; B[N] receives β_{n+1}[N−1] from the bit.
    double* step_window_down();
    double* step_window_up();
    void finish_step();  // moves the windows: the step's outputs become the state
    // Makes room for `steps` consecutive steps without moving the windows in between: the windows of
    // step k are then step_window_down() − k and step_window_up() + k.
    void reserve_steps(std::size_t steps);

private:
    std::vector<double> a_, b_;
    std::size_t n_ = 0, slack_ = 0, ao_ = 0, bo_ = 0;
};

// Updates all interior nodes 1..N−1 (section joints included) in place.
void update_interior(const Grid& g, double* A, double* B, double* speed, double omega_c);
// The same restricted to nodes [j0, j1) (1 ≤ j0, j1 ≤ N): node updates are independent within a step,
// so a step may be done in pieces, in any order of pieces.
void update_interior_range(const Grid& g, double* A, double* B, double* speed, double omega_c, std::size_t j0,
                           std::size_t j1);

}  // namespace drillstring
