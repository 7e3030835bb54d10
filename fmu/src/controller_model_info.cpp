// The TopDriveController's instantiation token (shared by the binaries and the modelDescription generator).
#include <cstdio>
#include <cstring>
#include <string>

#include "controller_instance.hpp"
#include "drillstring/hash.hpp"

namespace drillstring::fmu {
namespace {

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
    drillstring::Fnv1a a{drillstring::kFnvOffsetBasis}, b{0x6a09e667f3bcc908ull};
    for (drillstring::Fnv1a* f : {&a, &b}) {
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
    return drillstring::format_guid(a.h, b.h);
}

}  // namespace drillstring::fmu
