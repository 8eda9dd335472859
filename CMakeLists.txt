cmake_minimum_required(VERSION 3.18...3.31)
# The version is set in one place, cpp/include/eigrot/version.hpp (pyproject.toml reads it too).
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/cpp/include/eigrot/version.hpp" _eigrot_version_line
     REGEX "^#define EIGROT_VERSION_STRING \"[0-9.]+\"")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _eigrot_version "${_eigrot_version_line}")
project(eigrot VERSION ${_eigrot_version} LANGUAGES CXX
        DESCRIPTION "Header-only 3D rotation kernels on Eigen")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Build the Python extension when driven by scikit-build-core (pip install .),
# or on request; a plain `cmake -S . -B build` only installs the C++ library.
if(DEFINED SKBUILD)
  set(_eigrot_python_default ON)
else()
  set(_eigrot_python_default OFF)
endif()
option(EIGROT_BUILD_PYTHON "Build the pybind11 extension eigrot._core" ${_eigrot_python_default})
option(EIGROT_BUILD_TESTS "Build the C++ unit tests" OFF)
option(EIGROT_WERROR "Treat compiler warnings as errors" OFF)

# ---------------------------------------------------------------------------
# Eigen 3.4+: the system's if it has one, else the PyPI package cmeel-eigen,
# whose CMake prefix `python -m cmeel cmake` prints. CMake downloads nothing.
find_package(Eigen3 3.4 CONFIG QUIET)
if(NOT Eigen3_FOUND)
  if(NOT Python_EXECUTABLE)
    find_package(Python COMPONENTS Interpreter QUIET)
  endif()
  if(Python_EXECUTABLE)
    execute_process(
      COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
      OUTPUT_VARIABLE _eigrot_cmeel_prefix
      OUTPUT_STRIP_TRAILING_WHITESPACE
      ERROR_QUIET
      RESULT_VARIABLE _eigrot_cmeel_rc)
    if(_eigrot_cmeel_rc EQUAL 0 AND EXISTS "${_eigrot_cmeel_prefix}")
      list(APPEND CMAKE_PREFIX_PATH "${_eigrot_cmeel_prefix}")
      set(EIGROT_CMEEL_PREFIX "${_eigrot_cmeel_prefix}")
    endif()
  endif()
  find_package(Eigen3 3.4 CONFIG QUIET)
endif()
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR
    "eigrot needs Eigen 3.4 or newer. Install it from your system "
    "(Debian: apt-get install libeigen3-dev) or from PyPI (pip install cmeel-eigen), "
    "or point CMake at it with -DEigen3_DIR=<dir containing Eigen3Config.cmake>.")
endif()
message(STATUS "eigrot: Eigen ${Eigen3_VERSION} from ${Eigen3_DIR}")

# ---------------------------------------------------------------------------
# Where the headers and the CMake package config are installed. Inside a wheel
# they live in eigrot/include and eigrot/share/cmake/eigrot (see
# eigrot.get_include() and eigrot.get_cmake_dir()); otherwise in the usual
# <prefix>/include and <prefix>/share/cmake/eigrot.
if(DEFINED SKBUILD)
  set(EIGROT_INSTALL_INCLUDEDIR eigrot/include)
  set(EIGROT_INSTALL_CMAKEDIR eigrot/share/cmake/eigrot)
else()
  set(EIGROT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR})
  set(EIGROT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/eigrot)
endif()

# ---------------------------------------------------------------------------
# The header-only library.
add_library(eigrot INTERFACE)
add_library(eigrot::eigrot ALIAS eigrot)
target_include_directories(eigrot INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/cpp/include>
  $<INSTALL_INTERFACE:${EIGROT_INSTALL_INCLUDEDIR}>)
target_compile_features(eigrot INTERFACE cxx_std_17)
target_link_libraries(eigrot INTERFACE Eigen3::Eigen)

set(EIGROT_WARNINGS -Wall -Wextra -pedantic -Wconversion -Wsign-conversion -Wshadow)
if(EIGROT_WERROR)
  list(APPEND EIGROT_WARNINGS -Werror)
endif()

# ---------------------------------------------------------------------------
# The Python extension.
if(EIGROT_BUILD_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  # No link-time optimisation (which pybind11_add_module turns on by default):
  # the kernels are header-only, so each is compiled whole in its translation
  # unit and LTO has nothing to inline across units; without it the code is
  # what the per-unit vectorisation reports (-fopt-info-vec) show.
  if(NOT DEFINED CMAKE_INTERPROCEDURAL_OPTIMIZATION)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
  endif()
  # The units in the order of their compile time at -O3, longest first (one build's ninja
  # log: about 220, 210, 130 and 90 s, the others far less): ninja starts them in this
  # order, so the short ones fill the cores at the end instead of one long unit alone.
  pybind11_add_module(_core MODULE
    cpp/bindings/bind_euler.cpp
    cpp/bindings/bind_photogrammetry.cpp
    cpp/bindings/bind_camera.cpp
    cpp/bindings/bind_derivatives.cpp
    cpp/bindings/bind_statistics.cpp
    cpp/bindings/module.cpp
    cpp/bindings/bind_quaternion.cpp
    cpp/bindings/bind_axis_angle.cpp
    cpp/bindings/bind_matrix.cpp
    cpp/bindings/bind_algebra.cpp
    cpp/bindings/bind_rodrigues.cpp
    cpp/bindings/bind_davenport.cpp)
  target_link_libraries(_core PRIVATE eigrot::eigrot)
  target_compile_definitions(_core PRIVATE EIGEN_NO_DEBUG)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    # Both let GCC vectorise the kernels' loops and change no result:
    # -fno-math-errno lets sqrt vectorise (no errno to set), -fno-trapping-math
    # lets it turn branches around floating-point arithmetic into selects (the
    # kernels never read the floating-point exception flags). Not -ffast-math:
    # no reassociation, no FMA contraction, IEEE results bit for bit.
    target_compile_options(_core PRIVATE -fno-math-errno -fno-trapping-math ${EIGROT_WARNINGS})
  endif()
  if(DEFINED SKBUILD)
    install(TARGETS _core LIBRARY DESTINATION eigrot)
  else()
    install(TARGETS _core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python/eigrot)
  endif()
endif()

# ---------------------------------------------------------------------------
# Install: headers + CMake package config (find_package(eigrot 0.1 CONFIG) gives
# eigrot::eigrot). The include directory is set once, by INSTALL_INTERFACE above:
# it is relative to the prefix that eigrotTargets.cmake computes from its own
# location, so the installed tree (or the wheel's eigrot/ directory) can move.
install(DIRECTORY cpp/include/eigrot DESTINATION ${EIGROT_INSTALL_INCLUDEDIR})
install(TARGETS eigrot EXPORT eigrotTargets)
install(EXPORT eigrotTargets NAMESPACE eigrot:: DESTINATION ${EIGROT_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/eigrotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/eigrotConfig.cmake
  INSTALL_DESTINATION ${EIGROT_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/eigrotConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eigrotConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/eigrotConfigVersion.cmake
        DESTINATION ${EIGROT_INSTALL_CMAKEDIR})

if(EIGROT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
