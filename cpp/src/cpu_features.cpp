#include "drillstring/cpu_features.hpp"

#include <cstdlib>
#include <cstring>

#include "clones.hpp"

namespace drillstring {

namespace {

Isa supported_isa() {
#if DS_DISPATCH
    // __builtin_cpu_supports also checks that the operating system saves the wide registers (XCR0).
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return Isa::Avx512;
    if (__builtin_cpu_supports("avx2")) return Isa::Avx2;
#endif
    return Isa::Portable;
}

Isa requested_isa(Isa supported) {
    const char* env = std::getenv("DRILLSTRING_ISA");
    if (!env || !*env) return supported;
    Isa wanted = supported;
    if (std::strcmp(env, "portable") == 0) wanted = Isa::Portable;
    else if (std::strcmp(env, "avx2") == 0) wanted = Isa::Avx2;
    else if (std::strcmp(env, "avx512") == 0) wanted = Isa::Avx512;
    return static_cast<int>(wanted) < static_cast<int>(supported) ? wanted : supported;
}

}  // namespace

Isa selected_isa() {
    static const Isa isa = requested_isa(supported_isa());
    return isa;
}

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::Avx512: return "avx512";
        case Isa::Avx2: return "avx2";
        default: return "portable";
    }
}

}  // namespace drillstring
