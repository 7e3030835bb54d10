// Pieces shared by the FMI 2 and FMI 3 glue: the call guard (state machine check, exception barrier,
// logging of the reason), the resource-location conversion and call tracing.
#pragma once
#include <cstdarg>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "fmi/instance_base.hpp"

// Every helper below is generic over the model instance type (Instance for DrillString, ControllerInstance
// and WobInstance for the small models): anything with mode(), set_mode(), logging() and log() (InstanceBase).
namespace drillstring::fmu::glue {

constexpr unsigned mask(Mode m) { return static_cast<unsigned>(m); }
inline constexpr unsigned kAnyMode = ~0u;

// Logs a call with its arguments under logCalls (formatted only when that category is on).
template <class Inst>
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
inline void trace(const Inst& inst, const char* fmt, ...) {
    if (!inst.logging(kLogCalls)) return;
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    inst.log(kLogCalls, Status::OK, buf);
}

// Runs `body(inst)` if the instance is in one of the `allowed` modes. Any failure (a wrong mode, an
// exception of any kind) is logged under logStatusError with the function's name and puts the instance
// into Mode::Error; nothing is thrown across the C boundary.
template <class Inst, class Body>
Status guarded(Inst* inst, const char* function, unsigned allowed, Body&& body) noexcept {
    if (!inst) return Status::Error;
    try {
        if (!(mask(inst->mode()) & allowed)) {
            inst->log(kLogStatusError, Status::Error,
                      std::string(function) + ": not allowed in " + to_string(inst->mode()));
            if (inst->mode() != Mode::Error) inst->set_mode(Mode::Error);
            return Status::Error;
        }
        const Status s = body(*inst);
        if (s >= Status::Error) inst->set_mode(Mode::Error);
        return s;
    } catch (const std::bad_alloc&) {
        inst->log(kLogStatusError, Status::Error, std::string(function) + ": out of memory");
    } catch (const std::exception& e) {
        inst->log(kLogStatusError, Status::Error, std::string(function) + ": " + e.what());
    } catch (...) {
        inst->log(kLogStatusError, Status::Error, std::string(function) + ": unknown error");
    }
    try {
        inst->set_mode(Mode::Error);
    } catch (...) {
    }
    return Status::Error;
}

// For functions the FMU does not support: logs why and returns Error.
template <class Inst>
inline Status unsupported(Inst* inst, const char* function, const char* why) noexcept {
    return guarded(inst, function, kAnyMode, [&](Inst& i) {
        i.log(kLogStatusError, Status::Error, std::string(function) + ": not supported: " + why);
        return Status::Error;
    });
}

}  // namespace drillstring::fmu::glue
