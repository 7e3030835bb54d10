// The autodriller: the hoist controller that holds a weight on bit (WOB) or a rate of penetration (ROP)
// by moving the block, with a surface-torque limiter that overrides it. A discrete-time controller
// written once here and used by the Python package (drillstring.controllers.AutoDriller) and by the
// AutoDriller FMU.
//
// Inputs (per sample): set-points W_sp [N] and V_sp [m/s]; the measured hook load H [N], surface torque
// τ [N·m] (the string torque at the top), bit depth X [m] (downward) and, for autodriller.wob_source 1,
// the downhole weight on bit W_dh [N]. Output: the block (hoist) velocity v [m/s], downward positive.
//
// Measurements, at every sample n (period T):
//   WOB     W_n = H_off − H_n (autodriller.wob_source 0, as a rig computes it: the off-bottom hook load
//           H_off less the hook load; H_off = autodriller.off_bottom_hook_load, 0 = the hook load of the
//           first sample), or W_n = W_dh,n (wob_source 1).
//   ROP     V_n = (X_n − X_{n−1})/T (0 at the first sample).
//   torque  τ_n.
// Each goes through the same first-order low-pass, y ← a·y + (1 − a)·x with a = e^{−T/T_f}
// (T_f = autodriller.filter_time, 0 = none), started on the first sample's value.
//
// Loops ("limiters"). Each active loop i has an error e_i (positive: the block may go faster) and
// proposes a block velocity, a PI in the form with external reset feedback:
//   u_i = K_p,i·e_i + R_i,   R_i ← v + (R_i − v)·e^{−T/T_i},  T_i = K_p,i/K_i,i (K_i,i = 0: R_i fixed)
//   WOB loop     e = W_sp − W   active in mode 0 (WOB), and in mode 1 when W_sp > 0 (a WOB limit)
//   ROP loop     e = V_sp − V   active in mode 1 (ROP), and in mode 0 when V_sp > 0 (an ROP limit)
//   torque loop  e = τ_max − τ  active when autodriller.torque_limit τ_max > 0
// The most restrictive wins: v = min_i u_i, then the velocity limits v_min ≤ v ≤ v_max and the rate
// limit |v − v_{n−1}| ≤ a_max·T (a_max = autodriller.max_acceleration, 0 = none). The reset R_i of every
// loop follows the velocity v actually applied through a lag of its integral time: alone and unlimited
// each loop is the PI K_p + K_p(1 − e^{−T/T_i})/(z − 1) ≈ K_p + K_i·T/(z − 1); a loop that is limited or
// not selected cannot wind up (its reset is the applied velocity, lagged), and it proposes v + K_p·e,
// well above v while its error is large: a loop far from its set-point is not selected because of the
// noise of its measurement (an incremental form would select every downward swing of it and drift).
// In steady state the winning loop has e = 0: the WOB (or ROP, or torque) is at its set-point.
//
// Tuning (docs/controllers.md; drillstring.autodriller.tuning_for_string computes it). The block drives
// the bit through the string's axial stiffness k = E·A/L (sections in series: 1/k = Σ L_i/(E A_i)), and
// the regenerative bit drills at V = (W − σal)/K_b, K_b = 2π·aζε/ω [N·s/m] (the depth of cut per
// revolution is 2πV/ω), so near steady drilling
//   dW/dt = k·(v − V):   W = K_b/(τ_b·s + 1)·v,  τ_b = K_b/k,
// a first-order lag. Skogestad's SIMC rules for it with a closed-loop time τ_c:
//   WOB     K_p = τ_b/(K_b·τ_c) = 1/(k·τ_c),  K_i = K_p/min(τ_b, 4τ_c)
//   ROP     K_p = τ_b/τ_c,                    K_i = K_p/min(τ_b, 4τ_c)      (V = v/(τ_b·s + 1))
//   torque  the WOB gains times 2ζ/a          (dτ/dW = a/(2ζ) of the cutting law)
// τ_c must be well above the delays of the loop: the round trip of an axial wave 2L/c_a (the hook load
// sees the bit that late), the blade delay t_N = 2π/(N·ω), the sample period and the filter time;
// τ_c = 10·max of them is a safe start. Where the bit bounces (an undamped string at low RPM) the
// measured WOB swings between zero and many times its mean: a filter time of several seconds keeps
// the velocity and rate limits from clipping the loop, so that the mean WOB is held.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "table.hpp"

namespace drillstring {

enum class AutoDrillerMode : int { WeightOnBit = 0, RateOfPenetration = 1 };
enum class WobSource : int { HookLoad = 0, Downhole = 1 };
// The loop that set the block velocity at the last sample (before the velocity and rate limits).
enum class AutoDrillerLoop : int { None = -1, WeightOnBit = 0, RateOfPenetration = 1, Torque = 2 };

// Parameter names of the public interface (the FMU's variables): autodriller.<member>.
struct AutoDrillerParameters {
    int mode = static_cast<int>(AutoDrillerMode::WeightOnBit);  // autodriller.mode, 0 WOB, 1 ROP
    int wob_source = static_cast<int>(WobSource::HookLoad);     // autodriller.wob_source, 0 hook load, 1 downhole
    double torque_limit = 0.0;          // τ_max [N·m], 0 = no torque limiter
    double off_bottom_hook_load = 0.0;  // H_off [N], 0 = the hook load of the first sample
    double sample_period = 0.1;         // T [s], in (0, 3600]
    double filter_time = 5.0;           // T_f [s] of the measurement low-pass, 0 = none
    // Gains: the rules below for the default string (2.5 km, k ≈ 3.1e5 N/m) and bit at 30 RPM
    // (K_b ≈ 7.8e6 N·s/m, τ_b ≈ 25 s) with τ_c = 10·T_f = 50 s.
    double wob_kp = 6.5e-8;             // K_p,WOB [m/(N·s)], > 0 (each K_p > 0: it sets the loop's T_i)
    double wob_ki = 2.6e-9;             // K_i,WOB [m/(N·s²)]
    double rop_kp = 0.5;                // K_p,ROP [1]
    double rop_ki = 0.02;               // K_i,ROP [1/s]
    double torque_kp = 7.2e-7;          // K_p,torque [m/(N·m·s)]
    double torque_ki = 2.9e-8;          // K_i,torque [m/(N·m·s²)]
    double max_velocity = 0.02;         // v_max [m/s] (72 m/h) downward
    double min_velocity = -0.02;        // v_min [m/s]; negative lets the block pull up
    double max_acceleration = 0.01;     // a_max [m/s²], 0 = no rate limit
};

// Throws ParameterError naming the parameter ("autodriller.wob_kp", ...) and its allowed range.
void validate(const AutoDrillerParameters& p);

// The measurements of one sample, in the order of the FMU's inputs after the two set-points.
struct AutoDrillerInputs {
    double setpoint_weight_on_bit = 0.0;         // W_sp [N]
    double setpoint_rate_of_penetration = 0.0;   // V_sp [m/s]
    double hook_load = 0.0;                      // H [N]
    double torque = 0.0;                         // τ [N·m]
    double bit_depth = 0.0;                      // X [m]
    double weight_on_bit = 0.0;                  // W_dh [N] (wob_source 1)
};

// Everything that evolves; a plain copyable value.
struct AutoDrillerState {
    double start_time = 0.0;    // t0 of the sample grid
    std::int64_t samples = 0;   // sample instants taken (the next is t0 + samples·T)
    bool started = false;       // a step() call was made (last_call is valid)
    double last_call = 0.0;     // time of the last step() call
    double output = 0.0;        // held block velocity v [m/s] (0 before the first sample)
    double off_bottom_hook_load = 0.0;  // H_off in use (from the first sample if the parameter is 0)
    double last_depth = 0.0;    // X of the last sample
    double weight_on_bit = 0.0;         // filtered W
    double rate_of_penetration = 0.0;   // filtered V
    double torque = 0.0;                // filtered τ
    double reset_wob = 0.0, reset_rop = 0.0, reset_torque = 0.0;  // R_i of the loops
    int loop = static_cast<int>(AutoDrillerLoop::None);          // the loop that won the last sample
    bool operator==(const AutoDrillerState& o) const;
    bool operator!=(const AutoDrillerState& o) const { return !(*this == o); }
};

class AutoDriller {
public:
    explicit AutoDriller(const AutoDrillerParameters& p, double start_time = 0.0);  // validates

    // Takes every sample instant t0 + n·T ≤ t not yet taken, each with the inputs given (held between
    // calls), and returns the held block velocity. Throws ParameterError for a non-finite argument, a time
    // before the start time or before the previous call, or more than 1e7 samples due in one call.
    double step(double t, const AutoDrillerInputs& in);
    double output() const { return state_.output; }
    void reset(double start_time);  // back to the unsampled state, grid from start_time

    const AutoDrillerParameters& parameters() const { return params_; }
    const AutoDrillerState& state() const { return state_; }
    void set_state(const AutoDrillerState& s);  // bounded: finite, samples ≥ 0, a known loop, within limits

private:
    void sample(const AutoDrillerInputs& in);

    AutoDrillerParameters params_;
    AutoDrillerState state_;
};

// The public variables of the autodriller (the AutoDriller FMU's table, value reference = index + 1;
// FMI 3's `time` is 0), a table of the shape of table.hpp: parameters map onto AutoDrillerParameters
// (autodriller.mode and autodriller.wob_source Integer), the inputs are AutoDrillerInputs in order, the
// outputs the held velocity and the filtered measurements of the last sample.
using AutoDrillerVariable = TableVariable<AutoDrillerParameters>;
using AutoDrillerCausality = AutoDrillerVariable::Causality;
const AutoDrillerVariable* autodriller_variables();
std::size_t autodriller_variable_count();
const AutoDrillerVariable* find_autodriller_variable(const std::string& name);
double get_autodriller_parameter(const AutoDrillerParameters& p, const AutoDrillerVariable& v);
// Checks the one value's range (ParameterError naming it); combinations are checked by validate().
void set_autodriller_parameter(AutoDrillerParameters& p, const AutoDrillerVariable& v, double value);
// The value of an output row of the table for this autodriller (nullptr: nothing sampled yet → 0).
double autodriller_output(const AutoDriller* a, const AutoDrillerVariable& v);

// Versioned little-endian bytes of a state (for FMU state serialisation).
std::vector<std::uint8_t> serialize(const AutoDrillerState& s);
AutoDrillerState deserialize_autodriller_state(const std::uint8_t* data, std::size_t size);

}  // namespace drillstring
