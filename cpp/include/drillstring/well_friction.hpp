// Side friction from the well (Parameters::well non-empty; docs/numerics.md, "Side friction from the well").
//
// Law. Per segment of either grid, at its midpoint: the soft-string normal force per metre
// N(T) = sqrt(T²κ² + 2T·w_b·κ_z + w_b²·sin²I) (well.hpp) of the trajectory there, with the segment's buoyed
// weight per metre w_b, its contact radius r, and the friction factors μ_s, μ_d of the hole interval it lies in
// (else side_friction.static/dynamic_coefficient). Each of its two half-cells gives its end node
//     torsionally  C_s = μ_s·N(T)·r·Δx/2,  C_d = μ_d·N(T)·r·Δx/2;   axially  μ_s·N(T)·Δx/2,  μ_d·N(T)·Δx/2,
// summed over the node's half-cells as every capacity of the grids (lump_to_nodes). The axial weight per
// segment is w_b·t_z·Δx (t_z the tangent's downward component), in place of cos(well.inclination).
//
// Tension T (> 0 pulling) per segment:
//   axial.enabled = 1: the live axial force of the axial grid, T = −P, P the compressive force in each axial
//     segment recovered from its lattice wave and the speed of the node that sent it (P = α − ζv, or β + ζv);
//     a torsional segment takes it interpolated linearly in depth between the axial segments' midpoints.
//     The capacities are refreshed after every step (and on reset / set_state) from the state just made, so
//     step n+1 uses the tension at the end of step n: a lag of one step. Consistent: an O(dt) error like the
//     Gauss–Seidel split of the coupled friction (the axial wave crosses one cell per step), while within a step
//     each node solve stays the exact set-valued law with fixed capacities, so the friction only dissipates.
//     And the capacities are a function of the state: getting and setting a state stays a pure copy,
//     serialisation needs nothing new, and a restored simulator continues bit for bit.
//   axial.enabled = 0: the static soft-string tension with the bit on bottom, rotating (no axial drag):
//     T(s) = −W + ∫_s^L w_b·t_z ds', W the weight on bit the outputs report (bit.weight_on_bit for bit.model 1,
//     else 0), by the midpoint rule per segment; recomputed only when that weight changes.
//
// Numerics: per segment the three invariants are stored premultiplied by m² (m = μ_s·r·Δx/2, or μ_s·Δx/2
// axially), so a half-cell's static capacity is one square root, S = sqrt((a·T + b)·T + c) = m·N(T), and its
// sliding part ρ·S with ρ = μ_d/μ_s: one square root per segment and refresh, in a branch-free loop.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "axial.hpp"
#include "coupled_friction.hpp"
#include "grid.hpp"
#include "parameters.hpp"

namespace drillstring {

// Per segment of one grid, at its midpoint (structure of arrays, one entry per segment).
struct SegmentContact {
    std::vector<double> a, b, c;     // m²·κ², m²·2·w_b·κ_z, m²·w_b²·sin²I
    std::vector<double> dynamic_ratio;  // μ_d/μ_s (0 where μ_s = 0)
    std::vector<double> weight;      // w_b·t_z·Δx: the axial component of the segment's buoyed weight, N
    std::size_t segments() const { return a.size(); }
};

// Throws ParameterError naming "well.intervals" where an interval's friction factors, with the case's
// defaults for an unset one, give μ_d > μ_s (validate(Parameters) calls it).
void validate_well_friction(const Parameters& p);

SegmentContact torsion_segment_contact(const Parameters& p, const Grid& g);
SegmentContact axial_segment_contact(const Parameters& p, const AxialGrid& g);

// Per segment the half-cell capacities at the segment tensions T: S = m·N(T) (static), D = ρ·S (sliding).
void half_cell_capacities(const SegmentContact& s, const double* tension, double* half_static, double* half_dynamic);

// The static soft-string tension per segment (header comment) with weight `weight_on_bit` on the bit.
void static_tension(const SegmentContact& s, double weight_on_bit, double* tension);

// The axial force as tension (−P) per axial segment at step n from the lattice waves c and the node speeds v.
// c and v by parity (parity_array.hpp), the tension in index order.
void axial_segment_tension(const AxialGrid& g, const ParityArray& c, const ParityArray& v, std::int64_t n,
                           unsigned shift, double* tension);

// The capacities of a grid's nodes from the half-cell capacities of its segments (node j: segment j−1's half,
// the part `above`, plus segment j's): what build_grid / build_axial_grid lump from a constant law.
void lump_half_cells(const std::vector<double>& half_static, const std::vector<double>& half_dynamic,
                     std::vector<double>& node_static, std::vector<double>& node_dynamic,
                     std::vector<double>& node_static_above, std::vector<double>& node_dynamic_above);

// The grids' friction (and the axial weights) from the well at the static tension without weight on bit
// (the string hanging, bit just touching: the axial grid's initial state); the builders call these.
void apply_well_friction(const Parameters& p, Grid& g);
void apply_well_friction(const Parameters& p, AxialGrid& g);

// What the simulator refreshes, built once: both grids' segment contacts, the torsional segments located
// on the axial ones, and working arrays (rewritten by every refresh, not state).
struct WellFriction {
    SegmentContact torsion, axial;                // axial empty when axial.enabled = 0
    // Each torsional segment midpoint between two axial segment midpoints: T = (1 − w)·T[lower] + w·T[upper].
    std::vector<std::size_t> torsion_lower, torsion_upper;
    std::vector<double> torsion_weight;
    std::vector<double> torsion_inv_contact_speed, axial_inv_contact_speed;  // 1/(r·ω_c) per node (0: no band)
    std::vector<double> torsion_tension, axial_tension, half_static, half_dynamic;
};

WellFriction build_well_friction(const Parameters& p, const Grid& g, const AxialGrid* a);

// Every capacity that depends on the tension, from the torsional segment tensions (axial off, or already
// interpolated) and, with axial dynamics, the axial ones: the grids' node capacities and their `above` parts,
// and with coupled friction the node laws (c_s, c_d, drop) and the joints. `coupling` may be nullptr.
void refresh_torsion_capacities(WellFriction& w, Grid& g, FrictionCoupling* coupling);
void refresh_axial_capacities(WellFriction& w, AxialGrid& a, FrictionCoupling* coupling);
// The torsional segment tensions interpolated from the axial ones (w.axial_tension).
void interpolate_torsion_tension(WellFriction& w);

}  // namespace drillstring
