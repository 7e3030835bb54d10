// The simulator facade: the one interface every adapter (Python bindings, FMI glue, benchmarks) uses.
//   configure (Parameters) → construct (validates, builds the grid, initial state)
//   → set_inputs / step / advance_to → outputs; state copy, serialise and restore at any time.
// Deterministic: the same parameters, inputs and steps give bit-identical results.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "axial.hpp"
#include "bit_law.hpp"
#include "coupled_friction.hpp"
#include "grid.hpp"
#include "io_types.hpp"
#include "parameters.hpp"
#include "state.hpp"
#include "string_sums.hpp"
#include "boundary.hpp"
#include "wave.hpp"
#include "well_friction.hpp"

namespace drillstring {

// The outputs that sum over the string (O(N) each) and whether Simulator::outputs computes them; one
// left out reads 0. Every other output costs O(1), so a caller that records only some outputs (run.hpp)
// pays for the sums it records.
struct OutputSums {
    bool side_friction_torque = true;   // side_friction.torque
    bool string_stuck_fraction = true;  // string.stuck_fraction
    bool string_energy = true;          // string.energy
    bool axial_energy = true;           // axial.energy
};

struct Profile {
    std::vector<double> depth;   // m, per node
    std::vector<double> speed;   // rad/s
    std::vector<double> torque;  // N·m, torque just below each node (just above at the bit)
};

class Simulator {
public:
    explicit Simulator(Parameters p, double start_time = 0.0);
    Simulator(const Simulator& o);
    Simulator& operator=(const Simulator& o);
    Simulator(Simulator&&) noexcept = default;
    Simulator& operator=(Simulator&&) noexcept = default;

    const Parameters& parameters() const { return params_; }
    const Grid& grid() const { return grid_; }
    const AxialGrid& axial_grid() const { return agrid_; }  // empty (0 segments) when axial.enabled = 0
    bool axial() const { return params_.axial_enabled != 0; }
    // Side friction coupled between rotation and axial motion (coupled_friction.hpp).
    bool coupled_friction() const { return axial() && params_.side_friction_coupling != 0; }
    double dt() const { return grid_.dt; }
    // side_friction.model 1 with a band (ω_c > 0); with ω_c = 0 both models are the classical Coulomb law.
    bool stick_band() const {
        return params_.side_friction_model == static_cast<int>(SideFrictionModel::StickBand) &&
               params_.side_friction_transition_speed > 0.0;
    }

    void reset(double start_time);  // the initial state of initial.speed, inputs kept
    void set_inputs(const Inputs& in);  // validates (throws ParameterError)
    const Inputs& inputs() const { return state_.inputs; }
    double start_time() const { return state_.start_time; }

    // A step whose result is not finite (an overflow from extreme but finite inputs and parameters) throws
    // DivergenceError naming the first non-finite value; the state is then the diverged one, to be reset or
    // replaced by set_state before stepping on.
    void step();
    void step(std::int64_t n);
    // Steps while the next step ends at or before t (to a tolerance of 1e-9·dt): the state time is the
    // largest t0 + n·dt ≤ t. Returns the number of steps taken. A target whose steps would take more than
    // the work limit of limits.hpp is refused with LimitError before any step (the state unchanged).
    std::int64_t advance_to(double t);
    // The number of steps advance_to(t) takes (0 for a t at or before the state time), with its checks:
    // ParameterError for a non-finite t, LimitError past the limits of limits.hpp.
    std::int64_t steps_to(double t) const;
    // LimitError if `steps` steps on this grid would take more than the work limit of limits.hpp.
    void check_work(const std::string& what, double steps) const;
    bool work_within_limits(double steps) const;  // check_work's test alone (no message built: per doStep)
    double time() const { return state_.start_time + static_cast<double>(state_.step) * grid_.dt; }
    std::int64_t step_count() const { return state_.step; }

    Outputs outputs(const OutputSums& sums = {}) const;
    Profile profile() const;

    State state() const;             // a full copy
    // Checks every field first (sizes against the grid, the step count and times, the bit history against
    // the steps, finite values, the inputs) and throws StateError naming the first field that is wrong,
    // leaving the state as it was.
    void set_state(const State& s);
    // The state of `other`, a copy of this simulator (the same parameters, grid and well), taken as it is:
    // set_state(other.state()) without the checks and the wave conversions, for a state that is already a
    // simulator's (the FMU's look-ahead step, once per communication step). StateError if the grids differ.
    void copy_state_from(const Simulator& other);
    std::vector<std::uint8_t> serialize_state() const;
    void deserialize_state(const std::uint8_t* data, std::size_t size);
    std::uint64_t grid_key() const;

private:
    Parameters params_;
    Grid grid_;
    std::unique_ptr<BitLaw> bit_law_;
    State state_;      // everything but the torsional waves and speeds, which live in waves_ and speed_
    ParityArray waves_;   // the lattice wave per segment (wave.hpp), updated in place, by parity
    ParityArray speed_;   // ω per node, by parity
    // The friction law's constants per section for the interior update, computed again whenever the capacities
    // they come from change (wave.hpp): not part of the state, and a copy may start without them.
    SectionLaws laws_;
    AxialGrid agrid_;     // axial.enabled = 1: the axial characteristic grid (same dt)
    ParityArray awaves_;     // axial lattice waves, by parity
    ParityArray aspeed_;     // axial v per node, by parity (state_.axial.speed is empty)
    ParityArray areaction_;  // axial side-friction reaction per node, by parity (state_.axial.reaction is empty)
    // Σ areaction_ over each parity. A step changes only the nodes of one parity (the active ones, ends
    // included), so the other half's sum is the one taken when it was last active.
    std::array<double, 2> areaction_sum_{0.0, 0.0};
    void resum_axial_reactions();
    // The axial lattice is shifted so that its bit node is active at the same steps as the torsional one
    // (the bit-rock law couples them there): axial node j is active at step n iff j + n + shift is even.
    unsigned axial_shift_ = 0;
    double buoyed_weight_ = 0.0;  // axial component of the string's buoyed weight, N
    // Coupled friction: the grids located on each other, and per-step scratch (rewritten before each read
    // within a step, so not part of the state).
    FrictionCoupling coupling_;
    // The other component per node, by parity: its contact speed (0 at rest) and, where at rest, the share of
    // its static capacity its reaction takes.
    ParityArray cross_speed_on_axial_, cross_share_on_axial_, cross_speed_on_torsion_, cross_share_on_torsion_;
    ParityArray torsion_contact_;                    // r·ω per torsional node
    ParityArray torsion_reaction_;                   // side friction per torsional node (torsion_as_cross)
    CoupledScratch torsion_scratch_, axial_scratch_;  // working arrays of the batch solves
    void step_axial(std::int64_t n);  // the axial half of step n: waves, top, bit (before the torsional nodes)
    // What node j sent into the segment below (α) and above (β) at its last update, recovered from the
    // lattice waves and the speeds of its neighbours.
    double sent_down(std::size_t j) const;
    double sent_up(std::size_t j) const;
    double interior_side_friction(std::size_t j) const;  // Q of interior node j (1..N−1) at its last update
    // The same for a node that was (`fresh`) or was not active at the last step, updated at least once.
    double sent_down(std::size_t j, bool fresh) const;
    double sent_up(std::size_t j, bool fresh) const;
    double interior_side_friction(std::size_t j, bool fresh) const;
    // outputs(): adds the interior nodes' side friction and the segments' c²/(2ζ) to the totals (only those
    // asked for), summed by parity in vector lanes (cpp/src/string_sums.hpp).
    void add_string_sums(bool side_friction, bool wave_energy, double& friction, double& energy) const;
    // The rotation at the axial nodes active at step n from the torsional state at the start of the step; the
    // axial motion at the torsional nodes active at step n from the axial state just stepped.
    void torsion_as_cross(std::int64_t n);
    void axial_as_cross(std::int64_t n);
    CrossMotion axial_cross_at(std::size_t j) const;  // the axial motion at torsional node j, from the state
    double torsion_share(std::size_t j) const;       // the capacity share of torsional node j's reaction
    double axial_share(const DepthSample& at) const;  // that of the axial reactions at a torsional node
    // Pieces of a torsional step, shared by step() and step_pair().
    // `cross`: the axial motion at the node (coupled friction); nullptr takes that of the step.
    EndNodeResult solve_top_node(double beta_in, const CrossMotion* cross = nullptr) const;
    EndNodeResult solve_bit_node(double alpha_in, const CrossMotion* cross = nullptr) const;
    void commit_top(const EndNodeResult& top);
    void commit_bit(const EndNodeResult& bit);
    // The end nodes of step n that are active: each reads and writes only its own lattice slot.
    void step_ends(bool top, bool bit);
    std::int64_t bit_update_index(std::int64_t n) const;  // the count of bit updates up to step n
    void record_history();  // the regenerative bit's sample after a bit update
    // Two steps in one sweep over the string (torsional only, inputs held): bit-identical to two step()
    // calls, with half the memory traffic once the arrays outgrow the L2 cache (two chunks stay in it).
    void step_pair();
    // A well (Parameters::well): side friction from the soft-string normal force at the tension
    // (well_friction.hpp). The capacities in grid_, agrid_ and coupling_ are a function of the state: with axial
    // dynamics refreshed from the live axial force after every step, reset and set_state (the next step uses
    // them: a one-step lag); without, from the static tension of the weight on bit, whenever it changes.
    bool has_well() const { return !params_.well.empty(); }
    WellFriction well_;
    double well_weight_on_bit_ = 0.0;  // the weight on bit of the static tension in the capacities (axial off)
    double static_weight_on_bit() const;  // the bit's weight in the static picture (as outputs() reports it)
    void refresh_well_friction();
    // ζ, 2ζ and the viscous coefficients by parity, for the sums of outputs() (string_sums.hpp).
    SumWeights sum_weights_, axial_sum_weights_;
    void check_state(const State& s) const;  // set_state's checks (state_checks.cpp)
    void check_finite_ends() const;          // DivergenceError if a step left an end or axial total non-finite
    void report_divergence() const;          // that error, naming the first such value (there is one)
};

}  // namespace drillstring
