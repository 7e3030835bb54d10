// The FMU's model instance, independent of the FMI version: a thin adapter over drillstring::Simulator
// with no physics in it. The FMI layer (fmu/src/fmi) maps the C APIs onto this class; it checks the
// state machine per call, catches every exception and turns it into a logged Error.
//
// Time. The communication time is t0 + n·dt + r: n = the simulator's integer step count, r the
// remainder (−1e-9·dt ≤ r < dt), so any positive communication step works without drift. A doStep takes
// the internal steps that end at or before the new communication point (the simulator's state time is
// the largest t0 + n·dt ≤ t), with the inputs held over the communication step.
//
// Outputs between internal steps. When r > 0 the outputs are interpolated linearly between step n and
// step n + 1, as drillstring::run does for its samples. Step n's outputs are those of the inputs held over
// the internal step that reached it (kept with the FMU state: a doStep without an internal step does not
// change them); step n + 1 is a look-ahead computed on demand from the state at step n with the inputs of
// the last doStep. Both are pure functions of the FMU state (core State, those inputs, r), so the outputs
// depend on the doStep and input sequence only, not on what was read when nor on a state restore. When the
// next doStep is taken with the same inputs, the look-ahead becomes the real step instead of being
// recomputed.
//
// Outputs on demand. The outputs of step n and n + 1 are computed at the first get that needs them and kept
// until the state moves; the outputs that sum over the string (OutputSums: side friction, stuck fraction,
// energies, O(N) each) only once some get has asked for them, and from then on with every step's outputs
// (a master reads the same outputs at each point). A sum is the same number whichever other outputs are
// computed with it.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "drillstring/io_types.hpp"
#include "drillstring/parameters.hpp"
#include "drillstring/simulator.hpp"
#include "drillstring/state.hpp"
#include "drillstring/variables.hpp"
#include "fmi/instance_base.hpp"
#include "models/drillstring/model_info.hpp"

namespace drillstring::fmu {

// What a variable's value reference designates.
struct VariableRef {
    enum class Kind { Time, Core, Extra } kind;
    const VariableInfo* core = nullptr;
    const ExtraVariable* extra = nullptr;
    std::string name() const;
};

// Identity, mode, logging and experiment: InstanceBase (instance_base.hpp).
class Instance : public InstanceBase {
public:
    // `fmi_version` (2 or 3) only chooses the type names used in messages and whether vr 0 is `time`.
    Instance(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on, LogSink sink);

    // --- life cycle (enter_initialization, terminate: InstanceBase)
    void setup_experiment(double start_time, bool stop_defined, double stop_time);
    void exit_initialization();  // builds the simulator; invalid parameters throw, naming the parameter
    void do_step(double current_communication_point, double step_size);
    void reset();  // back to Instantiated with default values

    // --- values (throw FmuError for unknown references, wrong types, or a wrong mode for that variable)
    VariableRef lookup(std::uint32_t value_reference) const;
    double get_float(std::uint32_t vr) const;
    void get_floats(const std::uint32_t* vr, std::size_t n, double* values) const;  // get_float of each
    std::int64_t get_integer(std::uint32_t vr) const;
    const std::string& get_string(std::uint32_t vr) const;
    void set_float(std::uint32_t vr, double value);
    void set_integer(std::uint32_t vr, std::int64_t value);
    void set_string(std::uint32_t vr, const char* value);

    double time() const;  // current communication time
    bool has_simulator() const { return static_cast<bool>(sim_); }
    const Simulator* simulator() const { return sim_.get(); }

    // --- FMU state
    struct Snapshot;
    struct SnapshotDeleter {
        void operator()(Snapshot* s) const;
    };
    using SnapshotPtr = std::unique_ptr<Snapshot, SnapshotDeleter>;
    SnapshotPtr get_state() const;
    void set_state(const Snapshot& s);
    std::vector<std::uint8_t> serialize(const Snapshot& s) const;
    SnapshotPtr deserialize(const std::uint8_t* data, std::size_t size) const;
    static void free_state(Snapshot* s);
    static void replace_state(Snapshot& dst, SnapshotPtr src);  // reuse a state object

private:
    Parameters effective_parameters() const;  // params_ + the geometry of case.file
    std::string resolve_case_file() const;
    std::unique_ptr<Simulator> build_simulator() const;
    const Simulator& output_simulator() const;  // sim_ or (in initialization mode) a trial built on demand
    double output_value(const VariableInfo& v) const;
    // The outputs of step n (lo) and n + 1 (hi), with at least the sums of `sums` (bits, sum_bits in
    // instance.cpp).
    const Outputs& lo(unsigned sums) const;
    const Outputs& hi(unsigned sums) const;
    const Outputs& compute_lo(unsigned sums) const;  // lo and hi when not at hand
    const Outputs& compute_hi(unsigned sums) const;
    double get_any_float(std::uint32_t vr) const;  // get_float of every kind of variable
    void invalidate_outputs() const;
    void set_remainder(double r);
    void check_parameter_settable(const std::string& name) const;
    void check_input_settable(const std::string& name) const;
    void parameters_changed() { trial_.reset(); }

    Parameters params_;      // as set through the FMI variables
    std::string case_file_;  // case.file
    Inputs inputs_;          // as set; applied at the next doStep
    bool inputs_may_differ_ = true;  // inputs_ set (or the state restored) since the last doStep

    std::unique_ptr<Simulator> sim_;  // from exitInitializationMode on
    double remainder_ = 0.0;          // communication time = sim_->time() + remainder_
    double fraction_ = 0.0;           // remainder_ / dt: the interpolation weight of step n + 1
    Inputs lo_inputs_;                // the inputs held over the internal step that reached step n
    mutable std::unique_ptr<Simulator> ahead_;  // sim_ advanced by one step (look-ahead)
    mutable bool ahead_valid_ = false;
    mutable std::unique_ptr<Simulator> held_;   // sim_ with lo_inputs_, when the last doStep changed them
    mutable std::unique_ptr<Simulator> trial_;  // initialization mode: outputs before exit
    // The outputs of one step as computed: with the sums of `sums`.
    struct StepOutputs {
        Outputs values;
        unsigned sums = 0;
        bool valid = false;
    };
    // The outputs of step n (lo) and n + 1 (hi): steps_[lo_at_] and the other, so that the look-ahead taking
    // the next step turns hi into lo without a copy.
    mutable StepOutputs steps_[2];
    mutable unsigned lo_at_ = 0;
    StepOutputs& lo_out() const { return steps_[lo_at_]; }
    StepOutputs& hi_out() const { return steps_[lo_at_ ^ 1u]; }

    void complete(StepOutputs& out, const Simulator& sim) const;
    mutable unsigned read_sums_ = 0;  // the sums some get has asked for
    mutable std::string string_value_;
};

}  // namespace drillstring::fmu
