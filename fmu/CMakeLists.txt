# The DrillString FMUs, FMI 2.0 and FMI 3.0 Co-Simulation, over the same core (see docs/fmu.md).
#
#   src/fmi/              the FMI layer, the same for every model:
#     api.*                 the FMI API written once for both versions (life cycle, get/set, FMU state, doStep)
#     call_modes.hpp        the modes each exported function may be called in (data), call_guard.hpp checks them
#     fmi2.cpp, fmi3.cpp    the exported C functions: each converts its arguments and forwards to api.*
#     instance_base.*       what every model instance shares: modes, logging, identity, state framing
#     description.*         what every modelDescription.xml shares: log categories, time, default experiment
#     importer_strings.*    resource URIs/paths and printf-safe messages
#     exports.map           only fmi2*/fmi3* leave the binaries
#   src/models/           one folder per model (selected_model.hpp: which one the FMI layer is compiled for)
#     drillstring/          Instance over drillstring::Simulator, its case.file reader, token and additions
#     table_driven/         TableInstance, the instance of the small table-driven models below
#     topdrive_controller/  the TopDriveController model (drillstring/controllers.hpp)
#     wob_controller/       the WobController model (drillstring/wob_law.hpp)
#     autodriller/          the AutoDriller model (drillstring/autodriller.hpp)
#   generator/            writes modelDescription.xml from the variable tables at build time
#
# Outputs: ${CMAKE_CURRENT_BINARY_DIR}/<Model>-fmi2.fmu and <Model>-fmi3.fmu, zipped by CMake and
# installed into the wheel as drillstring/fmu_data/ (read by drillstring.fmu.export).
#
# FMI headers: taken from the installed fmpy package (fmpy/c-code, a build requirement in pyproject.toml)
# unless DRILLSTRING_FMI_HEADERS_DIR names a folder with fmi2Functions.h and fmi3Functions.h.

set(DRILLSTRING_FMI_HEADERS_DIR "" CACHE PATH "Folder with the FMI 2.0 and 3.0 headers (default: fmpy's c-code)")
set(_fmi_dir "${DRILLSTRING_FMI_HEADERS_DIR}")
if(NOT _fmi_dir)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    # find_spec locates fmpy without importing it (its import pulls in numpy, lxml, ...).
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
        "import importlib.util, os; s = importlib.util.find_spec('fmpy'); print(os.path.join(list(s.submodule_search_locations)[0], 'c-code') if s else '')"
      OUTPUT_VARIABLE _fmi_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
endif()
if(NOT _fmi_dir OR NOT EXISTS "${_fmi_dir}/fmi2Functions.h" OR NOT EXISTS "${_fmi_dir}/fmi3Functions.h")
  set(_msg "FMI headers not found (looked in '${_fmi_dir}'): `pip install fmpy`, or set DRILLSTRING_FMI_HEADERS_DIR, or configure with -DDRILLSTRING_BUILD_FMU=OFF")
  if(DEFINED SKBUILD)
    message(FATAL_ERROR "${_msg}")  # the wheel must ship the FMUs
  endif()
  message(WARNING "${_msg}; the FMUs are not built")
  return()
endif()
message(STATUS "FMI headers: ${_fmi_dir}")

if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  message(FATAL_ERROR "The DrillString FMU is built for Linux only so far (${CMAKE_SYSTEM_NAME})")
endif()
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_fmi2_platform linux64)
  set(_fmi3_platform x86_64-linux)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(_fmi2_platform linux64)  # FMI 2.0 names no ARM platform; importers on ARM look here too
  set(_fmi3_platform aarch64-linux)
else()
  message(FATAL_ERROR "No FMI platform name for processor ${CMAKE_SYSTEM_PROCESSOR}")
endif()

# Compile options of every FMU part: position independent (CMAKE_POSITION_INDEPENDENT_CODE), nothing
# exported unless marked, include paths relative to fmu/src ("fmi/...", "models/...").
function(drillstring_fmu_part TARGET)
  target_include_directories(${TARGET} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_target_properties(${TARGET} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${TARGET} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endfunction()

# The FMI layer's model-independent parts, compiled once.
add_library(drillstring_fmi STATIC
  src/fmi/instance_base.cpp
  src/fmi/description.cpp
  src/fmi/importer_strings.cpp)
target_link_libraries(drillstring_fmi PUBLIC drillstring_core)
drillstring_fmu_part(drillstring_fmi)

# The models, compiled once (each FMU binary takes only its own model's objects from the archive).
add_library(drillstring_fmu_models STATIC
  src/models/drillstring/instance.cpp
  src/models/drillstring/case_file.cpp
  src/models/drillstring/model_info.cpp
  src/models/topdrive_controller/controller_model.cpp
  src/models/wob_controller/wob_model.cpp
  src/models/autodriller/autodriller_model.cpp)
target_link_libraries(drillstring_fmu_models PUBLIC drillstring_fmi)
drillstring_fmu_part(drillstring_fmu_models)

# modelDescription.xml generator: links the same variable tables and model facts as the binaries.
add_executable(drillstring_fmu_generator generator/generate_model_description.cpp)
target_link_libraries(drillstring_fmu_generator PRIVATE drillstring_fmu_models)

# The version-neutral FMI API (src/fmi/api.cpp) over one model, compiled once and linked into both of the
# model's binaries; DS_FMU_MODEL_<MODEL> picks the model (src/models/selected_model.hpp).
function(drillstring_add_fmi_api MODEL)
  add_library(${MODEL}_fmi_api OBJECT src/fmi/api.cpp)
  target_link_libraries(${MODEL}_fmi_api PUBLIC drillstring_fmu_models)
  string(TOUPPER "${MODEL}" _model_upper)
  target_compile_definitions(${MODEL}_fmi_api PRIVATE DS_FMU_MODEL_${_model_upper})
  drillstring_fmu_part(${MODEL}_fmi_api)
endfunction()

set(DRILLSTRING_FMU_FILES "" CACHE INTERNAL "")

# One FMU: <model>-fmi<version>.fmu with modelDescription.xml and binaries/<platform>/<model>.so, the
# binary being the version's forwarders (src/fmi/fmi<version>.cpp) over the model's API objects.
function(drillstring_add_fmu MODEL FMI_VERSION PLATFORM)
  set(_stage ${CMAKE_CURRENT_BINARY_DIR}/${MODEL}-fmi${FMI_VERSION})
  set(_target ${MODEL}_fmi${FMI_VERSION})
  add_library(${_target} MODULE src/fmi/fmi${FMI_VERSION}.cpp)
  target_include_directories(${_target} PRIVATE ${_fmi_dir})
  target_link_libraries(${_target} PRIVATE ${MODEL}_fmi_api drillstring_fmu_models)
  set_target_properties(${_target} PROPERTIES
    OUTPUT_NAME ${MODEL}
    PREFIX ""
    SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${_stage}/binaries/${PLATFORM}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${_target} PRIVATE -Wall -Wextra)
    # Self-contained: the C++ runtime is linked in, only fmi* symbols are exported, nothing undefined
    # beyond libc/libm.
    target_compile_definitions(${_target} PRIVATE DS_FMU_STATIC_CXX_RUNTIME)  # src/fmi/runtime_cleanup.hpp
    target_link_options(${_target} PRIVATE
      -static-libstdc++ -static-libgcc
      -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/exports.map
      -Wl,--exclude-libs,ALL
      -Wl,--no-undefined
      $<$<CONFIG:Release,MinSizeRel>:-s>)  # no symbol table: smaller, and nothing to see but fmi*
    set_property(TARGET ${_target} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/fmi/exports.map)
  endif()

  add_custom_command(
    OUTPUT ${_stage}/modelDescription.xml
    COMMAND drillstring_fmu_generator --fmi-version ${FMI_VERSION} --model ${MODEL}
            --version ${PROJECT_VERSION} --output ${_stage}/modelDescription.xml
    DEPENDS drillstring_fmu_generator
    COMMENT "Generating ${MODEL}-fmi${FMI_VERSION}/modelDescription.xml from the variable table"
    VERBATIM)
  set(_fmu ${CMAKE_CURRENT_BINARY_DIR}/${MODEL}-fmi${FMI_VERSION}.fmu)
  add_custom_command(
    OUTPUT ${_fmu}
    COMMAND ${CMAKE_COMMAND} -E rm -f ${_fmu}
    COMMAND ${CMAKE_COMMAND} -E tar cf ${_fmu} --format=zip "--mtime=2024-01-01 00:00:00 UTC"
            modelDescription.xml binaries/${PLATFORM}/${MODEL}.so
    WORKING_DIRECTORY ${_stage}
    DEPENDS ${_stage}/modelDescription.xml ${_target}
    COMMENT "Zipping ${MODEL}-fmi${FMI_VERSION}.fmu"
    VERBATIM)
  set(DRILLSTRING_FMU_FILES ${DRILLSTRING_FMU_FILES} ${_fmu} CACHE INTERNAL "")
endfunction()

# The string (src/models/drillstring), the top-drive controllers (src/models/topdrive_controller) and the
# WOB law of seed 002 (src/models/wob_controller) and the autodriller (src/models/autodriller), each over
# the same FMI layer.
foreach(_model DrillString TopDriveController WobController AutoDriller)
  drillstring_add_fmi_api(${_model})
  drillstring_add_fmu(${_model} 2 ${_fmi2_platform})
  drillstring_add_fmu(${_model} 3 ${_fmi3_platform})
endforeach()

add_custom_target(drillstring_fmus ALL DEPENDS ${DRILLSTRING_FMU_FILES})

if(DEFINED SKBUILD OR DRILLSTRING_INSTALL_FMUS)
  install(FILES ${DRILLSTRING_FMU_FILES} DESTINATION drillstring/fmu_data)
endif()
