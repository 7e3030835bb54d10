#include "drillstring/cpu_features.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "clones.hpp"

#if DS_DISPATCH
#include <cpuid.h>
#endif

namespace drillstring {

namespace {

#if DS_DISPATCH
// The register state the operating system saves on a context switch (XCR0): AVX needs the XMM and YMM
// halves (bits 1, 2), AVX-512 also the opmask and the upper ZMM registers (bits 5, 6, 7).
std::uint64_t saved_register_state() {
    std::uint32_t lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return (static_cast<std::uint64_t>(hi) << 32) | lo;
}
#endif

Isa supported_isa() {
#if DS_DISPATCH
    // CPUID read here, not through __builtin_cpu_supports: the compiler runtime of some toolchains (zig's)
    // answers "no" to every feature.
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return Isa::Portable;
    constexpr unsigned kOsxsave = 1u << 27, kAvx = 1u << 28;
    if ((c & kOsxsave) == 0 || (c & kAvx) == 0) return Isa::Portable;
    const std::uint64_t xcr0 = saved_register_state();
    if ((xcr0 & 0x6u) != 0x6u) return Isa::Portable;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return Isa::Portable;
    constexpr unsigned kAvx2 = 1u << 5, kAvx512f = 1u << 16;
    if ((b & kAvx512f) != 0 && (xcr0 & 0xe6u) == 0xe6u) return Isa::Avx512;
    if ((b & kAvx2) != 0) return Isa::Avx2;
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
