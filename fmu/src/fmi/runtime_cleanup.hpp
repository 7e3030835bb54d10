// Unloading the FMU frees what its statically linked C++ runtime allocated at load. GNU libstdc++ keeps an
// emergency pool for exceptions thrown when malloc fails (72,704 bytes on x86-64), allocated by a static
// constructor and never freed: in a shared runtime that is once per process, but with the runtime linked
// into the FMU it is once per dlopen, and each dlclose left it behind ("definitely lost" under valgrind,
// a growing process for an importer that loads the FMU per sweep point). __gnu_cxx::__freeres() is the
// runtime's own hook that frees the pool (valgrind calls it at exit for the process's runtime); the FMU
// calls it for its private copy when it is unloaded. Only where the runtime is the FMU's own
// (DS_FMU_STATIC_CXX_RUNTIME, set with -static-libstdc++ in fmu/CMakeLists.txt): in a runtime shared
// with the process the pool is the process's and must stay.
//
// Included once by each FMI version's exported source (fmi2.cpp, fmi3.cpp), the one file of each binary.
#pragma once

#if defined(DS_FMU_STATIC_CXX_RUNTIME) && defined(__GLIBCXX__)
namespace __gnu_cxx {
void __freeres() noexcept;  // libsupc++ (eh_alloc.cc): frees the emergency exception pool
}  // namespace __gnu_cxx

namespace {
__attribute__((destructor)) void drillstring_fmu_free_runtime_pool() { __gnu_cxx::__freeres(); }
}  // namespace
#endif
