// The model instance of the small table-driven FMUs (TopDriveController: models/topdrive_controller,
// WobController: models/wob_controller): a thin adapter over one core object (the "law":
// drillstring::Controller, drillstring::WobLaw) and its variable table (drillstring/table.hpp), with the
// life cycle, strictness, logging and FMU state of the DrillString FMU's Instance, so the same FMI layer
// serves all (models/selected_model.hpp). Written once here; a model M says only what is its own:
//
//   Parameters, Law, LawState            the core's types (Law: parameters(), state(), built from Parameters)
//   kInputCount                          the table's inputs; the instance holds them in table order
//   kStateFormat                         magic, format version and name of its serialized FMU state
//   variables(), variable_count()        its table (value reference = index + 1; FMI 3: 0 is `time`)
//   token()                              its GUID / instantiationToken (table_instantiation_token)
//   make(params, start_time)             the law at exitInitializationMode (validates, naming the parameter)
//   restore(params, law_state)           a law in that state (StateError if it does not fit)
//   time_scale(params, step_size)        the time scale of the doStep time check (tolerance 1e-9 of it)
//   step(law, t, inputs)                 a doStep at t: the law takes its sample instants ≤ t with the inputs
//   output(law or nullptr, inputs, v)    an output's value (nullptr: initialization mode, nothing sampled)
//   describe(os, law, start_time)        the logEvents message of exitInitializationMode
//   serialize(law_state), deserialize(data, size)   the core's bytes of a law state
//
// Parameters are fixed (set before exitInitializationMode; each value's range is checked at the set,
// combinations by make() at exitInitializationMode), inputs are held over a communication step (finite, else
// Error naming the input). Time: doStep(t, h) first lets the law sample with the inputs set before the
// call, then the FMU's time becomes t + h; the outputs after doStep are the values to hold over [t, t + h).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "drillstring/bytes.hpp"
#include "drillstring/errors.hpp"
#include "drillstring/hash.hpp"
#include "drillstring/table.hpp"
#include "fmi/instance_base.hpp"

namespace drillstring::fmu {

// GUID / instantiationToken of a table-driven model: a hash of its identifier and of every row of its table.
template <class P>
std::string table_instantiation_token(const char* model_identifier, const TableVariable<P>* table, std::size_t count) {
    drillstring::Fnv1a a{drillstring::kFnvOffsetBasis}, b{0x6a09e667f3bcc908ull};
    for (drillstring::Fnv1a* f : {&a, &b}) {
        f->add("drillstring-fmu");
        f->add(model_identifier);
        for (std::size_t i = 0; i < count; ++i) {
            const TableVariable<P>& v = table[i];
            f->add(v.name);
            f->add(v.causality_name());
            f->add(v.type_name());
            f->add(v.unit);
            f->add(v.start);
            f->add(v.min);
            f->add(v.max);
            f->add(v.min_inclusive ? "[" : "(");
        }
    }
    return drillstring::format_guid(a.h, b.h);
}

template <class M>
class TableInstance : public InstanceBase {
public:
    using Parameters = typename M::Parameters;
    using Variable = TableVariable<Parameters>;
    using Causality = typename Variable::Causality;
    using Law = typename M::Law;
    using LawState = typename M::LawState;
    using Inputs = std::array<double, M::kInputCount>;  // in table order

    TableInstance(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on,
                  LogSink sink);

    // --- life cycle (enter_initialization, terminate: InstanceBase)
    void setup_experiment(double start_time, bool stop_defined, double stop_time);
    void exit_initialization();
    void do_step(double current_communication_point, double step_size);
    void reset();

    // --- values
    struct Ref {
        const Variable* v = nullptr;  // nullptr: FMI 3 time
        std::string name() const { return v ? v->name : "time"; }
    };
    Ref lookup(std::uint32_t value_reference) const;
    double get_float(std::uint32_t vr) const;
    void get_floats(const std::uint32_t* vr, std::size_t n, double* values) const;  // get_float of each
    std::int64_t get_integer(std::uint32_t vr) const;
    const std::string& get_string(std::uint32_t vr) const;
    void set_float(std::uint32_t vr, double value);
    void set_integer(std::uint32_t vr, std::int64_t value);
    void set_string(std::uint32_t vr, const char* value);

    double time() const { return time_; }

    // --- FMU state
    struct Snapshot {
        Mode mode = Mode::Instantiated;
        Parameters params;
        Inputs inputs{};
        double start_time = 0.0;
        bool stop_defined = false;
        double stop_time = 0.0;
        double time = 0.0;
        bool has_law = false;
        Parameters law_params;
        LawState law_state;
    };
    struct SnapshotDeleter {
        void operator()(Snapshot* s) const { delete s; }
    };
    using SnapshotPtr = std::unique_ptr<Snapshot, SnapshotDeleter>;
    SnapshotPtr get_state() const;
    void set_state(const Snapshot& s);
    std::vector<std::uint8_t> serialize(const Snapshot& s) const;
    SnapshotPtr deserialize(const std::uint8_t* data, std::size_t size) const;
    static void free_state(Snapshot* s) { delete s; }
    static void replace_state(Snapshot& dst, SnapshotPtr src) { dst = std::move(*src); }

private:
    static std::size_t input_index(const Variable& v);  // its place among the table's inputs
    static const char* none_if_no_integers();
    static std::string describe(const Ref& r, std::uint32_t vr) {
        return "value reference " + std::to_string(vr) + " (" + r.name() + ")";
    }
    double value(const Variable& v) const;  // a parameter's, an input's or an output's value
    void set_value(const Variable& v, double x);
    static void write_parameters(ByteWriter& w, const Parameters& p);
    static Parameters read_parameters(ByteReader& r);

    Parameters params_;
    Inputs inputs_{};
    double time_ = 0.0;
    std::unique_ptr<Law> law_;  // from exitInitializationMode on
};

// --- implementation ------------------------------------------------------------------------------------
template <class M>
TableInstance<M>::TableInstance(int fmi_version, std::string instance_name, std::string resource_dir,
                                bool logging_on, LogSink sink)
    : InstanceBase(fmi_version, std::move(instance_name), std::move(resource_dir), logging_on, std::move(sink)) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < M::variable_count(); ++i) n += M::variables()[i].causality == Causality::Input;
    if (n != M::kInputCount)
        throw FmuError(std::string(M::kStateFormat.model) + ": the variable table has " + std::to_string(n) +
                       " inputs, the model " + std::to_string(M::kInputCount));
}

template <class M>
std::size_t TableInstance<M>::input_index(const Variable& v) {
    std::size_t k = 0;
    for (const Variable* p = M::variables(); p != &v; ++p) k += p->causality == Causality::Input;
    return k;
}

template <class M>
const char* TableInstance<M>::none_if_no_integers() {
    for (std::size_t i = 0; i < M::variable_count(); ++i)
        if (M::variables()[i].integer) return "";
    return " (this FMU has none)";
}

template <class M>
void TableInstance<M>::setup_experiment(double start_time, bool stop_defined, double stop_time) {
    set_experiment(start_time, stop_defined, stop_time);
    time_ = start_time;
}

template <class M>
void TableInstance<M>::exit_initialization() {
    law_ = M::make(params_, start_time_);  // validates the combination, naming the parameter
    time_ = start_time_;
    mode_ = Mode::Step;
    if (logging(kLogEvents)) {
        std::ostringstream os;
        os.precision(10);
        os << "initialised: ";
        M::describe(os, *law_, start_time_);
        log(kLogEvents, Status::OK, os.str());
    }
}

template <class M>
void TableInstance<M>::do_step(double t, double h) {
    if (!std::isfinite(t)) throw FmuError("currentCommunicationPoint must be finite, got " + g17(t));
    if (!std::isfinite(h) || !(h > 0.0))
        throw FmuError("communicationStepSize must be finite and > 0, got " + g17(h));
    const double tol = 1e-9 * M::time_scale(params_, h) + 1e-10 * std::fabs(time_);
    if (std::fabs(t - time_) > tol)
        throw FmuError("currentCommunicationPoint = " + g17(t) + " does not match the FMU's time " + g17(time_) +
                       " (the end of the previous step)");
    if (stop_defined_ && t + h > stop_time_ + tol)
        throw FmuError("a step of " + g17(h) + " s from " + g17(t) + " passes the stop time " + g17(stop_time_));
    M::step(*law_, t, inputs_);
    time_ = t + h;
}

template <class M>
void TableInstance<M>::reset() {
    mode_ = Mode::Instantiated;
    params_ = Parameters{};
    inputs_.fill(0.0);
    start_time_ = 0.0;
    stop_defined_ = false;
    stop_time_ = 0.0;
    time_ = 0.0;
    law_.reset();
}

// --- values --------------------------------------------------------------------------------------------
template <class M>
typename TableInstance<M>::Ref TableInstance<M>::lookup(std::uint32_t vr) const {
    if (vr == kTimeValueReference && fmi_version_ >= 3) return {nullptr};
    if (vr >= 1 && vr <= M::variable_count()) return {&M::variables()[vr - 1]};
    throw FmuError("unknown value reference " + std::to_string(vr));
}

template <class M>
double TableInstance<M>::value(const Variable& v) const {
    switch (v.causality) {
        case Causality::Parameter: return table_get_parameter(params_, v);
        case Causality::Output:
            if (mode_ == Mode::Instantiated)
                throw FmuError("outputs are computed from initialization mode on (enterInitializationMode first)");
            return M::output(law_.get(), inputs_, v);
        case Causality::Input: return inputs_[input_index(v)];
    }
    throw FmuError(std::string(v.name) + ": unknown causality");
}

template <class M>
void TableInstance<M>::set_value(const Variable& v, double x) {
    switch (v.causality) {
        case Causality::Output: throw FmuError(std::string(v.name) + " is an output: it cannot be set");
        case Causality::Parameter:
            if (mode_ != Mode::Instantiated && mode_ != Mode::Initialization)
                throw FmuError(std::string(v.name) +
                               " is a fixed parameter: it can be set only before exitInitializationMode (now in " +
                               to_string(mode_) + ")");
            table_set_parameter(params_, v, x);  // this one value's range, or ParameterError naming it
            return;
        case Causality::Input:
            if (!std::isfinite(x)) throw ParameterError(v.name, "must be finite, got " + g17(x));
            inputs_[input_index(v)] = x;
            return;
    }
}

template <class M>
double TableInstance<M>::get_float(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    if (!r.v) return time();
    if (r.v->integer) throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    return value(*r.v);
}

template <class M>
void TableInstance<M>::get_floats(const std::uint32_t* vr, std::size_t n, double* values) const {
    for (std::size_t k = 0; k < n; ++k) values[k] = get_float(vr[k]);
}

template <class M>
std::int64_t TableInstance<M>::get_integer(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    if (!r.v || !r.v->integer)
        throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable" + none_if_no_integers());
    return static_cast<std::int64_t>(value(*r.v));
}

template <class M>
const std::string& TableInstance<M>::get_string(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    throw FmuError(describe(r, vr) + " is not a String variable (this FMU has none)");
}

template <class M>
void TableInstance<M>::set_float(std::uint32_t vr, double x) {
    const Ref r = lookup(vr);
    if (!r.v) throw FmuError("time is the independent variable: it cannot be set");
    if (r.v->integer) throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    set_value(*r.v, x);
}

template <class M>
void TableInstance<M>::set_integer(std::uint32_t vr, std::int64_t x) {
    const Ref r = lookup(vr);
    if (!r.v || !r.v->integer)
        throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable" + none_if_no_integers());
    set_value(*r.v, static_cast<double>(x));
}

template <class M>
void TableInstance<M>::set_string(std::uint32_t vr, const char* value) {
    (void)value;
    const Ref r = lookup(vr);
    throw FmuError(describe(r, vr) + " is not a String variable (this FMU has none)");
}

// --- FMU state -----------------------------------------------------------------------------------------
template <class M>
typename TableInstance<M>::SnapshotPtr TableInstance<M>::get_state() const {
    SnapshotPtr s(new Snapshot());
    s->mode = mode_;
    s->params = params_;
    s->inputs = inputs_;
    s->start_time = start_time_;
    s->stop_defined = stop_defined_;
    s->stop_time = stop_time_;
    s->time = time_;
    s->has_law = static_cast<bool>(law_);
    if (law_) {
        s->law_params = law_->parameters();
        s->law_state = law_->state();
    }
    return s;
}

template <class M>
void TableInstance<M>::set_state(const Snapshot& s) {
    if (s.has_law)
        law_ = M::restore(s.law_params, s.law_state);
    else
        law_.reset();
    mode_ = s.mode;
    params_ = s.params;
    inputs_ = s.inputs;
    start_time_ = s.start_time;
    stop_defined_ = s.stop_defined;
    stop_time_ = s.stop_time;
    time_ = s.time;
}

// Every parameter of the table in table order, after the table's length.
template <class M>
void TableInstance<M>::write_parameters(ByteWriter& w, const Parameters& p) {
    w.u32(static_cast<std::uint32_t>(M::variable_count()));
    for (std::size_t i = 0; i < M::variable_count(); ++i) {
        const Variable& v = M::variables()[i];
        if (v.causality == Causality::Parameter) w.f64(table_get_parameter(p, v));
    }
}

template <class M>
typename TableInstance<M>::Parameters TableInstance<M>::read_parameters(ByteReader& r) {
    if (r.u32() != M::variable_count()) throw StateError("the serialized FMU state has another variable table");
    Parameters p;
    for (std::size_t i = 0; i < M::variable_count(); ++i) {
        const Variable& v = M::variables()[i];
        if (v.causality == Causality::Parameter) table_set_parameter(p, v, r.f64());
    }
    return p;
}

// The framing (frame_state), the parameters, the inputs, the experiment and time, then the law's
// parameters and state if it was built.
template <class M>
std::vector<std::uint8_t> TableInstance<M>::serialize(const Snapshot& s) const {
    ByteWriter w;
    write_parameters(w, s.params);
    for (double x : s.inputs) w.f64(x);
    w.f64(s.start_time);
    w.u8(s.stop_defined ? 1 : 0);
    w.f64(s.stop_time);
    w.f64(s.time);
    w.u8(s.has_law ? 1 : 0);
    if (s.has_law) {
        write_parameters(w, s.law_params);
        w.bytes(M::serialize(s.law_state));
    }
    return frame_state(M::kStateFormat, M::token(), s.mode, w.out);
}

// Every field checked as the call that sets it checks it, the mode against whether the law is built, the
// time against the experiment, and the law's state by restoring it (M::restore refuses what does not fit).
template <class M>
typename TableInstance<M>::SnapshotPtr TableInstance<M>::deserialize(const std::uint8_t* data,
                                                                      std::size_t size) const {
    FramedState framed = read_state_frame(data, size, M::kStateFormat, M::token());
    ByteReader& r = framed.payload;
    SnapshotPtr s(new Snapshot());
    s->mode = framed.mode;
    s->params = read_parameters(r);
    for (double& x : s->inputs) x = r.f64();
    s->start_time = r.f64();
    s->stop_defined = read_state_flag(r, "stopTimeDefined");
    s->stop_time = r.f64();
    s->time = r.f64();
    check_state_experiment(s->start_time, s->stop_defined, s->stop_time);
    s->has_law = read_state_flag(r, "the control-law flag");
    check_state_mode(s->mode, s->has_law, "control law");
    if (s->has_law) {
        s->law_params = read_parameters(r);
        const auto b = r.bytes();
        s->law_state = M::deserialize(b.data(), b.size());
        M::restore(s->law_params, s->law_state);  // the state fits these parameters
    }
    bool finite = std::isfinite(s->time);
    for (double x : s->inputs) finite = finite && std::isfinite(x);
    if (!finite) throw StateError("the serialized FMU state has an invalid time or input");
    if (s->time < s->start_time || (s->stop_defined && s->time > s->stop_time + 1e-6 * (1.0 + std::fabs(s->stop_time))))
        throw StateError("the serialized FMU state's time " + g17(s->time) + " is outside its experiment [" +
                         g17(s->start_time) + ", " + (s->stop_defined ? g17(s->stop_time) : std::string("open")) + "]");
    if (!s->has_law && s->time != s->start_time)
        throw StateError("the serialized FMU state's time " + g17(s->time) + " is not its start time " +
                         g17(s->start_time) + " before exitInitializationMode");
    if (r.left != 0) throw StateError("the serialized FMU state has trailing bytes");
    return s;
}

}  // namespace drillstring::fmu
