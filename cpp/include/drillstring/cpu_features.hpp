// The vector instruction set the core's hot loops run with (cpp/src/clones.hpp).
#pragma once

namespace drillstring {

enum class Isa : int { Portable = 0, Avx2 = 1, Avx512 = 2 };

// The best the CPU and the operating system support (Portable off x86-64 or in a build without dispatch),
// lowered by the environment variable DRILLSTRING_ISA = portable | avx2 | avx512 if set (a request above what
// the machine supports gives what it supports). Fixed at the first call.
Isa selected_isa();
const char* isa_name(Isa isa);

}  // namespace drillstring
