// The characteristic grid: Courant number 1 in every section, so Δx_i = c_i·dt and the wave update is
// an exact shift along the characteristics. Built once from the parameters; constant afterwards, but for the
// side-friction capacities of a well, which follow the tension (well_friction.hpp).
// See docs/numerics.md ("Grid") for the construction.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "parameters.hpp"
#include "parity_array.hpp"

namespace drillstring {

// Upper bound on nodes, so a tiny solver.cell_length gives an error, not an exhausted machine.
inline constexpr std::size_t kMaxNodes = 20'000'000;

struct SectionSpan {
    std::size_t first_segment;  // segments [first, first + cells)
    std::size_t cells;
    double impedance;           // ζ, N·m·s/rad (exact)
    double cell_length;         // m
    double grid_travel_time;    // cells·dt, s
    double exact_travel_time;   // L/c, s
    bool uniform_friction = false;  // C_s, C_d equal at all interior nodes of the section
};

struct Grid {
    double dt = 0.0;             // s
    std::size_t segments = 0;    // N; nodes are 0..N
    std::vector<SectionSpan> sections;
    // Per segment j (0..N-1): impedance and length.
    std::vector<double> seg_impedance, seg_length;
    // Per node j (0..N): depth, static capacity C_s, sliding torque C_d, viscous coefficient d.
    std::vector<double> node_depth, node_static, node_dynamic, node_viscous;
    // The part of C_s, C_d that comes from the half-cell above the node (segment j−1); the rest is from below.
    // With coupled friction a well's refresh leaves them at their construction values: only the joints read them,
    // and the refresh updates the joints' halves itself (well_friction.cpp).
    std::vector<double> node_static_above, node_dynamic_above;
    // node_static and node_dynamic in the parity storage of the interior kernels (wave.hpp), kept equal to them
    // by split_node_friction (not refreshed with coupled friction, whose batch keeps its own: coupled_friction.hpp).
    ParityArray lattice_static, lattice_dynamic;

    std::size_t nodes() const { return segments + 1; }
    // Time between two updates of a node: on the diamond lattice each node is active every second step.
    double update_interval() const { return 2.0 * dt; }
    double length() const { return node_depth.back(); }
    double total_static_capacity() const;  // Σ C_s: break-away torque of the whole string's side friction
};

// Throws ParameterError if the parameters are invalid or the grid would be too large.
Grid build_grid(const Parameters& p);

// Sets each section's uniform_friction from the node capacities (again whenever they change: a well's
// capacities follow the tension, well_friction.hpp).
void mark_uniform_friction(Grid& g);
// lattice_static/lattice_dynamic from node_static/node_dynamic (again whenever those change).
void split_node_friction(Grid& g);

// Per-segment totals lumped onto the nodes, half of each segment to either end: node j gets
// ½q_{j−1} + ½q_j. `above`, if given, receives each node's part from the segment above it (½q_{j−1}).
// Both characteristic grids (torsional and axial) lump their friction, weight and damping with it.
std::vector<double> lump_to_nodes(const std::vector<double>& per_segment, std::vector<double>* above = nullptr);

}  // namespace drillstring
