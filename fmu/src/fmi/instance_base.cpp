#include "fmi/instance_base.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "drillstring/errors.hpp"
#include "drillstring/hash.hpp"

namespace drillstring::fmu {

const char* to_string(Mode m) {
    switch (m) {
        case Mode::Instantiated: return "Instantiated";
        case Mode::Initialization: return "Initialization Mode";
        case Mode::Step: return "Step Mode";
        case Mode::Terminated: return "Terminated";
        case Mode::Error: return "Error (after a failed call)";
    }
    return "?";
}

std::string g17(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

void check_experiment(double start_time, bool stop_defined, double stop_time) {
    if (!std::isfinite(start_time)) throw FmuError("startTime must be finite, got " + g17(start_time));
    if (stop_defined) {
        if (!std::isfinite(stop_time)) throw FmuError("stopTime must be finite, got " + g17(stop_time));
        if (stop_time < start_time)
            throw FmuError("stopTime = " + g17(stop_time) + " is before startTime = " + g17(start_time));
    }
}

InstanceLog::InstanceLog(bool logging_on, LogSink sink) : sink_(std::move(sink)) {
    for (int i = 0; i < kLogCategoryCount; ++i) on_[i] = logging_on || i == kLogStatusError;
}

void InstanceLog::log(int category, Status status, const std::string& message) const {
    if (!sink_ || !enabled(category)) return;
    try {
        sink_(status, log_category(category).name, message);
    } catch (...) {  // a throwing logger must not take the FMU down
    }
}

Status InstanceLog::set_debug_logging(bool on, std::size_t n, const char* const* categories) {
    if (n == 0) {
        for (bool& b : on_) b = on;
        return Status::OK;
    }
    if (!categories) throw FmuError("categories must not be NULL when nCategories > 0");
    Status status = Status::OK;
    for (std::size_t i = 0; i < n; ++i) {
        const char* c = categories[i];
        if (c && std::strcmp(c, "logAll") == 0) {
            for (bool& b : on_) b = on;
            continue;
        }
        const int k = find_log_category(c);
        if (k < 0) {
            std::string known;
            for (int j = 0; j < kLogCategoryCount; ++j) known += std::string(j ? ", " : "") + log_category(j).name;
            log(kLogStatusWarning, Status::Warning,
                std::string("SetDebugLogging: unknown log category '") + (c ? c : "(null)") +
                    "' ignored (categories: " + known + ", logAll)");
            status = Status::Warning;
            continue;
        }
        on_[k] = on;
    }
    return status;
}

InstanceBase::InstanceBase(int fmi_version, std::string instance_name, std::string resource_dir, bool logging_on,
                           LogSink sink)
    : fmi_version_(fmi_version), name_(std::move(instance_name)), resource_dir_(std::move(resource_dir)),
      log_(logging_on, std::move(sink)) {}

void InstanceBase::set_experiment(double start_time, bool stop_defined, double stop_time) {
    check_experiment(start_time, stop_defined, stop_time);
    start_time_ = start_time;
    stop_defined_ = stop_defined;
    stop_time_ = stop_defined ? stop_time : 0.0;
}

namespace {
constexpr std::size_t kChecksumBytes = 8;

std::uint64_t state_checksum(const std::uint8_t* head, std::size_t head_size, const std::uint8_t* payload,
                             std::size_t payload_size) {
    Fnv1a h{kFnvOffsetBasis};
    h.add(head, head_size);
    h.add(payload, payload_size);
    return h.h;
}
}  // namespace

std::vector<std::uint8_t> frame_state(const StateFormat& f, const std::string& token, Mode mode,
                                      const std::vector<std::uint8_t>& payload) {
    ByteWriter w;
    w.raw(reinterpret_cast<const std::uint8_t*>(f.magic), 8);
    w.u32(f.version);
    w.str(f.model);
    w.str(token);
    w.u32(static_cast<std::uint32_t>(mode));
    w.u64(payload.size());
    const std::size_t head = w.out.size();
    w.u64(state_checksum(w.out.data(), head, payload.data(), payload.size()));
    w.raw(payload.data(), payload.size());
    return std::move(w.out);
}

FramedState read_state_frame(const std::uint8_t* data, std::size_t size, const StateFormat& f,
                             const std::string& token) {
    ByteReader r{data, size, "the serialized FMU state"};
    if (!data || size < 8 || std::memcmp(data, f.magic, 8) != 0)
        throw StateError(std::string("not a serialized ") + f.model + " FMU state (bad magic bytes)");
    r.p += 8;
    r.left -= 8;
    const std::uint32_t version = r.u32();
    if (version != f.version)
        throw StateError("serialized FMU state format " + std::to_string(version) + " is not supported (expected " +
                         std::to_string(f.version) + ")");
    if (r.str() != f.model)
        throw StateError(std::string("the serialized FMU state is not one of model ") + f.model);
    if (r.str() != token)
        throw StateError("the serialized FMU state comes from another build of the FMU (instantiation token differs)");
    const std::uint32_t mode = r.u32();
    const std::uint64_t length = r.u64();
    const std::size_t head = size - r.left;
    const std::uint64_t checksum = r.u64();
    if (length > r.left)
        throw StateError("the serialized FMU state is truncated: " + std::to_string(r.left) +
                         " payload bytes where its header says " + std::to_string(length));
    if (length < r.left)
        throw StateError("the serialized FMU state has trailing bytes: " + std::to_string(r.left) +
                         " payload bytes where its header says " + std::to_string(length));
    if (checksum != state_checksum(data, head, r.p, r.left))
        throw StateError("the serialized FMU state fails its checksum (corrupted bytes)");
    bool known = false;
    for (Mode m : {Mode::Instantiated, Mode::Initialization, Mode::Step, Mode::Terminated})
        known = known || mode == static_cast<std::uint32_t>(m);
    if (!known)
        throw StateError("the serialized FMU state has mode " + std::to_string(mode) +
                         ", not one a state can be taken in (1 Instantiated, 2 Initialization, 4 Step, 8 Terminated)");
    r.what = "the payload of the serialized FMU state";
    return {static_cast<Mode>(mode), r};
}

void check_state_mode(Mode mode, bool built, const char* built_thing) {
    const bool needs = mode == Mode::Step || mode == Mode::Terminated;
    if (needs && !built)
        throw StateError(std::string("the serialized FMU state is in ") + to_string(mode) + " but has no " +
                         built_thing);
    if (!needs && built)
        throw StateError(std::string("the serialized FMU state is in ") + to_string(mode) + " but has a " +
                         built_thing + " (built only by exitInitializationMode)");
}

bool read_state_flag(ByteReader& r, const char* what) {
    const std::uint8_t b = r.u8();
    if (b > 1) throw StateError(std::string("the serialized FMU state has ") + what + " = " + std::to_string(b) +
                                " (a flag: 0 or 1)");
    return b == 1;
}

void check_state_experiment(double start_time, bool stop_defined, double stop_time) {
    try {
        check_experiment(start_time, stop_defined, stop_time);
    } catch (const FmuError& e) {
        throw StateError(std::string("the serialized FMU state has an invalid experiment: ") + e.what());
    }
}

}  // namespace drillstring::fmu
