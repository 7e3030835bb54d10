# Writes the ctest cases of a test binary built on harness.hpp: one add_test per name that `--list` prints.
# Run by the build whenever the binary is relinked (see CMakeLists.txt):
#   cmake -D TEST_EXECUTABLE=<binary> -D PREFIX=<ctest name prefix> -D OUTPUT=<file for ctest> -P discover_cases.cmake
# Fails (and so fails the build) if the binary cannot list its cases, lists none, or lists a bad name.
foreach(_var TEST_EXECUTABLE OUTPUT)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "discover_cases.cmake: -D ${_var}=... is required")
  endif()
endforeach()

file(REMOVE "${OUTPUT}")  # on failure ctest then reports the binary as not built instead of old cases
execute_process(COMMAND "${TEST_EXECUTABLE}" --list
                OUTPUT_VARIABLE _out ERROR_VARIABLE _err RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --list failed (exit ${_rc}):\n${_out}${_err}")
endif()

string(REPLACE "\n" ";" _lines "${_out}")
set(_script "# Written by discover_cases.cmake from `${TEST_EXECUTABLE} --list` after the build; do not edit.\n")
set(_count 0)
foreach(_name IN LISTS _lines)
  string(STRIP "${_name}" _name)
  if(_name STREQUAL "")
    continue()
  endif()
  if(NOT _name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "${TEST_EXECUTABLE} --list printed '${_name}', which is not a TEST name")
  endif()
  string(APPEND _script "add_test([==[${PREFIX}${_name}]==] [==[${TEST_EXECUTABLE}]==] [==[${_name}]==])\n")
  math(EXPR _count "${_count} + 1")
endforeach()
if(_count EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --list printed no test cases")
endif()
file(WRITE "${OUTPUT}" "${_script}")
