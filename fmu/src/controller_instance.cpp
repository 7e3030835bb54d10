#include "controller_instance.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "drillstring/bytes.hpp"
#include "drillstring/errors.hpp"

namespace drillstring::fmu {
namespace {

// Little-endian, the same bytes on every host (drillstring/bytes.hpp).
struct Reader : ByteReader {
    Reader(const std::uint8_t* data, std::size_t size) : ByteReader{data, size, "the serialized FMU state"} {}
    std::uint64_t u(int bytes) { return uint(bytes); }
};

constexpr char kMagic[8] = {'D', 'S', 'T', 'D', 'C', 'S', 'T', '\0'};
constexpr std::uint32_t kFormatVersion = 1;

}  // namespace

struct ControllerInstance::Snapshot {
    Mode mode = Mode::Instantiated;
    ControllerParameters params;
    double setpoint = 0.0, speed = 0.0, torque = 0.0;
    double start_time = 0.0;
    bool stop_defined = false;
    double stop_time = 0.0;
    double time = 0.0;
    bool has_ctrl = false;
    ControllerParameters ctrl_params;
    ControllerState ctrl_state;
};

void ControllerInstance::free_state(Snapshot* s) { delete s; }
void ControllerInstance::replace_state(Snapshot& dst, SnapshotPtr src) { dst = std::move(*src); }
void ControllerInstance::SnapshotDeleter::operator()(Snapshot* s) const { delete s; }

ControllerInstance::ControllerInstance(int fmi_version, std::string instance_name, std::string resource_dir,
                                       bool logging_on, LogSink sink)
    : fmi_version_(fmi_version), name_(std::move(instance_name)), resource_dir_(std::move(resource_dir)),
      log_(logging_on, std::move(sink)) {}

void ControllerInstance::setup_experiment(double start_time, bool stop_defined, double stop_time) {
    check_experiment(start_time, stop_defined, stop_time);
    start_time_ = start_time;
    stop_defined_ = stop_defined;
    stop_time_ = stop_defined ? stop_time : 0.0;
    time_ = start_time;
}

void ControllerInstance::enter_initialization() { mode_ = Mode::Initialization; }

void ControllerInstance::exit_initialization() {
    ctrl_ = std::make_unique<Controller>(params_);  // validates the combination, naming the parameter
    time_ = start_time_;
    mode_ = Mode::Step;
    if (logging(kLogEvents)) {
        std::ostringstream os;
        os.precision(10);
        const ControllerTuning& t = ctrl_->tuning();
        os << "initialised: controller.type " << params_.type << ", kp = " << t.kp << " N.m.s/rad, ki = " << t.ki
           << " N.m/rad, sample period " << params_.sample_period << " s, delay " << t.delay_samples << " samples";
        log(kLogEvents, Status::OK, os.str());
    }
}

void ControllerInstance::do_step(double t, double h) {
    if (!std::isfinite(t)) throw FmuError("currentCommunicationPoint must be finite, got " + g17(t));
    if (!std::isfinite(h) || !(h > 0.0))
        throw FmuError("communicationStepSize must be finite and > 0, got " + g17(h));
    const double tol = 1e-9 * params_.sample_period + 1e-10 * std::fabs(time_);
    if (std::fabs(t - time_) > tol)
        throw FmuError("currentCommunicationPoint = " + g17(t) + " does not match the FMU's time " + g17(time_) +
                       " (the end of the previous step)");
    if (stop_defined_ && t + h > stop_time_ + tol)
        throw FmuError("a step of " + g17(h) + " s from " + g17(t) + " passes the stop time " + g17(stop_time_));
    ctrl_->step(t, setpoint_, speed_, torque_);
    time_ = t + h;
}

void ControllerInstance::terminate() { mode_ = Mode::Terminated; }

void ControllerInstance::reset() {
    mode_ = Mode::Instantiated;
    params_ = ControllerParameters{};
    setpoint_ = speed_ = torque_ = 0.0;
    start_time_ = 0.0;
    stop_defined_ = false;
    stop_time_ = 0.0;
    time_ = 0.0;
    ctrl_.reset();
}

// --- values --------------------------------------------------------------------------------------------
ControllerInstance::Ref ControllerInstance::lookup(std::uint32_t vr) const {
    if (vr == kTimeValueReference && fmi_version_ >= 3) return {nullptr};
    if (vr >= 1 && vr <= controller_variable_count()) return {&controller_variables()[vr - 1]};
    throw FmuError("unknown value reference " + std::to_string(vr));
}

namespace {
std::string describe(const ControllerInstance::Ref& r, std::uint32_t vr) {
    return "value reference " + std::to_string(vr) + " (" + r.name() + ")";
}
}  // namespace

double ControllerInstance::output_value(const ControllerVariable& v) const {
    if (!ctrl_) return 0.0;  // nothing sampled before the first doStep
    if (std::strcmp(v.name, "motor_torque") == 0) return ctrl_->output();
    if (!ctrl_->state().started) return setpoint_;
    return ctrl_->state().speed_command;
}

double ControllerInstance::get_float(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    if (!r.v) return time();
    const ControllerVariable& v = *r.v;
    if (v.integer) throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    switch (v.causality) {
        case ControllerCausality::Parameter: return get_controller_parameter(params_, v);
        case ControllerCausality::Output:
            if (mode_ == Mode::Instantiated)
                throw FmuError("outputs are computed from initialization mode on (enterInitializationMode first)");
            return output_value(v);
        case ControllerCausality::Input:
            if (std::strcmp(v.name, "setpoint.speed") == 0) return setpoint_;
            if (std::strcmp(v.name, "measured.speed") == 0) return speed_;
            return torque_;
    }
    throw FmuError(describe(r, vr) + ": unknown causality");
}

std::int64_t ControllerInstance::get_integer(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    if (!r.v || !r.v->integer) throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable");
    return params_.type;
}

const std::string& ControllerInstance::get_string(std::uint32_t vr) const {
    const Ref r = lookup(vr);
    throw FmuError(describe(r, vr) + " is not a String variable (this FMU has none)");
}

void ControllerInstance::set_float(std::uint32_t vr, double x) {
    const Ref r = lookup(vr);
    if (!r.v) throw FmuError("time is the independent variable: it cannot be set");
    const ControllerVariable& v = *r.v;
    if (v.integer) throw FmuError(describe(r, vr) + " is not a " + float_type() + " variable");
    switch (v.causality) {
        case ControllerCausality::Output: throw FmuError(std::string(v.name) + " is an output: it cannot be set");
        case ControllerCausality::Parameter:
            if (mode_ != Mode::Instantiated && mode_ != Mode::Initialization)
                throw FmuError(std::string(v.name) +
                               " is a fixed parameter: it can be set only before exitInitializationMode (now in " +
                               to_string(mode_) + ")");
            set_controller_parameter(params_, v, x);
            return;
        case ControllerCausality::Input:
            if (!std::isfinite(x)) throw ParameterError(v.name, "must be finite, got " + g17(x));
            if (std::strcmp(v.name, "setpoint.speed") == 0) setpoint_ = x;
            else if (std::strcmp(v.name, "measured.speed") == 0) speed_ = x;
            else torque_ = x;
            return;
    }
}

void ControllerInstance::set_integer(std::uint32_t vr, std::int64_t x) {
    const Ref r = lookup(vr);
    if (!r.v || !r.v->integer) throw FmuError(describe(r, vr) + " is not an " + integer_type() + " variable");
    if (mode_ != Mode::Instantiated && mode_ != Mode::Initialization)
        throw FmuError(std::string(r.v->name) +
                       " is a fixed parameter: it can be set only before exitInitializationMode (now in " +
                       to_string(mode_) + ")");
    set_controller_parameter(params_, *r.v, static_cast<double>(x));
}

void ControllerInstance::set_string(std::uint32_t vr, const char* value) {
    (void)value;
    const Ref r = lookup(vr);
    throw FmuError(describe(r, vr) + " is not a String variable (this FMU has none)");
}

// --- FMU state -----------------------------------------------------------------------------------------
ControllerInstance::SnapshotPtr ControllerInstance::get_state() const {
    SnapshotPtr s(new Snapshot());
    s->mode = mode_;
    s->params = params_;
    s->setpoint = setpoint_;
    s->speed = speed_;
    s->torque = torque_;
    s->start_time = start_time_;
    s->stop_defined = stop_defined_;
    s->stop_time = stop_time_;
    s->time = time_;
    s->has_ctrl = static_cast<bool>(ctrl_);
    if (ctrl_) {
        s->ctrl_params = ctrl_->parameters();
        s->ctrl_state = ctrl_->state();
    }
    return s;
}

void ControllerInstance::set_state(const Snapshot& s) {
    if (s.has_ctrl) {
        auto c = std::make_unique<Controller>(s.ctrl_params);
        c->set_state(s.ctrl_state);
        ctrl_ = std::move(c);
    } else {
        ctrl_.reset();
    }
    mode_ = s.mode;
    params_ = s.params;
    setpoint_ = s.setpoint;
    speed_ = s.speed;
    torque_ = s.torque;
    start_time_ = s.start_time;
    stop_defined_ = s.stop_defined;
    stop_time_ = s.stop_time;
    time_ = s.time;
}

namespace {
void write_params(ByteWriter& o, const ControllerParameters& p) {
    o.u32(static_cast<std::uint32_t>(controller_variable_count()));
    for (std::size_t i = 0; i < controller_variable_count(); ++i) {
        const ControllerVariable& v = controller_variables()[i];
        if (v.causality == ControllerCausality::Parameter) o.f64(get_controller_parameter(p, v));
    }
}
ControllerParameters read_params(Reader& r) {
    if (r.u(4) != controller_variable_count())
        throw StateError("the serialized FMU state has another variable table");
    ControllerParameters p;
    for (std::size_t i = 0; i < controller_variable_count(); ++i) {
        const ControllerVariable& v = controller_variables()[i];
        if (v.causality == ControllerCausality::Parameter) set_controller_parameter(p, v, r.f64());
    }
    return p;
}
}  // namespace

std::vector<std::uint8_t> ControllerInstance::serialize(const Snapshot& s) const {
    ByteWriter o;
    o.raw(reinterpret_cast<const std::uint8_t*>(kMagic), 8);
    o.u32(kFormatVersion);
    const std::string token = controller_instantiation_token();
    o.str(token);
    o.u32(static_cast<std::uint32_t>(s.mode));
    write_params(o, s.params);
    for (double x : {s.setpoint, s.speed, s.torque, s.start_time}) o.f64(x);
    o.u8(s.stop_defined ? 1 : 0);
    o.f64(s.stop_time);
    o.f64(s.time);
    o.u8(s.has_ctrl ? 1 : 0);
    if (s.has_ctrl) {
        write_params(o, s.ctrl_params);
        o.bytes(drillstring::serialize(s.ctrl_state));
    }
    return std::move(o.out);
}

ControllerInstance::SnapshotPtr ControllerInstance::deserialize(const std::uint8_t* data, std::size_t size) const {
    if (!data || size < 8 || std::memcmp(data, kMagic, 8) != 0)
        throw StateError("not a serialized TopDriveController FMU state (bad magic bytes)");
    Reader r{data + 8, size - 8};
    const std::uint64_t version = r.u(4);
    if (version != kFormatVersion)
        throw StateError("serialized FMU state format " + std::to_string(version) + " is not supported (expected " +
                         std::to_string(kFormatVersion) + ")");
    const auto token = r.bytes();
    if (std::string(token.begin(), token.end()) != controller_instantiation_token())
        throw StateError("the serialized FMU state comes from another build of the FMU (instantiation token differs)");
    SnapshotPtr s(new Snapshot());
    const std::uint64_t mode = r.u(4);
    if (mode != static_cast<std::uint32_t>(Mode::Instantiated) && mode != static_cast<std::uint32_t>(Mode::Initialization) &&
        mode != static_cast<std::uint32_t>(Mode::Step) && mode != static_cast<std::uint32_t>(Mode::Terminated))
        throw StateError("the serialized FMU state has an invalid mode");
    s->mode = static_cast<Mode>(mode);
    s->params = read_params(r);
    s->setpoint = r.f64();
    s->speed = r.f64();
    s->torque = r.f64();
    s->start_time = r.f64();
    s->stop_defined = r.u(1) != 0;
    s->stop_time = r.f64();
    s->time = r.f64();
    s->has_ctrl = r.u(1) != 0;
    if (s->has_ctrl) {
        s->ctrl_params = read_params(r);
        const auto b = r.bytes();
        s->ctrl_state = deserialize_controller_state(b.data(), b.size());
        Controller check(s->ctrl_params);
        check.set_state(s->ctrl_state);  // the state fits these parameters (delay line)
    }
    if (!std::isfinite(s->time)) throw StateError("the serialized FMU state has an invalid time");
    if (r.left != 0) throw StateError("the serialized FMU state has trailing bytes");
    return s;
}

}  // namespace drillstring::fmu
