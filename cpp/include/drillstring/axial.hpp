// Axial dynamics (axial.enabled = 1): a second characteristic grid along the same sections, advanced with
// the common time step dt of the torsional grid, and the bit-rock laws that couple the two
// (docs/numerics.md, "Axial dynamics" and "The regenerative bit").
//
// Variables: P the compressive force carried by the pipe (positive when the part above pushes the part below
// down; tension is negative), v the downward velocity. Per section
//     dP/dt + E A dv/dx = 0,   ρ A dv/dt + dP/dx = w − k_a ρ A v − F_a(v, x),
// w = (ρ − ρ_mud)·g·A the buoyed weight per metre, k_a the axial viscous damping (damping.axial_viscous),
// F_a the axial side friction. Invariants α = P + ζ_a v (down), β = P − ζ_a v (up), ζ_a = A·sqrt(E·ρ).
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "grid.hpp"
#include "io_types.hpp"
#include "parameters.hpp"
#include "parity_array.hpp"

namespace drillstring {

struct CrossMotion;  // coupled_friction.hpp
struct CoupledNodeLaw;
struct CoupledScratch;
struct JointContact;

// Coupled side friction on the axial grid (side_friction.coupling = 1): the rotation at each axial node (its
// contact speed, 0 at rest, and there the share of its static capacity its reaction takes), the contact radius
// per node and the transition speed ω_c [rad/s], the interior nodes' law and working arrays for the batch
// solve. nullptr: each axial node's own Coulomb law.
struct AxialContact {
    const ParityArray* cross_speed;
    const ParityArray* cross_share;
    const double* radius;
    double omega_c;
    const CoupledNodeLaw* law;
    const std::vector<JointContact>* joints;
    CoupledScratch* scratch;
};

struct AxialSectionSpan {
    std::size_t first_segment;
    std::size_t cells;            // n_a = max(1, round(T_a/dt))
    double impedance;             // ζ_a = A·sqrt(E·ρ), N·s/m (exact)
    double cell_length;           // m
    double grid_travel_time;      // n_a·dt
    double exact_travel_time;     // L/c_a
};

struct AxialGrid {
    std::size_t segments = 0;  // nodes 0..segments
    std::vector<AxialSectionSpan> sections;
    std::vector<double> seg_impedance, seg_length;
    // Per node: depth, lumped buoyed weight W_j (half of each adjacent segment), axial side-friction static
    // capacity and sliding force [N], viscous coefficient d_j = k_a·dt·(ζ_{j−1} + ζ_j)/2.
    std::vector<double> node_depth, node_weight, node_static, node_dynamic, node_viscous;
    std::vector<double> node_static_above, node_dynamic_above;  // the parts from the half-cell above the node (grid.hpp)
    double total_weight = 0.0;  // Σ W_j = buoyed weight of the string, N
    // The interior kernel's per-node constants in the parity storage (parity_array.hpp): W_j, C_s, C_d,
    // M_j = ζ_{j−1} + ζ_j + d_j, 1/M_j, 2ζ_{j−1} and 2ζ_j (0 where an end has no segment); and ζ per segment.
    // Kept equal to the vectors above by split_axial_nodes (C_s, C_d by split_axial_friction, whenever a
    // well's capacities change; not with coupled friction, whose batch keeps its own).
    ParityArray lattice_weight, lattice_static, lattice_dynamic, lattice_mass, lattice_inv_mass, lattice_two_z_above,
        lattice_two_z_below, lattice_seg_impedance;
    bool free_interior_node = false;  // some interior node has no side friction (C_s ≤ 0): v = R/M there

    std::size_t nodes() const { return segments + 1; }
};

void split_axial_nodes(AxialGrid& g);
void split_axial_friction(AxialGrid& g);

// Built for the time step dt of the torsional grid. Throws ParameterError if too large.
AxialGrid build_axial_grid(const Parameters& p, double dt);

// The axial part of the simulator state.
struct AxialState {
    std::vector<double> down, up;  // α, β per segment, one of them 0 (the simulator keeps the lattice waves)
    std::vector<double> speed;     // v per node, m/s (downward positive), at each node's last update
    std::vector<double> reaction;  // side-friction reaction per node at its last update, N, upward
    // (the simulator keeps speed and reaction by parity, like the lattice waves: these are empty there)
    double bit_position = 0.0;     // X_b, m, downward from the start position (the bottom of the hole at t0)
    double top_position = 0.0;     // m, block displacement, downward
    double hook_load = 0.0;        // N, tension the hook carries
    double bit_weight = 0.0;       // N, force of the rock on the bit (W_b)
    double depth_of_cut = 0.0;     // m, d
    double cutting_delay = 0.0;    // s, t_N
    double contact_force = 0.0;    // N, W_f (regenerative bit)
    double bit_torque_capacity = 0.0;  // N·m, regenerative bit torque T_b for ω > 0
    double side_friction = 0.0;    // N, total axial side friction on the string, upward (against running in)
    // Bit history for the regenerative law: one sample (φ_b, X_b) per step, oldest first, pruned to what a
    // blade passage needs and capped at bit.history_duration (docs/numerics.md).
    std::deque<double> history_angle, history_position;
    std::int64_t history_first_step = 0;  // step index of the oldest sample

    bool operator==(const AxialState& o) const;
};

// Initial axial state: at rest (v = 0), hanging in static equilibrium from the hook with the bit just touching
// the bottom (bit force 0): segment force P_j = Σ_{i≤j} W_i − H, H = total buoyed weight.
AxialState initial_axial_state(const AxialGrid& g);

// The active interior nodes of step n (lattice shift `shift`) in place on the lattice waves c (wave.hpp); the
// side-friction reaction of each updated node [N, upward] into reaction[j]. All three by parity.
void update_axial_interior(const AxialGrid& g, ParityArray& c, ParityArray& speed, ParityArray& reaction,
                           std::int64_t n, unsigned shift, const AxialContact* contact = nullptr);

// Σ of the values of one parity (half p of x): a few independent partial sums, so not the serial order.
double sum_half(const ParityArray& x, unsigned p);

struct AxialEndResult {
    double v;          // new node velocity
    double outgoing;   // α into segment 0 (top) / β into segment N−1 (bit)
    double force;      // hook load (top) / bit force W_b (bit)
    double contact = 0.0;  // W_f (bit)
    double side_friction = 0.0;  // side-friction reaction of the node's half-cell, N, upward
};

AxialEndResult solve_axial_top(const Parameters& p, const AxialGrid& g, const Inputs& in, double beta_in,
                               double v_prev, const AxialContact* contact = nullptr);

// The regenerative law's data for one step: delayed position and delay for the bit angle at the step's end.
struct DelayedPosition {
    double position;  // X_b(t − t_N)
    double delay;     // t_N
};
// φ_end: the bit angle at the end of the step (predicted); blade angle 2π/N.
DelayedPosition delayed_position(const AxialState& s, double phi_end, double blade_angle, double dt,
                                 std::int64_t step_end);

struct AxialBitResult {
    AxialEndResult end;
    double depth_of_cut = 0.0;
    double torque_capacity = 0.0;  // regenerative bit torque (set-valued at ω = 0 within ±capacity)
};

// The bit node for bit.model 0 (off bottom), 1 (rigid bottom, no drilling) and 2 (regenerative).
// With coupled friction and a rotating bit the half-cell's friction f(s)·v/s is taken with the magnitude
// f(s)/s of the step's start (s from the previous v and the rotation), implicit in v: a drag linear in v,
// so the bit node stays the piecewise-linear problem the bit-rock law needs.
AxialBitResult solve_axial_bit(const Parameters& p, const AxialGrid& g, double alpha_in, double v_prev,
                               double x_prev, const DelayedPosition& delayed, double dt,
                               const AxialContact* contact = nullptr);

// Appends the sample of the step just finished and prunes the history.
void record_bit_history(AxialState& s, double phi, double x, double blade_angle, double dt,
                        double history_duration, std::int64_t step);

}  // namespace drillstring
