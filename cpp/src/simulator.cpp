#include "drillstring/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "drillstring/boundary.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/friction.hpp"
#include "drillstring/limits.hpp"
#include "drillstring/wave.hpp"

namespace drillstring {

Simulator::Simulator(Parameters p, double start_time)
    : params_(std::move(p)), grid_(build_grid(params_)), bit_law_(make_bit_law(params_)) {
    sum_weights_ = sum_weights(grid_.seg_impedance, grid_.node_viscous);
    if (params_.axial_enabled) {
        agrid_ = build_axial_grid(params_, grid_.dt);
        axial_sum_weights_ = sum_weights(agrid_.seg_impedance, agrid_.node_viscous);
    }
    if (coupled_friction()) {
        coupling_ = build_friction_coupling(params_, grid_, agrid_);
        for (auto* x : {&cross_speed_on_axial_, &cross_share_on_axial_}) x->assign(agrid_.nodes(), 0.0);
        for (auto* x : {&cross_speed_on_torsion_, &cross_share_on_torsion_, &torsion_contact_, &torsion_reaction_})
            x->assign(grid_.nodes(), 0.0);
        torsion_scratch_.resize(grid_.nodes());
        axial_scratch_.resize(agrid_.nodes());
    }
    if (axial()) axial_shift_ = static_cast<unsigned>((agrid_.segments + grid_.segments) & 1u);
    if (has_well()) {
        well_ = build_well_friction(params_, grid_, axial() ? &agrid_ : nullptr);
        for (double w : well_.torsion.weight) buoyed_weight_ += w;  // w_b·t_z·Δx per segment
        // With axial dynamics the capacities change every step: no section keeps them uniform.
        if (axial())
            for (SectionSpan& span : grid_.sections) span.uniform_friction = false;
    } else {
        for (const Section& s : params_.effective_sections())
            buoyed_weight_ += s.buoyed_weight_per_length(params_.mud_density) * std::cos(params_.well_inclination) * s.length;
    }
    reset(start_time);
}

Simulator::Simulator(const Simulator& o)
    : params_(o.params_), grid_(o.grid_), bit_law_(make_bit_law(o.params_)), state_(o.state_), waves_(o.waves_), speed_(o.speed_),
      agrid_(o.agrid_), awaves_(o.awaves_), aspeed_(o.aspeed_),
      areaction_(o.areaction_), areaction_sum_(o.areaction_sum_), axial_shift_(o.axial_shift_), buoyed_weight_(o.buoyed_weight_),
      coupling_(o.coupling_), cross_speed_on_axial_(o.cross_speed_on_axial_),
      cross_share_on_axial_(o.cross_share_on_axial_), cross_speed_on_torsion_(o.cross_speed_on_torsion_),
      cross_share_on_torsion_(o.cross_share_on_torsion_),
      torsion_contact_(o.torsion_contact_), torsion_reaction_(o.torsion_reaction_), torsion_scratch_(o.torsion_scratch_), axial_scratch_(o.axial_scratch_),
      well_(o.well_), well_weight_on_bit_(o.well_weight_on_bit_), sum_weights_(o.sum_weights_),
      axial_sum_weights_(o.axial_sum_weights_) {}

Simulator& Simulator::operator=(const Simulator& o) {
    if (this != &o) {
        Simulator copy(o);
        *this = std::move(copy);
    }
    return *this;
}

void Simulator::reset(double start_time) {
    if (!std::isfinite(start_time)) throw ParameterError("start_time", "must be finite");
    const Inputs held = state_.inputs;
    const std::size_t n = grid_.segments;
    const double w0 = params_.initial_speed;
    state_ = State{};
    state_.start_time = start_time;
    state_.inputs = held;
    state_.top_pending_motor_torque = held.motor_torque;
    std::vector<double> c(n);
    for (std::size_t j = 0; j < n; ++j)  // rigid rotation, zero torque: α = ζΩ0, β = −ζΩ0
        c[j] = (active_at(j, 0) ? 1.0 : -1.0) * grid_.seg_impedance[j] * w0;
    waves_.assign(c);
    speed_.assign(grid_.nodes(), w0);
    if (axial()) {
        state_.axial = initial_axial_state(agrid_);
        awaves_.assign(state_.axial.down);  // at rest α = β = P
        aspeed_.assign(state_.axial.speed);
        areaction_.assign(state_.axial.reaction);
        resum_axial_reactions();
        for (auto* v : {&state_.axial.down, &state_.axial.up, &state_.axial.speed, &state_.axial.reaction}) v->clear();
        if (params_.bit_model == static_cast<int>(BitModel::Regenerative)) {
            state_.axial.history_angle.push_back(0.0);  // the flat bottom the bit starts on
            state_.axial.history_position.push_back(0.0);
            state_.axial.history_first_step = 0;
        }
    }
    if (has_well()) refresh_well_friction();
}

double Simulator::static_weight_on_bit() const {
    return params_.bit_model == static_cast<int>(BitModel::VelocityWeakening) ? state_.inputs.weight_on_bit : 0.0;
}

void Simulator::refresh_well_friction() {
    FrictionCoupling* coupling = coupled_friction() ? &coupling_ : nullptr;
    if (axial()) {
        axial_segment_tension(agrid_, awaves_, aspeed_, state_.step, axial_shift_,
                              well_.axial_tension.data());
        refresh_axial_capacities(well_, agrid_, coupling);
        interpolate_torsion_tension(well_);
        refresh_torsion_capacities(well_, grid_, coupling);
        return;
    }
    well_weight_on_bit_ = static_weight_on_bit();
    static_tension(well_.torsion, well_weight_on_bit_, well_.torsion_tension.data());
    refresh_torsion_capacities(well_, grid_, nullptr);
    mark_uniform_friction(grid_);  // the fast path of constant friction where the new capacities allow it
}

// Defined first so that the sums of outputs() inline them.
inline double Simulator::sent_down(std::size_t j, bool fresh) const {
    // Node j active at the last step: its α is still in segment j. Otherwise node j+1 was, and it turned that α
    // into β_out = α − 2ζ_j·ω_{j+1}.
    if (fresh) return waves_[j];
    return waves_[j] + 2.0 * grid_.seg_impedance[j] * speed_[j + 1];
}

inline double Simulator::sent_up(std::size_t j, bool fresh) const {
    if (fresh) return waves_[j - 1];
    return waves_[j - 1] - 2.0 * grid_.seg_impedance[j - 1] * speed_[j - 1];
}

inline double Simulator::interior_side_friction(std::size_t j, bool fresh) const {
    // The node balance of wave.hpp solved for Q at the node's last update: the torque just above the node
    // minus the torque just below it minus the viscous part.
    const double w = speed_[j];
    const double above = sent_up(j, fresh) + grid_.seg_impedance[j - 1] * w;
    const double below = sent_down(j, fresh) - grid_.seg_impedance[j] * w;
    return above - below - grid_.node_viscous[j] * w;
}

double Simulator::sent_down(std::size_t j) const { return sent_down(j, active_at(j, state_.step)); }

double Simulator::sent_up(std::size_t j) const { return sent_up(j, active_at(j, state_.step)); }

double Simulator::interior_side_friction(std::size_t j) const {
    // A node not yet updated (the initial state, no node solve) has none.
    const bool fresh = active_at(j, state_.step);
    const std::int64_t last_update = fresh ? state_.step : state_.step - 1;
    if (last_update <= 0) return 0.0;
    return interior_side_friction(j, fresh);
}

void Simulator::add_string_sums(bool side_friction, bool wave_energy, double& friction, double& energy) const {
    // Before step 2 some nodes have no update yet (no reaction): node by node.
    const bool by_node = side_friction && state_.step < 2;
    if (by_node)
        for (std::size_t j = 1; j < grid_.segments; ++j) friction += interior_side_friction(j);
    double f = 0.0, e = 0.0;
    string_sums(waves_, speed_, sum_weights_, state_.step, side_friction && !by_node, wave_energy, f, e);
    if (side_friction && !by_node) friction += f;
    if (wave_energy) energy += e;
}

namespace {

// r ⊙ ω over every node (both halves).
void multiply_into(const ParityArray& a, const ParityArray& b, ParityArray& out) {
    const double* x = a.even();
    const double* y = b.even();
    double* o = out.even();
    for (std::size_t i = 0, n = out.size(); i < n; ++i) o[i] = x[i] * y[i];
}

}  // namespace

double Simulator::torsion_share(std::size_t j) const {
    const std::size_t n = grid_.segments;
    const double q = j == 0 ? state_.top_side_friction : j == n ? state_.bit_side_friction : interior_side_friction(j);
    return capacity_share(q, grid_.node_static[j]);
}

double Simulator::axial_share(const DepthSample& at) const {
    auto share = [&](std::size_t k) { return capacity_share(areaction_[k], agrid_.node_static[k]); };
    return at.weight == 0.0 ? share(at.lower) : (1.0 - at.weight) * share(at.lower) + at.weight * share(at.lower + 1);
}

void Simulator::torsion_as_cross(std::int64_t step) {
    multiply_into(coupling_.torsion_radius_by_parity, speed_, torsion_contact_);
    const std::size_t k_first = first_active(0, step, axial_shift_), nodes = agrid_.nodes();
    const unsigned p = k_first & 1u;
    const std::size_t m = (nodes - k_first + 1) / 2;
    double* w = cross_speed_on_axial_.half(p);
    sample_contact_speeds(coupling_.torsion_on_axial, p, 0, m, torsion_contact_.even(), w);
    // The share of its static capacity a torsional node's reaction takes, needed only where the rotation is
    // at rest; the ends recorded their reactions.
    double* share = cross_share_on_axial_.half(p);
    if (state_.step < 2) {  // some nodes not updated yet (no reaction): node by node
        for (std::size_t i = 0; i < m; ++i) {
            if (w[i] != 0.0) continue;
            const DepthSample& at = coupling_.torsion_at_axial[k_first + 2 * i];
            share[i] = at.weight == 0.0 ? torsion_share(at.lower)
                                        : (1.0 - at.weight) * torsion_share(at.lower) +
                                              at.weight * torsion_share(at.lower + 1);
        }
        return;
    }
    // Per stretch at rest: the reactions of the torsional nodes it lies on (the numbers interior_side_friction
    // gives), then their shares.
    torsion_reaction_.front() = state_.top_side_friction;
    torsion_reaction_.back() = state_.bit_side_friction;
    const std::vector<DepthSample>& on = coupling_.torsion_at_axial;
    for_each_rest_run(w, m, [&](std::size_t i, std::size_t e) {
        const std::size_t j_lo = on[k_first + 2 * i].lower, j_hi = on[k_first + 2 * (e - 1)].lower + 1;
        interior_side_frictions(waves_, speed_, sum_weights_, state_.step, j_lo, j_hi, torsion_reaction_);
        sample_capacity_shares(coupling_.torsion_on_axial, p, i, e - i, torsion_reaction_.even(),
                               coupling_.torsion_law.lattice.c_s.even(), share + i);
    });
}

CrossMotion Simulator::axial_cross_at(std::size_t j) const {
    const DepthSample& at = coupling_.axial_at_torsion[j];
    CrossMotion c = cross_motion(sample_at(at, aspeed_), 0.0);
    if (c.speed == 0.0) c.share = axial_share(at);  // the share matters only while the axial motion is at rest
    return c;
}

void Simulator::axial_as_cross(std::int64_t step) {
    const std::size_t j_first = first_active(0, step), nodes = grid_.nodes();
    const unsigned p = j_first & 1u;
    const std::size_t m = (nodes - j_first + 1) / 2;
    double* w = cross_speed_on_torsion_.half(p);
    sample_contact_speeds(coupling_.axial_on_torsion, p, 0, m, aspeed_.even(), w);
    double* share = cross_share_on_torsion_.half(p);
    for_each_rest_run(w, m, [&](std::size_t i, std::size_t e) {
        sample_capacity_shares(coupling_.axial_on_torsion, p, i, e - i, areaction_.even(),
                               coupling_.axial_law.lattice.c_s.even(), share + i);
    });
}

void Simulator::step_axial(std::int64_t step) {
    AxialState& a = state_.axial;
    const std::size_t n = agrid_.segments;
    const double h = grid_.update_interval();
    const bool top_on = active_at(0, step, axial_shift_), bit_on = active_at(n, step, axial_shift_);
    AxialContact contact_data{&cross_speed_on_axial_,         &cross_share_on_axial_,
                              coupling_.axial_radius.data(),  params_.side_friction_transition_speed,
                              &coupling_.axial_law,           &coupling_.axial_joints,
                              &axial_scratch_};
    const AxialContact* contact = nullptr;
    if (coupled_friction()) {
        torsion_as_cross(step);
        contact = &contact_data;
    }
    ParityArray& c = awaves_;
    // Each active end reads and writes only its own lattice slot (c[0], c[N−1]); the interior nodes of the
    // step do not touch it.
    if (top_on) {
        const double v_old = aspeed_.front();
        const AxialEndResult top = solve_axial_top(params_, agrid_, state_.inputs, c[0], v_old, contact);
        c[0] = top.outgoing;
        aspeed_.front() = top.v;
        areaction_.front() = top.side_friction;
        a.top_position += 0.5 * h * (v_old + top.v);
        a.hook_load = top.force;
    }
    if (bit_on) {
        const double v_old = aspeed_.back();
        DelayedPosition delayed{0.0, 0.0};
        if (params_.bit_model == static_cast<int>(BitModel::Regenerative)) {
            // φ_b at this update, predicted from its last one (the torsional bit node, active at the same steps,
            // is solved after this).
            const double phi_end = state_.bit_angle + h * speed_.back();
            delayed = delayed_position(a, phi_end, 2.0 * kPi / params_.bit_blades, h, bit_update_index(step));
        }
        const AxialBitResult bit = solve_axial_bit(params_, agrid_, c[n - 1], v_old, a.bit_position, delayed, h, contact);
        c[n - 1] = bit.end.outgoing;
        aspeed_.back() = bit.end.v;
        areaction_.back() = bit.end.side_friction;
        a.bit_position += 0.5 * h * (v_old + bit.end.v);
        if (params_.bit_model == static_cast<int>(BitModel::VelocityWeakening)) a.bit_position = std::min(a.bit_position, 0.0);
        a.bit_weight = bit.end.force;
        a.depth_of_cut = bit.depth_of_cut;
        a.cutting_delay = delayed.delay;
        a.contact_force = bit.end.contact;
        a.bit_torque_capacity = bit.torque_capacity;
    }
    update_axial_interior(agrid_, c, aspeed_, areaction_, step, axial_shift_, contact);
    // Only the active parity's reactions changed (its ends too): its sum is taken again.
    const unsigned active = active_at(0, step, axial_shift_) ? 0u : 1u;
    areaction_sum_[active] = sum_half(areaction_, active);
    a.side_friction = areaction_sum_[0] + areaction_sum_[1];
    if (contact) axial_as_cross(step);
}

void Simulator::resum_axial_reactions() {
    for (unsigned p = 0; p < 2; ++p) areaction_sum_[p] = sum_half(areaction_, p);
}

void Simulator::set_inputs(const Inputs& in) {
    validate(in);
    state_.inputs = in;
    if (has_well() && !axial() && static_weight_on_bit() != well_weight_on_bit_) refresh_well_friction();
}

EndNodeResult Simulator::solve_top_node(double beta_in, const CrossMotion* cross) const {
    // The top-drive inertia integrates the motor torque over both steps since its last update (the input is
    // held over each step): their mean.
    Inputs in = state_.inputs;
    in.motor_torque = 0.5 * (state_.top_pending_motor_torque + state_.inputs.motor_torque);
    if (coupled_friction()) {
        const CrossMotion of_step{cross_speed_on_torsion_.front(), cross_share_on_torsion_.front()};
        const EndContact contact{cross ? cross : &of_step, coupling_.torsion_radius.front()};
        return solve_top(params_, grid_, in, beta_in, speed_.front(), state_.top_wave_torque, &contact);
    }
    return solve_top(params_, grid_, in, beta_in, speed_.front(), state_.top_wave_torque);
}

EndNodeResult Simulator::solve_bit_node(double alpha_in, const CrossMotion* cross) const {
    const State& s = state_;
    const double w_bit_old = speed_.back();
    if (axial()) {
        const CrossMotion of_step = coupled_friction() ? CrossMotion{cross_speed_on_torsion_.back(),
                                                                     cross_share_on_torsion_.back()}
                                                       : CrossMotion{};
        const EndContact contact_data{coupled_friction() ? (cross ? cross : &of_step) : nullptr,
                                      coupled_friction() ? coupling_.torsion_radius.back() : 0.0};
        const EndContact* contact = coupled_friction() ? &contact_data : nullptr;
        if (params_.bit_model == static_cast<int>(BitModel::Regenerative)) {
            const CapacityBit law(s.axial.bit_torque_capacity);
            return solve_bit(params_, grid_, law, s.inputs, alpha_in, w_bit_old, s.bit_wave_torque, contact);
        }
        Inputs in = s.inputs;  // the bit law sees the weight on bit of the axial solve
        in.weight_on_bit = s.axial.bit_weight;
        return solve_bit(params_, grid_, *bit_law_, in, alpha_in, w_bit_old, s.bit_wave_torque, contact);
    }
    return solve_bit(params_, grid_, *bit_law_, s.inputs, alpha_in, w_bit_old, s.bit_wave_torque);
}

// An end node's result becomes the state: its outgoing wave, speed, torques and angle.
void Simulator::commit_top(const EndNodeResult& top) {
    State& s = state_;
    const double w_old = speed_.front();
    waves_[0] = top.outgoing;
    speed_.front() = top.omega;
    s.top_wave_torque = top.wave_torque;
    s.top_torque = top.torque;
    s.top_side_friction = top.side_friction;
    s.top_angle += 0.5 * grid_.update_interval() * (w_old + top.omega);
}

void Simulator::commit_bit(const EndNodeResult& bit) {
    State& s = state_;
    const double w_old = speed_.back();
    waves_[grid_.segments - 1] = bit.outgoing;
    speed_.back() = bit.omega;
    s.bit_wave_torque = bit.wave_torque;
    s.bit_torque = bit.torque;
    s.bit_side_friction = bit.side_friction;
    s.bit_angle += 0.5 * grid_.update_interval() * (w_old + bit.omega);
}

void Simulator::step_ends(bool top, bool bit) {
    const ParityArray& c = waves_;
    if (top)
        commit_top(solve_top_node(c[0]));
    else
        state_.top_pending_motor_torque = state_.inputs.motor_torque;
    if (bit) commit_bit(solve_bit_node(c[grid_.segments - 1]));
}

std::int64_t Simulator::bit_update_index(std::int64_t n) const {
    // The bit node is active at the steps n ≡ N (mod 2); its updates are numbered (n + (N mod 2))/2, so that
    // the initial state is update 0.
    return (n + static_cast<std::int64_t>(grid_.segments & 1u)) / 2;
}

void Simulator::record_history() {
    // The history holds the rock surface the blades leave behind, not the bit position: where the bit was off
    // bottom (above the surface cut one blade passage earlier) that older surface remains, so a bit coming
    // back down cuts rock, not the air it bounced through.
    State& s = state_;
    const double blade = 2.0 * kPi / params_.bit_blades, h = grid_.update_interval();
    const std::int64_t m = bit_update_index(s.step);
    const double surface = delayed_position(s.axial, s.bit_angle, blade, h, m).position;
    record_bit_history(s.axial, s.bit_angle, std::max(s.axial.bit_position, surface), blade, h,
                       params_.bit_history_duration, m);
}

void Simulator::step() {
    State& s = state_;
    const std::int64_t n = s.step + 1;  // the step being made
    const bool top = active_at(0, n), bit = active_at(grid_.segments, n);
    // The axial step first: it reads the torsional state at the start of the step (the bit angle for the
    // regenerative delay; the rotation for coupled friction), and the torsional nodes then see its result.
    if (axial()) step_axial(n);
    step_ends(top, bit);
    // Interior: transport + node solve with side friction (wave.hpp, or coupled_friction.hpp).
    if (coupled_friction())
        update_coupled_nodes({&coupling_.torsion_law, &coupling_.torsion_joints, false, grid_.segments, nullptr,
                              &cross_speed_on_torsion_, &cross_share_on_torsion_, &torsion_scratch_},
                             waves_, speed_, nullptr, n, 0);
    else
        update_interior(grid_, waves_, speed_, params_.side_friction_transition_speed, stick_band(), n, laws_);
    s.step = n;
    if (bit && axial() && params_.bit_model == static_cast<int>(BitModel::Regenerative)) record_history();
    check_finite_ends();
    if (has_well() && axial()) refresh_well_friction();  // for the next step, from the state just made
}

void Simulator::step_pair() {
    // Step n+1 runs one chunk behind step n along the string: node j at step n+1 reads the slots c[j−1], c[j]
    // that nodes j−1 and j+1 wrote at step n, and step n's node j+1 must have read c[j] before step n+1's node j
    // overwrites it.
    // Nodes per chunk: two chunks of the two arrays (2 × 64 KiB) stay in L2, and each call of the interior
    // update has thousands of nodes to amortise its fixed cost over (its section loop, the dispatch, the vector
    // loop's epilogue). With 256 nodes that cost took a fifth of a step at 10,000 cells on Zen 2.
    constexpr std::size_t kChunk = 4096;
    const std::size_t segs = grid_.segments;
    const double wc = params_.side_friction_transition_speed;
    const bool band = stick_band();
    ParityArray& speed = speed_;
    ParityArray& c = waves_;
    const std::int64_t n0 = state_.step + 1, n1 = n0 + 1;
    const bool top0 = active_at(0, n0), bit0 = active_at(segs, n0);
    step_ends(top0, bit0);
    std::size_t done0 = 1;  // interior of step n0 done for nodes [1, done0)
    auto advance0 = [&](std::size_t upto) {
        upto = std::min(upto, segs);
        if (done0 < upto) update_interior_range(grid_, c, speed, wc, band, n0, done0, upto, laws_);
        done0 = std::max(done0, upto);
    };
    advance0(1 + kChunk);
    state_.step = n0;
    // Step n1: its top reads c[0], written by node 1 of step n0 (when the top is active at n1).
    if (!top0) commit_top(solve_top_node(c[0]));
    else state_.top_pending_motor_torque = state_.inputs.motor_torque;
    for (std::size_t s = 1; s < segs; s += kChunk) {
        advance0(s + 2 * kChunk);
        update_interior_range(grid_, c, speed, wc, band, n1, s, std::min(s + kChunk, segs), laws_);
    }
    advance0(segs);
    // Its bit reads c[N−1], written by node N−1 of step n0.
    if (!bit0) commit_bit(solve_bit_node(c[segs - 1]));
    state_.step = n1;
    check_finite_ends();
}

void Simulator::step(std::int64_t count) {
    // Pairs of steps in one sweep where nothing couples the steps but the waves (torsional only), and
    // only once the streamed arrays (16 bytes per node) outgrow a typical 48 KiB L1 cache: below that a
    // single sweep is already cache-resident and the pairing only adds per-chunk overhead.
    constexpr std::size_t kPairFromNodes = 2048;
    const bool pairs = !axial() && grid_.segments >= kPairFromNodes;
    std::int64_t i = 0;
    if (pairs)
        for (; i + 2 <= count; i += 2) step_pair();
    for (; i < count; ++i) step();
}

std::int64_t Simulator::steps_to(double t) const {
    if (!std::isfinite(t)) throw ParameterError("time", "must be finite");
    // In doubles: a target of 1e300 s must not overflow the integer step counter.
    const double todo = std::floor((t - state_.start_time) / grid_.dt + 1e-9) - static_cast<double>(state_.step);
    if (!(todo > 0.0)) return 0;
    std::ostringstream what;
    what.precision(3);
    what << "advance_to(" << t << ")";
    check_work(what.str(), todo);
    return static_cast<std::int64_t>(todo);
}

void Simulator::check_work(const std::string& what, double steps) const {
    drillstring::check_work(what, steps, grid_.segments + agrid_.segments);
}

bool Simulator::work_within_limits(double steps) const {
    return drillstring::work_within_limits(steps, grid_.segments + agrid_.segments);
}

std::int64_t Simulator::advance_to(double t) {
    const std::int64_t todo = steps_to(t);
    if (todo > 0) step(todo);
    return todo;
}

Outputs Simulator::outputs(const OutputSums& sums) const {
    const State& s = state_;
    const std::size_t n = grid_.segments;
    Outputs o;
    // An end node inactive at this step reports the mean of its last update (one step ago) and of a provisional
    // update one step ahead, from the wave already on its way to it and the inputs held now (not kept: the
    // real update uses the inputs held then). Its outputs so change every step, without the two-step
    // staircase a hold would put at the top of the band. The initial state (step 0) is reported as it is.
    const bool started = s.step > 0;
    const double h = grid_.update_interval();
    auto ahead = [&](double value_now, double value_ahead) { return 0.5 * (value_now + value_ahead); };
    double top_friction = s.top_side_friction, bit_friction = s.bit_side_friction;
    o.topdrive_speed = speed_.front();
    o.topdrive_torque = s.top_torque;
    o.topdrive_angle = s.top_angle;
    if (started && !active_at(0, s.step)) {
        // With coupled friction the axial motion at the node from the state (the scratch of the last step is
        // not part of it).
        const CrossMotion cross = coupled_friction() ? axial_cross_at(0) : CrossMotion{};
        const EndNodeResult r = solve_top_node(waves_[0], &cross);
        o.topdrive_speed = ahead(speed_.front(), r.omega);
        o.topdrive_torque = ahead(s.top_torque, r.torque);
        o.topdrive_angle = s.top_angle + 0.25 * h * (speed_.front() + r.omega);
        top_friction = ahead(top_friction, r.side_friction);
    }
    o.bit_speed = speed_.back();
    o.bit_torque = s.bit_torque;
    o.bit_angle = s.bit_angle;
    if (started && !active_at(n, s.step)) {
        const CrossMotion cross = coupled_friction() ? axial_cross_at(n) : CrossMotion{};
        const EndNodeResult r = solve_bit_node(waves_[n - 1], &cross);
        o.bit_speed = ahead(speed_.back(), r.omega);
        o.bit_torque = ahead(s.bit_torque, r.torque);
        o.bit_angle = s.bit_angle + 0.25 * h * (speed_.back() + r.omega);
        bit_friction = ahead(bit_friction, r.side_friction);
    }
    o.string_twist = o.topdrive_angle - o.bit_angle;
    o.bit_stuck = o.bit_speed == 0.0 ? 1.0 : 0.0;
    // Side friction: interior nodes carry the torque imbalance across them (C_d·sgn ω when sliding, the
    // holding reaction when stuck); the end nodes' reactions were recorded by their solves.
    double friction = top_friction + bit_friction, energy = 0.0;
    // Each segment carries one lattice wave c, standing for the segment's energy over both steps between
    // updates of its end nodes: dt·c²/(2ζ) (rigid rotation: ½·ζ·dt·Ω², the segment's inertia ζ·dt).
    add_string_sums(sums.side_friction_torque, sums.string_energy, friction, energy);
    energy *= grid_.dt;
    // The nodes at rest, ends included (a count: in any order, so a vectorised one).
    const std::size_t stuck = sums.string_stuck_fraction ? count_zeros(speed_) : 0;
    // A lumped inertia under the trapezoidal rule over its update interval h stores ½·I·(ω + u·h/(2I))², u
    // the torque driving it through the waves: the energy its discretisation conserves exactly (its
    // wave-digital form).
    auto lumped = [&](double inertia, double omega, double u) {
        if (inertia <= 0.0) return 0.0;
        const double v = omega + u * grid_.update_interval() / (2.0 * inertia);
        return 0.5 * inertia * v * v;
    };
    if (params_.topdrive_mode == static_cast<int>(TopDriveMode::MotorTorque))
        energy += lumped(params_.topdrive_inertia, speed_.front(), s.inputs.motor_torque - s.top_wave_torque);
    energy += lumped(params_.bit_inertia, speed_.back(), s.bit_wave_torque);
    o.side_friction_torque = sums.side_friction_torque ? friction : 0.0;
    o.string_stuck_fraction = sums.string_stuck_fraction ? static_cast<double>(stuck) / static_cast<double>(n + 1) : 0.0;
    o.string_energy = sums.string_energy ? energy : 0.0;
    if (axial()) {
        const AxialState& a = s.axial;
        o.bit_weight = a.bit_weight;
        o.hook_load = a.hook_load;
        o.bit_depth_of_cut = a.depth_of_cut;
        o.bit_rate_of_penetration = aspeed_.back();
        o.bit_depth = a.bit_position;
        o.bit_cutting_delay = a.cutting_delay;
        const double e = sums.axial_energy ? wave_energy_sum(awaves_, axial_sum_weights_) : 0.0;
        o.axial_energy = e * grid_.dt;
        o.side_friction_axial_force = a.side_friction;
    } else {
        // Torsional only: the quasi-static axial picture (the string hangs still, the bit holds the input WOB).
        o.bit_weight = params_.bit_model == static_cast<int>(BitModel::VelocityWeakening) ? s.inputs.weight_on_bit : 0.0;
        o.hook_load = buoyed_weight_ - o.bit_weight;
    }
    o.bit_off_bottom = o.bit_weight <= 0.0 ? 1.0 : 0.0;  // bouncing: the bit lifted off (d ≤ 0, no contact)
    return o;
}

Profile Simulator::profile() const {
    const std::size_t n = grid_.segments;
    Profile p;
    p.depth = grid_.node_depth;
    p.speed = speed_.in_index_order();
    p.torque.resize(n + 1);
    for (std::size_t j = 0; j < n; ++j) p.torque[j] = sent_down(j) - grid_.seg_impedance[j] * speed_[j];
    p.torque[n] = sent_up(n) + grid_.seg_impedance[n - 1] * speed_[n];
    p.torque[0] = state_.top_torque;
    return p;
}

std::uint64_t Simulator::grid_key() const {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &grid_.dt, sizeof bits);
    return bits ^ (static_cast<std::uint64_t>(grid_.segments) * 0x9e3779b97f4a7c15ull) ^
           (static_cast<std::uint64_t>(agrid_.segments) * 0xc2b2ae3d27d4eb4full);
}

State Simulator::state() const {
    State s = state_;
    s.speed = speed_.in_index_order();
    lattice_to_waves(waves_.in_index_order(), s.step, 0, s.down, s.up);
    if (axial()) {
        lattice_to_waves(awaves_.in_index_order(), s.step, axial_shift_, s.axial.down, s.axial.up);
        s.axial.speed = aspeed_.in_index_order();
        s.axial.reaction = areaction_.in_index_order();
    }
    return s;
}

void Simulator::set_state(const State& s) {
    check_state(s);
    const AxialState& a = s.axial;
    std::vector<double> c, ca;
    waves_to_lattice(s.down, s.up, s.step, 0, c);
    if (axial()) waves_to_lattice(a.down, a.up, s.step, axial_shift_, ca);
    state_ = s;
    waves_.assign(c);
    speed_.assign(s.speed);
    state_.down.clear();
    state_.up.clear();
    state_.speed.clear();
    if (axial()) {
        awaves_.assign(ca);
        aspeed_.assign(a.speed);
        areaction_.assign(a.reaction);
        resum_axial_reactions();
        for (auto* v : {&state_.axial.down, &state_.axial.up, &state_.axial.speed, &state_.axial.reaction}) v->clear();
    }
    if (has_well()) refresh_well_friction();  // the capacities of the restored state
}

void Simulator::copy_state_from(const Simulator& other) {
    if (&other == this) return;
    if (other.grid_.segments != grid_.segments || other.agrid_.segments != agrid_.segments ||
        other.axial() != axial() || other.has_well() != has_well() || other.grid_.dt != grid_.dt)
        throw StateError("copy_state_from: the other simulator has a different grid");
    assign_state(state_, other.state_);  // its wave arrays are empty: the waves live in the lattice
    waves_ = other.waves_;
    speed_ = other.speed_;
    awaves_ = other.awaves_;
    aspeed_ = other.aspeed_;
    areaction_ = other.areaction_;
    areaction_sum_ = other.areaction_sum_;
    if (has_well()) refresh_well_friction();  // the capacities of this state, as set_state does
}

std::vector<std::uint8_t> Simulator::serialize_state() const { return serialize(state(), grid_key()); }

void Simulator::deserialize_state(const std::uint8_t* data, std::size_t size) {
    set_state(deserialize(data, size, grid_key()));
}

}  // namespace drillstring
