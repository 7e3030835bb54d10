# The C++ unit tests. Every .cpp of this folder goes into core_tests; a TEST(name) in any of them registers
# itself (harness.hpp); and each registered case becomes the ctest case core.<name> by itself: whenever the
# binary is relinked, discover_cases.cmake asks it for its cases (core_tests --list) and writes the add_test
# calls that ctest reads. There is no list of files or cases to keep up to date.
file(GLOB _test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(core_tests ${_test_sources})
target_link_libraries(core_tests PRIVATE drillstring_core)

set(_cases_file ${CMAKE_CURRENT_BINARY_DIR}/core_tests_cases.cmake)
add_custom_command(OUTPUT ${_cases_file}
  COMMAND ${CMAKE_COMMAND} -D TEST_EXECUTABLE=$<TARGET_FILE:core_tests> -D PREFIX=core. -D OUTPUT=${_cases_file}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/discover_cases.cmake
  DEPENDS core_tests ${CMAKE_CURRENT_SOURCE_DIR}/discover_cases.cmake
  COMMENT "Registering the ctest cases of core_tests"
  VERBATIM)
add_custom_target(core_tests_cases ALL DEPENDS ${_cases_file})

# Read by ctest when it runs: the cases of the last build, or one failing case if core_tests was never built.
set(_include_file ${CMAKE_CURRENT_BINARY_DIR}/core_tests_include.cmake)
file(WRITE ${_include_file}
  "if(EXISTS [==[${_cases_file}]==])\n"
  "  include([==[${_cases_file}]==])\n"
  "else()\n"
  "  add_test(core.core_tests_not_built [==[${CMAKE_COMMAND}]==] -E false)\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_include_file})
