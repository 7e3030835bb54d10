// The AutoDriller FMU's model: drillstring::AutoDriller (the hoist controller that holds WOB or ROP with a
// surface-torque limiter, drillstring/autodriller.hpp) and its variable table in the instance of the
// table-driven models (table_instance.hpp), so the same FMI layer serves it (models/selected_model.hpp).
//
// Time. doStep(t, h) first lets the autodriller take its sample instants t0 + n·autodriller.sample_period
// ≤ t (t0 the experiment's start time) with the inputs set before the call, then the FMU's time becomes
// t + h. hoist.velocity after doStep is the block velocity to hold over [t, t + h): a master that steps
// this FMU before the string (Gauss-Seidel) applies it without delay. Before the first doStep it is 0.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "drillstring/autodriller.hpp"
#include "models/table_driven/table_instance.hpp"

namespace drillstring::fmu {

inline constexpr const char* kAutoDrillerModelIdentifier = "AutoDriller";
inline constexpr const char* kAutoDrillerModelDescription =
    "Autodriller: block velocity that holds a weight on bit or a rate of penetration, with a surface-torque "
    "limiter (the most restrictive loop wins), rate limits and anti-windup, sampled and held (drillstring core)";

// GUID / instantiationToken: a hash of the autodriller variable table.
std::string autodriller_instantiation_token();

// What TableInstance needs of the autodriller (see table_instance.hpp).
struct AutoDrillerModel {
    using Parameters = AutoDrillerParameters;
    using Law = AutoDriller;
    using LawState = AutoDrillerState;
    // setpoint.weight_on_bit, setpoint.rate_of_penetration, measured.hook_load, measured.torque,
    // measured.bit_depth, measured.weight_on_bit
    static constexpr std::size_t kInputCount = 6;
    using Inputs = std::array<double, kInputCount>;
    static constexpr StateFormat kStateFormat{"DSAUTOF", 1, kAutoDrillerModelIdentifier};

    static const AutoDrillerVariable* variables() { return autodriller_variables(); }
    static std::size_t variable_count() { return autodriller_variable_count(); }
    static std::string token() { return autodriller_instantiation_token(); }
    // The sample grid t0 + n·period starts at the experiment's start time.
    static std::unique_ptr<AutoDriller> make(const AutoDrillerParameters& p, double start_time) {
        return std::make_unique<AutoDriller>(p, start_time);
    }
    static std::unique_ptr<AutoDriller> restore(const AutoDrillerParameters& p, const AutoDrillerState& s) {
        auto a = std::make_unique<AutoDriller>(p, s.start_time);
        a->set_state(s);  // checks that it is consistent with these parameters
        return a;
    }
    static double time_scale(const AutoDrillerParameters& p, double) { return p.sample_period; }
    static void step(AutoDriller& a, double t, const Inputs& in) {
        a.step(t, AutoDrillerInputs{in[0], in[1], in[2], in[3], in[4], in[5]});
    }
    static double output(const AutoDriller* a, const Inputs&, const AutoDrillerVariable& v) {
        return autodriller_output(a, v);
    }
    static void describe(std::ostream& os, const AutoDriller& a, double start_time) {
        const AutoDrillerParameters& p = a.parameters();
        os << "autodriller.mode " << p.mode << (p.mode == 0 ? " (WOB)" : " (ROP)") << ", torque limit "
           << p.torque_limit << " N.m, block velocity in [" << p.min_velocity << ", " << p.max_velocity
           << "] m/s, sampled every " << p.sample_period << " s from t0 = " << start_time << " s";
    }
    static std::vector<std::uint8_t> serialize(const AutoDrillerState& s) { return drillstring::serialize(s); }
    static AutoDrillerState deserialize(const std::uint8_t* data, std::size_t size) {
        return deserialize_autodriller_state(data, size);
    }
};

using AutoDrillerInstance = TableInstance<AutoDrillerModel>;
extern template class TableInstance<AutoDrillerModel>;  // compiled once, in autodriller_model.cpp

}  // namespace drillstring::fmu
