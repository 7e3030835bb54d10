// The guard around every FMI call (api.cpp): the mode check against the call's row of call_modes.hpp,
// the exception barrier and the logging of the reason of every failure, and the tracing of calls.
// Generic over the model instance type: anything with mode(), set_mode(), logging() and log()
// (InstanceBase).
#pragma once
#include <cstdarg>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include "fmi/call_modes.hpp"
#include "fmi/instance_base.hpp"
#include "fmi/x87_precision.hpp"

namespace drillstring::fmu {

// Logs a call with its arguments under logCalls. Called through DS_TRACE, which tests the category
// first: a variadic function is never inlined, so the hot calls (doStep, get) would otherwise pay for the
// call and the spilling of their arguments with the logging off.
template <class Inst>
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3), noinline, cold))
#endif
void trace(const Inst& inst, const char* fmt, ...) {
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    inst.log(kLogCalls, Status::OK, buf);
}

// trace(inst, fmt, ...) when logCalls is on; the arguments are not evaluated otherwise.
#define DS_TRACE(inst, ...)                                                   \
    do {                                                                      \
        if ((inst).logging(::drillstring::fmu::kLogCalls))                    \
            ::drillstring::fmu::trace((inst), __VA_ARGS__);                   \
    } while (0)

// The one check of the state machine: whether `function` may be called in the instance's mode (`allowed`:
// its row of kCallModes). If not, logs "<function>: not allowed in <mode>" under logStatusError and puts
// the instance into Mode::Error; the call then returns Error.
template <class Inst>
bool check_mode(Inst& inst, const char* function, unsigned allowed) {
    if (mode_bit(inst.mode()) & allowed) return true;
    inst.log(kLogStatusError, Status::Error, std::string(function) + ": not allowed in " + to_string(inst.mode()));
    if (inst.mode() != Mode::Error) inst.set_mode(Mode::Error);
    return false;
}

// Runs `body(inst)` if the instance is in one of the `allowed` modes. Any failure (a wrong mode, an
// exception of any kind) is logged under logStatusError with the function's name and puts the instance
// into Mode::Error; nothing is thrown across the C boundary.
template <class Inst, class Body>
Status guarded(Inst* inst, const char* function, unsigned allowed, Body&& body) noexcept {
    if (!inst) return Status::Error;
    const X87PrecisionScope precision;  // the same bits whatever the importer's x87 control word (Windows)
    try {
        if (!check_mode(*inst, function, allowed)) return Status::Error;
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

}  // namespace drillstring::fmu
