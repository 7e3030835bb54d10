// A whole run in one call: input schedules in, sampled outputs (and optional profiles) out. This keeps
// the per-step loop in C++ for the adapters that drive long runs (Python `simulate`, benchmarks).
#pragma once
#include <functional>
#include <vector>

#include "simulator.hpp"
#include "variables.hpp"

namespace drillstring {

// Piecewise-linear in time, constant beyond the ends; a single point is a constant.
struct InputSchedule {
    const VariableInfo* variable = nullptr;  // an input of the table
    std::vector<double> times, values;
    double at(double t) const;
};

struct RunSpec {
    double t_end = 0.0;            // s, absolute end time
    double output_interval = 0.0;  // s, > 0
    std::vector<InputSchedule> inputs;
    std::vector<double> profile_times;  // s; a profile is taken at the last step at or before each
};

struct RunResult {
    std::vector<double> time;  // sample times start + k·output_interval
    // One row per recorded variable: every input, then every output, in table order.
    std::vector<const VariableInfo*> variables;
    std::vector<std::vector<double>> values;
    std::vector<double> profile_times;   // actual step times of the profiles
    std::vector<Profile> profiles;
};

// Runs `sim` from its current state to spec.t_end. Inputs are evaluated at the end of each step
// (t_{n+1}) and held over it; outputs are linearly interpolated between the two steps around each sample
// time. `progress(fraction)` is called about a hundred times; returning false stops the run early.
RunResult run(Simulator& sim, const RunSpec& spec, const std::function<bool(double)>& progress = {});

}  // namespace drillstring
