// Interior nodes: transport along the characteristics followed by the node solve with side friction.
//
// At Courant number 1 the wave update is an exact shift: node j receives α_in = a[j−1] from above and
// β_in = b[j] from below. It then solves (ζ_a + ζ_b + d_j)·ω + Q(ω) = α_in − β_in with the Coulomb
// inclusion (friction.hpp) and scatters a[j] ← β_in + 2ζ_b·ω, b[j−1] ← α_in − 2ζ_a·ω.
// The friction is the node's source term; the transport itself carries no physics but the shift.
#pragma once
#include <cstddef>

#include "grid.hpp"

namespace drillstring {

struct WaveBuffers {
    const double* a_in;  // α per segment, time n
    const double* b_in;  // β per segment, time n
    double* a_out;       // α per segment, time n+1
    double* b_out;       // β per segment, time n+1
    double* speed;       // ω per node, n on entry, n+1 on exit
};

// Updates all interior nodes 1..N−1 (section joints included).
void update_interior(const Grid& g, const WaveBuffers& buf, double omega_c);

}  // namespace drillstring
