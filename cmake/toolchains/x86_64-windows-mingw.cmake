# Cross-compiles the FMU binaries for 64-bit Windows on Linux with Debian's mingw-w64
# (`apt-get install g++-mingw-w64-x86-64`). The posix-thread variant of the compiler is preferred (the
# C++ runtime's threads, std::mutex included, then work), the win32 one is taken when it is the only one;
# fmu/CMakeLists.txt links every runtime statically, so the DLL imports only Windows system DLLs.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR AMD64)
set(_ds_triple x86_64-w64-mingw32)
find_program(_ds_mingw_cxx NAMES ${_ds_triple}-g++-posix ${_ds_triple}-g++ REQUIRED)
find_program(_ds_mingw_cc NAMES ${_ds_triple}-gcc-posix ${_ds_triple}-gcc REQUIRED)
set(CMAKE_CXX_COMPILER ${_ds_mingw_cxx})
set(CMAKE_C_COMPILER ${_ds_mingw_cc})
find_program(CMAKE_RC_COMPILER NAMES ${_ds_triple}-windres)
set(CMAKE_FIND_ROOT_PATH /usr/${_ds_triple})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
