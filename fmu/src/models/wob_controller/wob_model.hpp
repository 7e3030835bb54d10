// The WobController FMU's model: drillstring::WobLaw (the WOB law of seed 002, W(ω) = K_w·|ω| + W_0,
// drillstring/wob_law.hpp) and its variable table in the instance of the table-driven models
// (table_instance.hpp), with the same life cycle, strictness and logging as the DrillString and
// TopDriveController FMUs, so the same FMI layer serves all three (models/selected_model.hpp).
//
// Time. doStep(t, h) first lets the law take its sample instants ≤ t with the input set before the call
// (wob.period 0: one sample per doStep; otherwise the instants t0 + n·wob.period, t0 the experiment's
// start time), then the FMU's time becomes t + h. bit.weight_on_bit after doStep is the weight to hold
// over [t, t + h): a master that steps this FMU before the string (Gauss-Seidel) applies it without delay,
// one that steps it after the string (or Jacobi) one step late. Before the first doStep it is 0.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "drillstring/wob_law.hpp"
#include "models/table_driven/table_instance.hpp"

namespace drillstring::fmu {

inline constexpr const char* kWobModelIdentifier = "WobController";
inline constexpr const char* kWobModelDescription =
    "Weight-on-bit manipulation against stick-slip (seed 002): W = K_w |omega_bit| + W_0 with a floor W_0, "
    "sampled and held (drillstring core)";

// GUID / instantiationToken: a hash of the WOB variable table.
std::string wob_instantiation_token();

// What TableInstance needs of the WOB law (see table_instance.hpp).
struct WobModel {
    using Parameters = WobLawParameters;
    using Law = WobLaw;
    using LawState = WobLawState;
    static constexpr std::size_t kInputCount = 1;  // measured.bit_speed
    using Inputs = std::array<double, kInputCount>;
    static constexpr StateFormat kStateFormat{"DSWOBCS", 2, kWobModelIdentifier};

    static const WobVariable* variables() { return wob_variables(); }
    static std::size_t variable_count() { return wob_variable_count(); }
    static std::string token() { return wob_instantiation_token(); }
    // The sample grid t0 + n·period starts at the experiment's start time.
    static std::unique_ptr<WobLaw> make(const WobLawParameters& p, double start_time) {
        return std::make_unique<WobLaw>(p, start_time);
    }
    static std::unique_ptr<WobLaw> restore(const WobLawParameters& p, const WobLawState& s) {
        auto law = std::make_unique<WobLaw>(p, s.start_time);
        law->set_state(s);  // checks that it is consistent
        return law;
    }
    static double time_scale(const WobLawParameters& p, double step_size) {
        return p.period > 0.0 ? p.period : step_size;
    }
    static void step(WobLaw& law, double t, const Inputs& in) { law.step(t, in[0]); }
    // The one output, bit.weight_on_bit: 0 until the first doStep has sampled.
    static double output(const WobLaw* law, const Inputs&, const WobVariable&) { return law ? law->output() : 0.0; }
    static void describe(std::ostream& os, const WobLaw& law, double start_time) {
        const WobLawParameters& p = law.parameters();
        os << "W = " << p.gain << " N.s/rad * |omega| + " << p.floor << " N, ";
        if (p.period > 0.0)
            os << "sampled every " << p.period << " s from t0 = " << start_time << " s";
        else
            os << "sampled at every doStep";
    }
    static std::vector<std::uint8_t> serialize(const WobLawState& s) { return drillstring::serialize(s); }
    static WobLawState deserialize(const std::uint8_t* data, std::size_t size) {
        return deserialize_wob_law_state(data, size);
    }
};

using WobInstance = TableInstance<WobModel>;
extern template class TableInstance<WobModel>;  // compiled once, in wob_model.cpp

}  // namespace drillstring::fmu
