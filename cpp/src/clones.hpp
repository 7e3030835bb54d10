// Run-time dispatch of hot loops (internal to the core). The loops are branch-free so the compiler
// vectorises them; on x86-64 (GCC or clang: Linux, Windows/mingw, zig) each is also compiled for AVX2 and
// AVX-512 and the best the CPU and the operating system support is chosen once, at the first call, through a
// function pointer (no ifunc, so it works in every binary format). The default build runs on any x86-64.
// Results are identical on every path: the core is compiled with -ffp-contract=off (no fused multiply-adds on
// some paths only), and square roots and divisions are correctly rounded on all of them. The environment
// variable DRILLSTRING_ISA (portable, avx2, avx512) selects a lower path, to check exactly that.
#pragma once
#include <cstdint>
#include <cstring>

#include "drillstring/cpu_features.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(DRILLSTRING_NO_DISPATCH)
#define DS_DISPATCH 1
#else
#define DS_DISPATCH 0
#endif

// A kernel body, inlined into each compiled variant.
#define DS_KERNEL static inline __attribute__((always_inline))

// DS_DISPATCHED(name, (parameters), (arguments)) defines `void name(parameters)`, which runs
// `name##_kernel(arguments)` compiled for the selected instruction set.
#if DS_DISPATCH
#define DS_DISPATCHED(name, params, args)                                                              \
    __attribute__((target("avx512f"))) void name##_avx512 params { name##_kernel args; }               \
    __attribute__((target("avx2"))) void name##_avx2 params { name##_kernel args; }                    \
    void name##_portable params { name##_kernel args; }                                                \
    void name params {                                                                                 \
        static void(*const chosen) params = ::drillstring::pick_for_isa(name##_avx512, name##_avx2, name##_portable); \
        chosen args;                                                                                   \
    }
#else
#define DS_DISPATCHED(name, params, args) \
    void name params { name##_kernel args; }
#endif

namespace drillstring {

// if_true or if_false by a bit mask, both arms computed: the select of a branch-free kernel. A `?:` would let the
// compiler move the arithmetic of one arm under a branch (it may not execute a trapping operation that the source
// executes conditionally), and the loop would not vectorise.
inline double pick(bool take, double if_true, double if_false) {
    std::uint64_t t, f;
    std::memcpy(&t, &if_true, sizeof t);
    std::memcpy(&f, &if_false, sizeof f);
    const std::uint64_t mask = 0 - static_cast<std::uint64_t>(take);
    t = (t & mask) | (f & ~mask);
    double out;
    std::memcpy(&out, &t, sizeof out);
    return out;
}

template <class F>
F pick_for_isa(F avx512, F avx2, F portable) {
    switch (selected_isa()) {
        case Isa::Avx512: return avx512;
        case Isa::Avx2: return avx2;
        default: return portable;
    }
}

}  // namespace drillstring
