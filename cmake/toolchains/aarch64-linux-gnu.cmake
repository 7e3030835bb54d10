# Cross-compiles the FMU binaries for 64-bit ARM Linux (aarch64) on an x86-64 Linux machine with Debian's
# cross compiler (`apt-get install g++-aarch64-linux-gnu`); its sysroot is /usr/aarch64-linux-gnu, which
# is also what `qemu-aarch64 -L` runs the binaries with in the tests.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(_ds_triple aarch64-linux-gnu)
find_program(_ds_arm_cxx NAMES ${_ds_triple}-g++ REQUIRED)
find_program(_ds_arm_cc NAMES ${_ds_triple}-gcc REQUIRED)
set(CMAKE_CXX_COMPILER ${_ds_arm_cxx})
set(CMAKE_C_COMPILER ${_ds_arm_cc})
set(CMAKE_FIND_ROOT_PATH /usr/${_ds_triple})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
