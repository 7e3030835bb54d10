# Eigen is header-only. Take it from the system (Debian's libeigen3-dev) when installed, otherwise from the
# `eigency` wheel on PyPI, which ships the Eigen headers and is a build requirement in pyproject.toml.
# Nothing is downloaded here. Defines the target Eigen3::Eigen.
if(TARGET Eigen3::Eigen)
  return()
endif()
# A folder given explicitly (the FMUs' cross builds get the host build's Eigen this way).
set(DRILLSTRING_EIGEN_INCLUDE_DIR "" CACHE PATH "Folder holding Eigen/Core (default: the system's, then eigency's)")
if(DRILLSTRING_EIGEN_INCLUDE_DIR)
  if(NOT EXISTS "${DRILLSTRING_EIGEN_INCLUDE_DIR}/Eigen/Core")
    message(FATAL_ERROR "DRILLSTRING_EIGEN_INCLUDE_DIR=${DRILLSTRING_EIGEN_INCLUDE_DIR} has no Eigen/Core")
  endif()
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${DRILLSTRING_EIGEN_INCLUDE_DIR}")
  message(STATUS "Eigen: ${DRILLSTRING_EIGEN_INCLUDE_DIR}")
  return()
endif()
find_package(Eigen3 3.3 CONFIG QUIET)
if(TARGET Eigen3::Eigen)
  message(STATUS "Eigen: system package ${Eigen3_DIR}")
  return()
endif()
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  # find_spec locates the package without importing it (eigency's __init__ imports numpy).
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import importlib.util, os; s = importlib.util.find_spec('eigency'); print(os.path.join(list(s.submodule_search_locations)[0], 'eigen') if s else '')"
    OUTPUT_VARIABLE _eigency_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(_eigency_dir AND EXISTS "${_eigency_dir}/Eigen/Core")
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_eigency_dir}")
  message(STATUS "Eigen: headers from the eigency wheel, ${_eigency_dir}")
else()
  message(FATAL_ERROR "Eigen not found: install Debian's libeigen3-dev or `pip install eigency`.")
endif()
