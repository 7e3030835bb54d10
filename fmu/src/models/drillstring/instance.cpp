#include "models/drillstring/instance.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <sstream>

#include "fmi/importer_strings.hpp"
#include "models/drillstring/case_file.hpp"
#include "drillstring/bytes.hpp"
#include "drillstring/errors.hpp"

namespace drillstring::fmu {

namespace {

// The inputs of the variable table, found once: doStep compares them on every call.
const std::vector<double Inputs::*>& input_fields() {
    static const std::vector<double Inputs::*> fields = [] {
        std::vector<double Inputs::*> f;
        for (std::size_t i = 0; i < variable_count(); ++i)
            if (variable_table()[i].causality == Causality::Input) f.push_back(variable_table()[i].input);
        return f;
    }();
    return fields;
}

bool same_inputs(const Inputs& a, const Inputs& b) {
    for (double Inputs::*f : input_fields())
        if (a.*f != b.*f) return false;
    return true;
}

// The outputs Simulator::outputs sums over the string, each with its switch in OutputSums; bit i of a sum
// set is kSums[i]. A switch not listed here keeps its default (on): such an output is always computed.
struct SumOutput {
    double Outputs::*output;
    bool OutputSums::*flag;
};
constexpr SumOutput kSums[] = {
    {&Outputs::side_friction_torque, &OutputSums::side_friction_torque},
    {&Outputs::string_stuck_fraction, &OutputSums::string_stuck_fraction},
    {&Outputs::string_energy, &OutputSums::string_energy},
    {&Outputs::axial_energy, &OutputSums::axial_energy},
};

unsigned sum_bits(const VariableInfo& v) {
    for (unsigned i = 0; i < std::size(kSums); ++i)
        if (v.output == kSums[i].output) return 1u << i;
    return 0;
}

// Per value reference: whether it is a Real output, the byte offset of its Outputs field (Outputs is
// standard layout, doubles only) and its sum bit, so that a get of many outputs looks each one up once.
struct OutputSlot {
    bool output = false;
    std::size_t offset = 0;
    unsigned sum = 0;
};

std::size_t offset_of(double Outputs::*field) {
    static const Outputs probe{};
    return static_cast<std::size_t>(reinterpret_cast<const char*>(&(probe.*field)) -
                                    reinterpret_cast<const char*>(&probe));
}

double field_at(const Outputs& o, std::size_t offset) {
    return *reinterpret_cast<const double*>(reinterpret_cast<const char*>(&o) + offset);
}

const std::vector<OutputSlot>& output_slots() {
    static const std::vector<OutputSlot> slots = [] {
        std::vector<OutputSlot> t;
        for (std::size_t i = 0; i < variable_count(); ++i) {
            const VariableInfo& v = variable_table()[i];
            if (v.causality != Causality::Output || v.type != VarType::Real) continue;
            const std::uint32_t vr = value_reference(i);
            if (t.size() <= vr) t.resize(vr + 1);
            t[vr] = {true, offset_of(v.output), sum_bits(v)};
        }
        return t;
    }();
    return slots;
}

OutputSums to_sums(unsigned bits) {
    OutputSums s;
    for (unsigned i = 0; i < std::size(kSums); ++i) s.*kSums[i].flag = (bits >> i) & 1u;
    return s;
}

bool same_sections(const std::vector<Section>& a, const std::vector<Section>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Section &x = a[i], &y = b[i];
        if (x.name != y.name || x.length != y.length || x.outer_diameter != y.outer_diameter ||
            x.inner_diameter != y.inner_diameter || x.density != y.density || x.shear_modulus != y.shear_modulus ||
            x.youngs_modulus != y.youngs_modulus || x.linear_mass != y.linear_mass ||
            x.contact_diameter != y.contact_diameter)
            return false;
    }
    return true;
}

bool same_well(const WellDescription& a, const WellDescription& b) {
    if (a.survey.size() != b.survey.size() || a.intervals.size() != b.intervals.size()) return false;
    for (std::size_t i = 0; i < a.survey.size(); ++i) {
        const SurveyStation &x = a.survey[i], &y = b.survey[i];
        if (x.md != y.md || x.inclination != y.inclination || x.azimuth != y.azimuth) return false;
    }
    for (std::size_t i = 0; i < a.intervals.size(); ++i) {
        const HoleInterval &x = a.intervals[i], &y = b.intervals[i];
        if (x.top != y.top || x.bottom != y.bottom || x.diameter != y.diameter ||
            x.static_friction != y.static_friction || x.dynamic_friction != y.dynamic_friction || x.name != y.name)
            return false;
    }
    return true;
}

bool same_parameters(const Parameters& a, const Parameters& b) {
    for (std::size_t i = 0; i < variable_count(); ++i) {
        const VariableInfo& v = variable_table()[i];
        if (v.causality == Causality::Parameter && get_parameter(a, v) != get_parameter(b, v)) return false;
    }
    return same_sections(a.sections, b.sections) && a.side_friction_profile.depth == b.side_friction_profile.depth &&
           a.side_friction_profile.static_torque == b.side_friction_profile.static_torque &&
           a.side_friction_profile.dynamic_torque == b.side_friction_profile.dynamic_torque && same_well(a.well, b.well);
}

// Little-endian, the same bytes on every host (drillstring/bytes.hpp).
using Writer = ByteWriter;
using Reader = ByteReader;

// Format 5: the checked framing of fmi/instance_base.hpp (length, checksum, model identifier); since 4 with
// the tally keys of the sections and the well (survey and hole intervals); since 5 with the inputs step n's
// outputs are those of.
constexpr StateFormat kStateFormat{"DSFMUST", 5, kModelIdentifier};

// The inputs of the variable table in its order, each checked as setting it checks it.
void write_inputs(Writer& w, const Inputs& in) {
    for (double Inputs::*f : input_fields()) w.f64(in.*f);
}

Inputs read_inputs(Reader& r) {
    Inputs in;
    for (std::size_t i = 0; i < variable_count(); ++i) {
        const VariableInfo& v = variable_table()[i];
        if (v.causality == Causality::Input) set_input(in, v, r.f64());
    }
    return in;
}

std::size_t parameter_count() {
    std::size_t n = 0;
    for (std::size_t i = 0; i < variable_count(); ++i)
        if (variable_table()[i].causality == Causality::Parameter) ++n;
    return n;
}

void write_parameters(Writer& w, const Parameters& p) {
    w.u32(static_cast<std::uint32_t>(parameter_count()));
    for (std::size_t i = 0; i < variable_count(); ++i) {
        const VariableInfo& v = variable_table()[i];
        if (v.causality == Causality::Parameter) w.f64(get_parameter(p, v));
    }
    w.u64(p.sections.size());
    for (const Section& s : p.sections) {
        w.str(s.name);
        for (double x : {s.length, s.outer_diameter, s.inner_diameter, s.density, s.shear_modulus, s.youngs_modulus,
                         s.linear_mass, s.contact_diameter})
            w.f64(x);
    }
    w.vec(p.side_friction_profile.depth);
    w.vec(p.side_friction_profile.static_torque);
    w.vec(p.side_friction_profile.dynamic_torque);
    w.u64(p.well.survey.size());
    for (const SurveyStation& st : p.well.survey)
        for (double x : {st.md, st.inclination, st.azimuth}) w.f64(x);
    w.u64(p.well.intervals.size());
    for (const HoleInterval& h : p.well.intervals) {
        w.str(h.name);
        for (double x : {h.top, h.bottom, h.diameter, h.static_friction, h.dynamic_friction}) w.f64(x);
    }
}

Parameters read_parameters(Reader& r) {
    Parameters p;
    if (r.u32() != parameter_count()) throw StateError("the serialized FMU state has another parameter table");
    for (std::size_t i = 0; i < variable_count(); ++i) {
        const VariableInfo& v = variable_table()[i];
        if (v.causality == Causality::Parameter) set_parameter(p, v, r.f64());
    }
    const std::uint64_t n = r.u64();
    if (n > r.left / 72) throw StateError("the serialized FMU state is truncated");
    for (std::uint64_t i = 0; i < n; ++i) {
        Section s;
        s.name = r.str();
        s.length = r.f64();
        s.outer_diameter = r.f64();
        s.inner_diameter = r.f64();
        s.density = r.f64();
        s.shear_modulus = r.f64();
        s.youngs_modulus = r.f64();
        s.linear_mass = r.f64();
        s.contact_diameter = r.f64();
        p.sections.push_back(std::move(s));
    }
    p.side_friction_profile.depth = r.vec();
    p.side_friction_profile.static_torque = r.vec();
    p.side_friction_profile.dynamic_torque = r.vec();
    const std::uint64_t stations = r.u64();
    if (stations > r.left / 24) throw StateError("the serialized FMU state is truncated");
    for (std::uint64_t i = 0; i < stations; ++i) {
        SurveyStation st;
        st.md = r.f64();
        st.inclination = r.f64();
        st.azimuth = r.f64();
        p.well.survey.push_back(st);
    }
    const std::uint64_t intervals = r.u64();
    if (intervals > r.left / 48) throw StateError("the serialized FMU state is truncated");
    for (std::uint64_t i = 0; i < intervals; ++i) {
        HoleInterval h;
        h.name = r.str();
        h.top = r.f64();
        h.bottom = r.f64();
        h.diameter = r.f64();
        h.static_friction = r.f64();
        h.dynamic_friction = r.f64();
        p.well.intervals.push_back(std::move(h));
    }
    return p;
}

}  // namespace

std::string VariableRef::name() const {
    switch (kind) {
        case Kind::Time: return "time";
        case Kind::Core: return core->name;
        case Kind::Extra: return extra->name;
    }
    return "?";
}

// Everything needed to continue exactly where the state was taken.
struct Instance::Snapshot {
    Mode mode = Mode::Instantiated;
    Parameters params;
    std::string case_file;
    Inputs inputs;
    double start_time = 0.0;
    bool stop_defined = false;
    double stop_time = 0.0;
    bool has_sim = false;
    Parameters sim_params;  // the parameters the simulator was built with (case geometry applied)
    std::uint64_t grid_key = 0;
    State core;
    Inputs lo_inputs;  // the inputs step n was stepped with (its outputs')
    double remainder = 0.0;
};

void Instance::free_state(Snapshot* s) { delete s; }
void Instance::replace_state(Snapshot& dst, SnapshotPtr src) { dst = std::move(*src); }
void Instance::SnapshotDeleter::operator()(Snapshot* s) const { delete s; }

Instance::Instance(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on,
                   LogSink sink)
    : InstanceBase(fmi_version, std::move(instance_name), std::move(resource_dir), logging_on, std::move(sink)) {}

// --- life cycle ----------------------------------------------------------------------------------------
void Instance::setup_experiment(double start_time, bool stop_defined, double stop_time) {
    set_experiment(start_time, stop_defined, stop_time);
    trial_.reset();
}

std::string Instance::resolve_case_file() const {
    std::string path = case_file_;
    if (path.rfind("file:", 0) == 0) {
        throw FmuError("case.file: give a path, not a URI ('" + path + "')");
    }
    if (is_absolute_path(path)) return path;
    if (resource_dir_.empty())
        throw FmuError("case.file: the relative path '" + path +
                       "' needs the FMU's resources location, which the importer did not give (NULL); use an "
                       "absolute path");
    return resource_dir_ + path;
}

Parameters Instance::effective_parameters() const {
    Parameters p = params_;
    if (case_file_.empty()) return p;
    const std::string path = resolve_case_file();
    CaseGeometry g;
    try {
        g = read_case_geometry(path, params_);
    } catch (const CaseFileError& e) {
        throw FmuError(std::string("case.file: ") + e.what());
    }
    if (!g.sections.empty()) p.sections = std::move(g.sections);
    if (!g.side_friction_profile.empty()) p.side_friction_profile = std::move(g.side_friction_profile);
    if (!g.well.empty()) p.well = std::move(g.well);
    if (logging(kLogEvents)) {
        std::ostringstream os;
        os << "case.file '" << path << "': " << p.sections.size() << " section(s)";
        for (const Section& s : p.sections) os << " [" << s.name << " " << s.length << " m]";
        if (!p.side_friction_profile.empty())
            os << ", side-friction profile of " << p.side_friction_profile.depth.size() << " points";
        if (!p.well.empty())
            os << ", well survey of " << p.well.survey.size() << " stations to " << p.well.survey.back().md
               << " m MD with " << p.well.intervals.size() << " hole interval(s)";
        if (!g.ignored_tables.empty()) {
            os << "; ignored (the FMU takes parameters and inputs from its variables):";
            for (const std::string& t : g.ignored_tables) os << " [" << t << "]";
        }
        log(kLogEvents, Status::OK, os.str());
    }
    return p;
}

std::unique_ptr<Simulator> Instance::build_simulator() const {
    Parameters p = effective_parameters();
    std::unique_ptr<Simulator> sim;
    try {
        sim = std::make_unique<Simulator>(std::move(p), start_time_);
    } catch (const ParameterError& e) {
        // A bad value that came from the case file: say so, with the file.
        const std::string& n = e.name();
        if (!case_file_.empty() && (n.rfind("sections[", 0) == 0 || n.rfind("side_friction.profile", 0) == 0 ||
                                   n.rfind("well", 0) == 0))
            throw FmuError("case.file '" + resolve_case_file() + "': " + e.what());
        throw;
    }
    sim->set_inputs(inputs_);
    return sim;
}

void Instance::exit_initialization() {
    std::unique_ptr<Simulator> sim = trial_ ? std::move(trial_) : build_simulator();
    sim->set_inputs(inputs_);
    sim_ = std::move(sim);
    lo_inputs_ = inputs_;
    ahead_.reset();
    held_.reset();
    ahead_valid_ = false;
    set_remainder(0.0);
    invalidate_outputs();
    mode_ = Mode::Step;
    if (logging(kLogEvents)) {
        std::ostringstream os;
        os.precision(10);
        os << "initialised: " << sim_->grid().segments << " cells, dt = " << sim_->dt() << " s, start time "
           << start_time_;
        if (stop_defined_) os << ", stop time " << stop_time_;
        log(kLogEvents, Status::OK, os.str());
    }
}

void Instance::do_step(double t, double h) {
    if (!std::isfinite(t)) throw FmuError("currentCommunicationPoint must be finite, got " + g17(t));
    if (!std::isfinite(h) || !(h > 0.0))
        throw FmuError("communicationStepSize must be finite and > 0, got " + g17(h));
    const double dt = sim_->dt();
    const double now = time();
    const double tol = 1e-6 * dt + 1e-10 * std::fabs(now);
    if (std::fabs(t - now) > tol)
        throw FmuError("currentCommunicationPoint = " + g17(t) + " does not match the FMU's time " + g17(now) +
                       " (the end of the previous step)");
    if (stop_defined_ && now + h > stop_time_ + tol)
        throw FmuError("a step of " + g17(h) + " s from " + g17(now) + " passes the stop time " + g17(stop_time_));
    // The inputs of this communication step are held over every internal step that ends in it, and the
    // look-ahead (next step) is computed with them too.
    // (Compared only when something may have set them: a master stepping with fixed inputs skips it.)
    if (inputs_may_differ_ && !same_inputs(sim_->inputs(), inputs_)) {
        sim_->set_inputs(inputs_);
        ahead_valid_ = false;
        hi_out().valid = false;  // step n's outputs keep lo_inputs_
    }
    inputs_may_differ_ = false;
    // Internal steps ending at or before the new communication point.
    double r = remainder_ + h;
    const double q = std::floor(r / dt + 1e-9);
    // The core's work limit (limits.hpp): a step from a flipped bit or an absurd size is refused at once.
    if (!sim_->work_within_limits(q)) sim_->check_work("communicationStepSize = " + g17(h), q);
    r -= q * dt;
    std::int64_t k = static_cast<std::int64_t>(q);
    if (k > 0) {
        if (ahead_valid_) {
            // The look-ahead is exactly the next step with these inputs: take it instead of recomputing it.
            std::swap(sim_, ahead_);
            lo_at_ ^= 1u;
            hi_out().valid = false;
            ahead_valid_ = false;
            --k;
        }
        if (k > 0) {
            sim_->step(k);
            invalidate_outputs();
            ahead_valid_ = false;
        }
        lo_inputs_ = inputs_;
    }
    set_remainder(r);
}

void Instance::set_remainder(double r) {
    remainder_ = r;
    fraction_ = sim_ ? r / sim_->dt() : 0.0;
}

void Instance::reset() {
    mode_ = Mode::Instantiated;
    params_ = Parameters{};
    case_file_.clear();
    inputs_ = Inputs{};
    inputs_may_differ_ = true;
    start_time_ = 0.0;
    stop_defined_ = false;
    stop_time_ = 0.0;
    sim_.reset();
    lo_inputs_ = Inputs{};
    ahead_.reset();
    held_.reset();
    ahead_valid_ = false;
    trial_.reset();
    set_remainder(0.0);
    invalidate_outputs();
    read_sums_ = 0;
}

double Instance::time() const {
    if (!sim_) return start_time_;
    return sim_->time() + remainder_;
}

// --- values --------------------------------------------------------------------------------------------
VariableRef Instance::lookup(std::uint32_t vr) const {
    if (vr == kTimeValueReference && fmi_version_ >= 3) return {VariableRef::Kind::Time, nullptr, nullptr};
    if (const VariableInfo* v = find_variable(vr)) return {VariableRef::Kind::Core, v, nullptr};
    if (const ExtraVariable* e = find_extra_variable(vr)) return {VariableRef::Kind::Extra, nullptr, e};
    throw FmuError("unknown value reference " + std::to_string(vr));
}

namespace {
std::string describe(const VariableRef& r, std::uint32_t vr) {
    return "value reference " + std::to_string(vr) + " (" + r.name() + ")";
}
}  // namespace

void Instance::check_parameter_settable(const std::string& name) const {
    if (mode_ != Mode::Instantiated && mode_ != Mode::Initialization)
        throw FmuError(name + " is a fixed parameter: it can be set only before exitInitializationMode (now in " +
                       to_string(mode_) + ")");
}

void Instance::check_input_settable(const std::string& name) const {
    if (mode_ != Mode::Instantiated && mode_ != Mode::Initialization && mode_ != Mode::Step)
        throw FmuError(name + " cannot be set in " + std::string(to_string(mode_)));
}

const Simulator& Instance::output_simulator() const {
    if (sim_) return *sim_;
    if (mode_ == Mode::Instantiated)
        throw FmuError("outputs are computed from initialization mode on (enterInitializationMode first)");
    if (!trial_) trial_ = build_simulator();
    return *trial_;
}

void Instance::invalidate_outputs() const {
    lo_out().valid = hi_out().valid = false;
}

// `out` computed from `sim` with the sums read so far; outputs it had already stay as they were.
void Instance::complete(StepOutputs& out, const Simulator& sim) const {
    const Outputs fresh = sim.outputs(to_sums(read_sums_));
    if (out.valid) {
        for (unsigned i = 0; i < std::size(kSums); ++i)
            if ((read_sums_ & ~out.sums) >> i & 1u) out.values.*kSums[i].output = fresh.*kSums[i].output;
    } else {
        out.values = fresh;
        out.valid = true;
    }
    out.sums = read_sums_;
}

const Outputs& Instance::compute_lo(unsigned sums) const {
    read_sums_ |= sums;
    if (same_inputs(lo_inputs_, sim_->inputs())) {
        complete(lo_out(), *sim_);
    } else {
        // A doStep without an internal step has given the simulator new inputs (for the look-ahead): step n's
        // outputs stay those of the inputs it was stepped with, whenever they are first computed.
        if (held_) {
            held_->copy_state_from(*sim_);  // a state of this instance's own: no checks needed
        } else {
            held_ = std::make_unique<Simulator>(*sim_);
        }
        held_->set_inputs(lo_inputs_);
        complete(lo_out(), *held_);
    }
    return lo_out().values;
}

const Outputs& Instance::compute_hi(unsigned sums) const {
    read_sums_ |= sums;
    if (!ahead_valid_) {
        if (ahead_) {
            ahead_->copy_state_from(*sim_);  // a state of this instance's own: no checks needed
        } else {
            ahead_ = std::make_unique<Simulator>(*sim_);
        }
        ahead_->step();
        ahead_valid_ = true;
    }
    complete(hi_out(), *ahead_);  // hi is dropped whenever ahead_ is
    return hi_out().values;
}

inline const Outputs& Instance::lo(unsigned sums) const {
    return lo_out().valid && !(sums & ~lo_out().sums) ? lo_out().values : compute_lo(sums);
}

inline const Outputs& Instance::hi(unsigned sums) const {
    return hi_out().valid && !(sums & ~hi_out().sums) ? hi_out().values : compute_hi(sums);
}

inline double Instance::output_value(const VariableInfo& v) const {
    if (!sim_) return get_output(output_simulator().outputs(), v);
    const unsigned sums = sum_bits(v);
    const double a = lo(sums).*v.output;
    if (fraction_ < 1e-9) return a;
    const double b = hi(sums).*v.output;
    return a + fraction_ * (b - a);
}

double Instance::get_float(std::uint32_t vr) const {
    // An output, read at every communication point: straight to its value (find_variable is null for the
    // time's 0; get_any_float would find the same variable).
    if (const VariableInfo* v = find_variable(vr); v && v->causality == Causality::Output && v->type == VarType::Real)
        return output_value(*v);
    return get_any_float(vr);
}

void Instance::get_floats(const std::uint32_t* vr, std::size_t n, double* values) const {
    const std::vector<OutputSlot>& table = output_slots();
    const OutputSlot* slots = table.data();
    const std::size_t count = table.size();
    if (!sim_) {
        for (std::size_t k = 0; k < n; ++k) values[k] = get_float(vr[k]);
        return;
    }
    // Steps n and n + 1's outputs once, with every sum asked for here; then each output interpolated
    // between them (output_value's operations).
    unsigned sums = 0;
    bool outputs_only = true;
    for (std::size_t k = 0; k < n; ++k) {  // branch-free but for an unknown reference (a slot not an output: sum 0)
        const std::uint32_t r = vr[k];
        if (r >= count) {
            outputs_only = false;
            continue;
        }
        sums |= slots[r].sum;
        outputs_only &= slots[r].output;
    }
    const Outputs& a = lo(sums);
    const bool between = fraction_ >= 1e-9;
    const Outputs& b = between ? hi(sums) : a;  // leaves lo as it is
    const double f = fraction_;
    auto value = [&](const OutputSlot& slot) {
        const double x = field_at(a, slot.offset);
        return between ? x + f * (field_at(b, slot.offset) - x) : x;
    };
    if (outputs_only) {  // the usual get: one loop per case, with no call or branch in it
        const Outputs* pa = &a;
        const Outputs* pb = &b;
        if (between) {
            for (std::size_t k = 0; k < n; ++k) {
                const std::size_t at = slots[vr[k]].offset;
                const double x = field_at(*pa, at);
                values[k] = x + f * (field_at(*pb, at) - x);
            }
        } else {
            for (std::size_t k = 0; k < n; ++k) values[k] = field_at(*pa, slots[vr[k]].offset);
        }
        return;
    }
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint32_t r = vr[k];
        values[k] = r < count && slots[r].output ? value(slots[r]) : get_float(r);
    }
}

double Instance::get_any_float(std::uint32_t vr) const {
    const VariableRef r = lookup(vr);
    if (r.kind == VariableRef::Kind::Time) return time();
    if (r.kind != VariableRef::Kind::Core || r.core->type != VarType::Real)
        throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    const VariableInfo& v = *r.core;
    switch (v.causality) {
        case Causality::Input: return get_input(inputs_, v);
        case Causality::Output: return output_value(v);
        case Causality::Parameter: return get_parameter(params_, v);
        case Causality::CalculatedParameter:
            if (mode_ == Mode::Instantiated)
                throw FmuError(std::string(v.name) + " is a calculated parameter, known from initialization mode on");
            return get_parameter(output_simulator().parameters(), v);
    }
    throw FmuError(describe(r, vr) + ": unknown causality");
}

std::int64_t Instance::get_integer(std::uint32_t vr) const {
    const VariableRef r = lookup(vr);
    if (r.kind != VariableRef::Kind::Core || r.core->type != VarType::Integer)
        throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable");
    const VariableInfo& v = *r.core;
    if (v.causality == Causality::Parameter) return static_cast<std::int64_t>(get_parameter(params_, v));
    if (v.causality == Causality::CalculatedParameter)
        return static_cast<std::int64_t>(get_parameter(output_simulator().parameters(), v));
    if (v.causality == Causality::Output) return static_cast<std::int64_t>(output_value(v));
    return static_cast<std::int64_t>(get_input(inputs_, v));
}

const std::string& Instance::get_string(std::uint32_t vr) const {
    const VariableRef r = lookup(vr);
    if (r.kind != VariableRef::Kind::Extra || r.extra->type != ExtraType::String)
        throw FmuError(describe(r, vr) + " is not a String variable");
    if (r.extra->value_reference == kCaseFileValueReference) return case_file_;
    throw FmuError(describe(r, vr) + ": no value");
}

void Instance::set_float(std::uint32_t vr, double x) {
    const VariableRef r = lookup(vr);
    if (r.kind == VariableRef::Kind::Time) throw FmuError("time is the independent variable: it cannot be set");
    if (r.kind != VariableRef::Kind::Core || r.core->type != VarType::Real)
        throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    const VariableInfo& v = *r.core;
    switch (v.causality) {
        case Causality::Input:
            check_input_settable(v.name);
            inputs_may_differ_ = true;
            set_input(inputs_, v, x);  // finite and in range, or ParameterError naming it
            return;
        case Causality::Parameter:
            check_parameter_settable(v.name);
            set_parameter(params_, v, x);  // range of this one value, or ParameterError naming it
            parameters_changed();
            return;
        case Causality::Output: throw FmuError(std::string(v.name) + " is an output: it cannot be set");
        case Causality::CalculatedParameter:
            throw FmuError(std::string(v.name) + " is a calculated parameter: it cannot be set");
    }
}

void Instance::set_integer(std::uint32_t vr, std::int64_t x) {
    const VariableRef r = lookup(vr);
    if (r.kind != VariableRef::Kind::Core || r.core->type != VarType::Integer)
        throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable");
    const VariableInfo& v = *r.core;
    if (v.causality == Causality::Parameter) {
        check_parameter_settable(v.name);
        set_parameter(params_, v, static_cast<double>(x));
        parameters_changed();
        return;
    }
    if (v.causality == Causality::Input) {
        check_input_settable(v.name);
        inputs_may_differ_ = true;
        set_input(inputs_, v, static_cast<double>(x));
        return;
    }
    throw FmuError(std::string(v.name) + " is an " + to_string(v.causality) + ": it cannot be set");
}

void Instance::set_string(std::uint32_t vr, const char* value) {
    const VariableRef r = lookup(vr);
    if (r.kind != VariableRef::Kind::Extra || r.extra->type != ExtraType::String)
        throw FmuError(describe(r, vr) + " is not a String variable");
    check_parameter_settable(r.extra->name);
    if (!value) throw FmuError(std::string(r.extra->name) + ": the value must not be NULL");
    case_file_ = value;
    parameters_changed();
}

// --- FMU state -----------------------------------------------------------------------------------------
Instance::SnapshotPtr Instance::get_state() const {
    SnapshotPtr s(new Snapshot());
    s->mode = mode_;
    s->params = params_;
    s->case_file = case_file_;
    s->inputs = inputs_;
    s->start_time = start_time_;
    s->stop_defined = stop_defined_;
    s->stop_time = stop_time_;
    s->has_sim = static_cast<bool>(sim_);
    if (sim_) {
        s->sim_params = sim_->parameters();
        s->grid_key = sim_->grid_key();
        s->core = sim_->state();
        s->lo_inputs = lo_inputs_;
        s->remainder = remainder_;
    }
    return s;
}

void Instance::set_state(const Snapshot& s) {
    if (s.has_sim) {
        if (!sim_ || !same_parameters(sim_->parameters(), s.sim_params)) {
            auto sim = std::make_unique<Simulator>(s.sim_params, s.core.start_time);
            if (sim->grid_key() != s.grid_key)
                throw StateError("the FMU state belongs to another grid (built from other parameters)");
            sim->set_state(s.core);
            sim_ = std::move(sim);
            ahead_.reset();
        } else {
            if (sim_->grid_key() != s.grid_key) throw StateError("the FMU state belongs to another grid");
            sim_->set_state(s.core);
        }
    } else {
        sim_.reset();
        ahead_.reset();
    }
    ahead_valid_ = false;
    held_.reset();
    trial_.reset();
    invalidate_outputs();
    lo_inputs_ = s.lo_inputs;
    mode_ = s.mode;
    params_ = s.params;
    case_file_ = s.case_file;
    inputs_ = s.inputs;
    inputs_may_differ_ = true;
    start_time_ = s.start_time;
    stop_defined_ = s.stop_defined;
    stop_time_ = s.stop_time;
    set_remainder(s.has_sim ? s.remainder : 0.0);
}

std::vector<std::uint8_t> Instance::serialize(const Snapshot& s) const {
    Writer w;
    write_parameters(w, s.params);
    w.str(s.case_file);
    write_inputs(w, s.inputs);
    w.f64(s.start_time);
    w.u8(s.stop_defined ? 1 : 0);
    w.f64(s.stop_time);
    w.u8(s.has_sim ? 1 : 0);
    if (s.has_sim) {
        write_parameters(w, s.sim_params);
        w.u64(s.grid_key);
        const std::vector<std::uint8_t> core = drillstring::serialize(s.core, s.grid_key);
        w.bytes(core.data(), core.size());
        write_inputs(w, s.lo_inputs);
        w.f64(s.remainder);
    }
    return frame_state(kStateFormat, instantiation_token(), s.mode, w.out);
}

// Every field is checked as the call that sets it checks it (parameters and inputs by their ranges, the
// experiment as setupExperiment does), the mode against whether there is a simulator, and the simulator's
// part by building it: its parameters, its grid, the core state against that grid, the time.
Instance::SnapshotPtr Instance::deserialize(const std::uint8_t* data, std::size_t size) const {
    FramedState framed = read_state_frame(data, size, kStateFormat, instantiation_token());
    Reader& r = framed.payload;
    SnapshotPtr s(new Snapshot());
    s->mode = framed.mode;
    s->params = read_parameters(r);
    s->case_file = r.str();
    s->inputs = read_inputs(r);
    s->start_time = r.f64();
    s->stop_defined = read_state_flag(r, "stopTimeDefined");
    s->stop_time = r.f64();
    check_state_experiment(s->start_time, s->stop_defined, s->stop_time);
    s->has_sim = read_state_flag(r, "the simulator flag");
    check_state_mode(s->mode, s->has_sim, "simulator");
    if (s->has_sim) {
        s->sim_params = read_parameters(r);
        s->grid_key = r.u64();
        const std::vector<std::uint8_t> core = r.bytes();
        s->core = drillstring::deserialize(core.data(), core.size(), s->grid_key);
        s->lo_inputs = read_inputs(r);
        s->remainder = r.f64();
        if (s->core.start_time != s->start_time)
            throw StateError("the serialized FMU state's simulator starts at " + g17(s->core.start_time) +
                             " but its experiment at " + g17(s->start_time));
        Simulator probe(s->sim_params, s->core.start_time);  // ParameterError naming a bad value
        if (probe.grid_key() != s->grid_key)
            throw StateError("the serialized FMU state's grid does not follow from its parameters");
        // doStep leaves the time past the last internal step in [0, dt), less a rounding of its floor().
        const double dt = probe.dt();
        if (!(s->remainder >= -1e-6 * dt && s->remainder < dt))
            throw StateError("the serialized FMU state has a time past its last internal step of " + g17(s->remainder) +
                             " s (must be in [0, dt = " + g17(dt) + "))");
        // The core state against its grid (Simulator::set_state: sizes, the step count, finite values, the bit
        // history, the inputs), each wrong field named.
        probe.set_state(s->core);
    }
    if (r.left != 0) throw StateError("the serialized FMU state has trailing bytes");
    return s;
}

}  // namespace drillstring::fmu
