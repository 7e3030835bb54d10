// Side friction coupled between rotation and axial motion (axial.enabled = 1, side_friction.coupling = 1).
//
// Physics (seed 000: "the friction force opposes the resultant contact velocity"). Where the pipe touches
// the borehole wall its surface slides with u = (r·ω, v), r = OD/2 the contact radius, ω the rotation and v
// the axial (downward) speed. The friction force per metre opposes u:
//   F = −f(|u|)·u/|u|     while sliding (u ≠ 0),
//   |F| ≤ F_s             while stuck (u = 0): the friction disc,
// f(s) = F_d + (F_s − F_d)·max(0, 1 − s/(r·ω_c)) the core's static → dynamic law (friction.hpp) with the
// transition speed ω_c taken at the contact radius. The circumferential part times r is the side-friction
// torque, the axial part the drag. So rotating at Ω cuts the drag of a string run in at v to F_d·v/|u|,
// and running in cuts the torque to F_d·r·r|Ω|/|u|.
//
// Numerics (docs/numerics.md, "Coupled side friction"). The torsional and axial grids have nodes of their
// own (their wave speeds differ), so each grid solves its own component at its own nodes with the other
// component's sliding speed w interpolated linearly in depth from the other grid: Gauss–Seidel in time,
// the axial step first (with the torsional speeds at the start of the step), then the torsional one (with
// the new axial speeds). Each node stays implicit in its own speed x:
//   w ≠ 0:  M·x + f(s)·k·x/s = R,  s = sqrt(k²x² + w²)   smooth and monotone in x (no sticking while the
//           other component slides), k = r for rotation (x = ω, forces as torques), k = 1 axially;
//   w = 0:  the set-valued law of friction.hpp with both capacities scaled by sqrt(1 − q²), q = Q/C_s the
//           share of its static capacity the other component's reaction takes: stuck in both directions
//           while the two reactions lie inside the friction disc.
// A section joint's node keeps its two half-cells as separate parts (own capacity and radius). Each
// component's friction does non-negative work on its own speed, so the split dissipates as the law it
// approximates does; at constant speeds it is the exact law at every node.
//
// Batch solve (the ramp, model 0; cpp/src/coupled_friction.cpp, docs/numerics.md "The batch solve"). Every active
// interior node of a step at once, on the parity storage, in runs whose other component moves or rests. Resting:
// the disc-scaled law in closed form. Moving: one branch-free Halley step on the balance from the speed predicted
// with the friction of the node's last update (one square root, one division), further vectorised passes where many
// nodes of a run are not yet at round-off. A node left unconverged, a section joint whose other component moves,
// and every node under the stick band take the scalar solve (solve_coupled_node, solve_smooth_parts) from where
// the batch got to.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "axial.hpp"
#include "friction.hpp"
#include "grid.hpp"
#include "parameters.hpp"
#include "parity_array.hpp"

namespace drillstring {

// Where a node of one grid lies on the other: value = (1 − weight)·x[lower] + weight·x[lower + 1].
struct DepthSample {
    std::size_t lower;
    double weight;
};

// x: a pointer or a ParityArray (index order either way).
template <class Values>
inline double sample_at(const DepthSample& s, const Values& x) {
    return s.weight == 0.0 ? x[s.lower] : (1.0 - s.weight) * x[s.lower] + s.weight * x[s.lower + 1];
}

// Each depth of `at` (increasing) located between the depths `on` (increasing); clamped to the ends of `on`.
std::vector<DepthSample> locate_depths(const std::vector<double>& at, const std::vector<double>& on);

// The node law of one grid for the batch solve, per node: M (impedances + viscous), capacities, the contact
// radius k (1 axially), the transition speed in the node's own units (rad/s, or m/s axially) and the slope
// of the static → dynamic fall per unit contact speed, (C_s − C_d)/(k·ω_c) (0 without a band). `lattice`
// holds the batch's constants on the parity storage, made from these by split_coupled_law; a well refreshes
// its capacities (C_s, C_d, drop) there only (refresh_torsion/axial_capacities), so the solves read the lattice.
struct CoupledLattice {
    // M, 1/M, C_s, C_d, k, the transition speed, (k·ω_c)², drop; 2ζ of the segments above and below; the joint
    // at the node (index + 1 in the grid's joints, 0 for none).
    ParityArray M, inv_M, c_s, c_d, k, transition, contact_transition_sq, drop, two_z_above, two_z_below, joint;
};

struct CoupledNodeLaw {
    std::vector<double> M, c_s, c_d, k, transition, drop;
    bool stick_band = false;  // side_friction.model 1: every node takes the scalar band solve
    CoupledLattice lattice;
};

// A section joint: its node's two half-cells (above, below) with their own capacities and contact radii,
// so that the split into torque and drag is exact there too. `cross_radius` converts the other grid's
// interpolated contact speed into the angular speed (axial joints: the torsional joint's mean radius).
struct JointContact {
    bool stick_band = false;  // side_friction.model 1
    std::size_t node;
    double c_s[2], c_d[2], radius[2];
    double omega_c;       // side_friction.transition_speed, rad/s
    double cross_radius;  // axial joints: mean radius of the torsional node at the same depth
};

// The other grid's value at each node of a grid, on the parity storage of both: node i of half p of the
// target takes (1 − weight)·x[lower] + weight·x[upper], lower and upper slots of the source's storage
// (upper = lower where the node lies on a source node), as sample_at does.
struct ParitySamples {
    std::vector<std::size_t> lower, upper;  // in the target's storage order
    ParityArray weight;
};

struct FrictionCoupling {
    std::vector<double> torsion_radius, axial_radius;  // contact radius r per node of each grid, m
    ParityArray torsion_radius_by_parity;
    std::vector<DepthSample> axial_at_torsion;         // each torsional node located on the axial grid
    std::vector<DepthSample> torsion_at_axial;         // each axial node located on the torsional grid
    ParitySamples axial_on_torsion, torsion_on_axial;  // the same on the parity storage
    CoupledNodeLaw torsion_law, axial_law;
    std::vector<JointContact> torsion_joints, axial_joints;
};

// The batch constants of `law` (its lattice) from its per-node vectors; `seg_impedance` ζ per segment of its
// grid, `joints` its section joints.
void split_coupled_law(CoupledNodeLaw& law, const std::vector<double>& seg_impedance,
                       const std::vector<JointContact>& joints);

// The other component's contact speed |u| at the nodes of half p from k0 on (m of them) into out (0 below
// kContactRestSpeed); `source` the other grid's contact speeds in its storage order.
void sample_contact_speeds(const ParitySamples& s, unsigned p, std::size_t k0, std::size_t m, const double* source,
                           double* out);

// The share of their static capacity the other grid's reactions take at the nodes k0 .. k0 + m − 1 of half p
// (share[0 .. m), nodes whose contact speed is 0: it is read only there): each of the other grid's nodes as
// capacity_share(reaction, c_s), interpolated as sample_at; `reaction` and `c_s` in the other grid's storage order.
void sample_capacity_shares(const ParitySamples& s, unsigned p, std::size_t k0, std::size_t m, const double* reaction,
                            const double* c_s, double* share);

// The end of the run from i on (i < m) of values w that are (rest) or are not +0.0, a contact at rest.
std::size_t rest_run_end(const double* w, std::size_t i, std::size_t m, bool rest);

// f(i, e) for each run [i, e) of contact speeds at rest (+0.0) among w[0 .. m), in order.
template <class F>
void for_each_rest_run(const double* w, std::size_t m, F&& f) {
    for (std::size_t i = 0; i < m;) {
        const bool rest = w[i] == 0.0 && !std::signbit(w[i]);
        const std::size_t e = rest_run_end(w, i, m, rest);
        if (rest) f(i, e);
        i = e;
    }
}

// One part of a node's contact for the smooth branch: capacities, transition speed in the node's units,
// contact radius k (1 axially) and the other component's contact speed w ≠ 0 there.
struct ContactPart {
    double c_s, c_d, omega_c, k, w;
};

// The smooth branch for a node whose contact is a sum of parts: x with M·x + Σ_h f_h(s_h)·k_h·x/s_h = R,
// s_h = sqrt(k_h²x² + w_h²), by the safeguarded Newton solve warm-started from x_prev.
double solve_smooth_parts(double M, double R, const ContactPart* parts, std::size_t count, double x_prev);

// A section joint whose other component moves, with its two half-cells (the batch takes one mean radius):
// x from the start x_start (the batch's estimate); R its node balance. `axial`: a joint of the axial grid (the
// other component's speed per part is the angular speed times the part's radius).
double solve_joint(const CoupledNodeLaw& law, const JointContact& jc, bool axial, double R, const CrossMotion& cross,
                   double x_start);

// Working arrays of the batch solve (one per grid, sized to half its nodes; rewritten every step, not state).
struct CoupledScratch {
    std::vector<double> y, flag;  // the batch's |x| per node of the step, and 1 where the scalar solve finishes
    std::vector<double> root;     // the contact speed at the start of the batch's step
    void resize(std::size_t nodes) {
        for (auto* v : {&y, &flag, &root}) v->assign(nodes / 2 + 1, 0.0);
    }
};

// One grid's interior nodes active at step n (lattice shift `shift`) with the coupled law, in place on its
// lattice waves c: node j balances R = c[j−1] − c[j] (+ weight[j], axially), and sends c[j−1] − 2ζ_{j−1}·x up and
// c[j] + 2ζ_j·x down; x into speed, the reaction R − M·x into reaction (when not nullptr). The other component
// per node: its contact speed (0 at rest) and, where at rest, its capacity share (coupled_friction.hpp).
struct CoupledGrid {
    const CoupledNodeLaw* law;
    const std::vector<JointContact>* joints;
    bool axial;
    std::size_t segments;
    const ParityArray* weight;  // nullptr: none (torsion)
    const ParityArray* cross_speed;
    const ParityArray* cross_share;
    CoupledScratch* scratch;
};
void update_coupled_nodes(const CoupledGrid& g, ParityArray& c, ParityArray& speed, ParityArray* reaction,
                          std::int64_t n, unsigned shift);

FrictionCoupling build_friction_coupling(const Parameters& p, const Grid& g, const AxialGrid& a);

// The other component at a node: its contact sliding speed w [m/s] and the share q ∈ [−1, 1] of its static
// capacity its reaction takes (used only while w = 0).
struct CrossMotion {
    double speed = 0.0;
    double share = 0.0;
};

// Contact speeds below this count as rest [m/s]. Without a transition band (ω_c = 0) the law drops from
// static to dynamic friction at any speed above zero, so the round-off creep of a string held by friction
// (about 1e-13 m/s) would otherwise take the static friction of the other component; 1 nm/s is far below
// any drilling motion (rates of penetration are ~1e-3 m/s) and far above that creep.
inline constexpr double kContactRestSpeed = 1e-9;

inline CrossMotion cross_motion(double speed, double share) {
    return {std::abs(speed) < kContactRestSpeed ? 0.0 : speed, share};
}

// The node problem M·x + Q = R of one component (capacities c_s, c_d in its own units: N·m or N), k its
// contact radius (1 axially), omega_c the transition speed in its own speed units (rad/s, or m/s axially),
// x_prev its previous speed; `band`: the stick band (side_friction.model 1) on the contact speed, else the ramp.
// Returns x and the reaction Q.
NodeSolution solve_coupled_node(double M, double R, double c_s, double c_d, double omega_c, double k,
                                const CrossMotion& cross, double x_prev, bool band = false);

// The sliding reaction of a component moving at x (a prescribed speed): f(s)·k·x/s, or the scaled dynamic
// friction when the other component is at rest.
double coupled_sliding_reaction(double x, double c_s, double c_d, double omega_c, double k, const CrossMotion& cross,
                                bool band = false);

// The smooth branch (w ≠ 0) alone, for y ≥ 0: f(s)·k·y/s and its slope in y, s = sqrt(k²y² + w²). A node
// that also carries other laws (the bit) adds it to their sliding torque.
double coupled_smooth_reaction(double y, double c_s, double c_d, double omega_c, double k, double w, double& slope);

// sqrt(1 − q²): the part of the static capacity the other component's reaction leaves.
inline double disc_remainder(double share) { return std::sqrt(std::max(0.0, 1.0 - share * share)); }

// Share q = Q/c_s of a reaction, clamped to [−1, 1] (0 without static capacity).
inline double capacity_share(double reaction, double c_s) {
    return c_s > 0.0 ? std::clamp(reaction / c_s, -1.0, 1.0) : 0.0;
}

}  // namespace drillstring
