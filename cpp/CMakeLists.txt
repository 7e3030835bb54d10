# The physics core: no Python, no FMI.
add_library(drillstring_core STATIC
  src/grid.cpp
  src/parameters.cpp
  src/variables.cpp
  src/wave.cpp
  src/boundary.cpp
  src/simulator.cpp
  src/string_sums.cpp
  src/state.cpp
  src/run.cpp
  src/modes.cpp
  src/controllers.cpp
  src/axial.cpp
  src/wob_law.cpp
  src/autodriller.cpp
  src/coupled_friction.cpp
  src/table.cpp
  src/well.cpp
  src/well_friction.cpp
  src/torque_drag.cpp
  src/quantity.cpp
  src/limits.cpp
  src/state_checks.cpp
  src/cpu_features.cpp)
target_include_directories(drillstring_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The unit symbols of quantity.cpp ("5 in", "25 klbf"): generated from pint when the project is configured
# (generator/units_table.py; pint's factors, never a hand-kept list), re-generated when the generator or the
# package's unit definitions change. Needs a Python with pint: the build requirements have it.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(FATAL_ERROR "Python 3 with pint is needed to generate the unit table of the core "
                      "(cpp/generator/units_table.py): install Python 3 and `pip install pint`, or pass "
                      "-DPython3_EXECUTABLE=<a Python with pint>")
endif()
set(DRILLSTRING_UNITS_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated CACHE INTERNAL "Folder of unit_symbols.inc")
set(_units_inputs ${CMAKE_CURRENT_SOURCE_DIR}/generator/units_table.py
                  ${PROJECT_SOURCE_DIR}/python/drillstring/unit_definitions.py)
execute_process(
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/generator/units_table.py
          ${DRILLSTRING_UNITS_DIR}/unit_symbols.inc
  RESULT_VARIABLE _units_result ERROR_VARIABLE _units_error)
if(NOT _units_result EQUAL 0)
  message(FATAL_ERROR "Generating the unit table with ${Python3_EXECUTABLE} failed: ${_units_error}")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_units_inputs})
target_include_directories(drillstring_core PRIVATE ${DRILLSTRING_UNITS_DIR})
target_link_libraries(drillstring_core PUBLIC Eigen3::Eigen)
set_target_properties(drillstring_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(drillstring_core PRIVATE -Wall -Wextra -Wpedantic)
  # -O3 for the vectorised interior loop; no -march: the default build runs on any x86-64.
  target_compile_options(drillstring_core PRIVATE $<$<CONFIG:Release>:-O3>)
  # No fused multiply-adds: the vector paths chosen at run time (AVX-512, AVX2, SSE2) then give the same
  # bits, so results do not depend on the machine.
  target_compile_options(drillstring_core PRIVATE -ffp-contract=off)
  # Lets GCC turn the friction laws' comparisons into vector selects and vectorise square roots (results
  # unchanged: we never rely on floating-point traps or on errno from the math library).
  set_source_files_properties(src/wave.cpp src/coupled_friction.cpp src/well_friction.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-trapping-math;-fno-math-errno")
endif()

if(DRILLSTRING_BUILD_TESTS)
  add_subdirectory(tests)
endif()
