// The TopDriveController's instantiation token (shared by the binaries and the modelDescription generator).
#include <cstdio>
#include <cstring>
#include <string>

#include "controller_instance.hpp"

namespace drillstring::fmu {
namespace {

std::string g17(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

struct Fnv {
    std::uint64_t h;
    void add(const char* s) {
        const std::size_t n = std::strlen(s) + 1;
        for (std::size_t i = 0; i < n; ++i) {
            h ^= static_cast<unsigned char>(s[i]);
            h *= 1099511628211ull;
        }
    }
    void add(double x) { add(g17(x).c_str()); }
};

const char* causality_name(ControllerCausality c) {
    switch (c) {
        case ControllerCausality::Parameter: return "parameter";
        case ControllerCausality::Input: return "input";
        case ControllerCausality::Output: return "output";
    }
    return "?";
}

}  // namespace

std::string controller_instantiation_token() {
    Fnv a{14695981039346656037ull}, b{0x6a09e667f3bcc908ull};
    for (Fnv* f : {&a, &b}) {
        f->add("drillstring-fmu");
        f->add(kControllerModelIdentifier);
        for (std::size_t i = 0; i < controller_variable_count(); ++i) {
            const ControllerVariable& v = controller_variables()[i];
            f->add(v.name);
            f->add(causality_name(v.causality));
            f->add(v.integer ? "Integer" : "Real");
            f->add(v.unit);
            f->add(v.start);
            f->add(v.min);
            f->add(v.max);
            f->add(v.min_inclusive ? "[" : "(");
        }
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "{%08llx-%04llx-%04llx-%04llx-%012llx}",
                  static_cast<unsigned long long>(a.h >> 32), static_cast<unsigned long long>((a.h >> 16) & 0xffff),
                  static_cast<unsigned long long>(a.h & 0xffff), static_cast<unsigned long long>(b.h >> 48),
                  static_cast<unsigned long long>(b.h & 0xffffffffffffull));
    return buf;
}

}  // namespace drillstring::fmu
