# C++ unit tests of the header-only library (cmake -DEIGROT_BUILD_TESTS=ON).
# doctest comes from the system (Debian: apt-get install doctest-dev).
find_package(doctest 2.4 CONFIG REQUIRED)

set(_eigrot_test_warnings "")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The headers are not SYSTEM here (Eigen's and doctest's are, as imported
  # targets), so every warning of eigrot's own code is reported.
  set(_eigrot_test_warnings ${EIGROT_WARNINGS})
endif()

# Every header compiles on its own (includes what it uses), under the warnings:
# the single-rotation API (eigrot/*.hpp), the batch layer (eigrot/batch/) and
# the numerical building blocks (eigrot/detail/).
# The same translation units check the layering (design.md "Layout"): every
# header of eigrot/batch/ defines EIGROT_BATCH_LAYER, every single-rotation
# header (eigrot/<concept>.hpp, not the vocabulary types.hpp / version.hpp)
# EIGROT_SINGLE_LAYER; a single-rotation header must not pull in the batch
# layer, a header of eigrot/detail/ neither the batch layer nor the
# single-rotation API (only types.hpp). A violation is a compile error.
# (The umbrellas eigrot.hpp and batch.hpp include everything.)
# EIGROT_TEST_LAYERING=OFF skips these compile-time checks (the sanitizer build of
# .ci/sanitize.sh does: they run no code, and CI checks them in its g++ build).
option(EIGROT_TEST_LAYERING "Check that every header is self-contained and layered" ON)
file(GLOB_RECURSE _eigrot_headers RELATIVE "${PROJECT_SOURCE_DIR}/cpp/include"
     CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/cpp/include/eigrot/*.hpp")
if(EIGROT_TEST_LAYERING)
set(_eigrot_selfcontained_sources "")
foreach(h IN LISTS _eigrot_headers)
  string(REGEX REPLACE "\\.hpp$" "" _name "${h}")
  string(REPLACE "/" "_" _name "${_name}")  # eigrot/batch/euler.hpp -> eigrot_batch_euler
  set(_src "${CMAKE_CURRENT_BINARY_DIR}/selfcontained/${_name}.cpp")
  set(_check "")
  if(h MATCHES "^eigrot/detail/")
    set(_check "#if defined(EIGROT_BATCH_LAYER) || defined(EIGROT_SINGLE_LAYER)\n#error \"<${h}> (numerical building blocks) includes a batch or single-rotation header\"\n#endif\n")
  elseif(h MATCHES "^eigrot/[a-z_0-9]+\\.hpp$" AND NOT h MATCHES "^eigrot/(batch|eigrot)\\.hpp$")
    set(_check "#ifdef EIGROT_BATCH_LAYER\n#error \"<${h}> (single-rotation API) includes a batch header\"\n#endif\n")
  endif()
  file(CONFIGURE OUTPUT "${_src}" CONTENT "#include <${h}>\n#include <${h}>  // include guard\n${_check}")
  list(APPEND _eigrot_selfcontained_sources "${_src}")
endforeach()
add_library(eigrot_selfcontained OBJECT ${_eigrot_selfcontained_sources})
target_link_libraries(eigrot_selfcontained PRIVATE eigrot::eigrot)
target_compile_options(eigrot_selfcontained PRIVATE ${_eigrot_test_warnings})

# The include tree itself (closing the gap of the guard macros, which see only
# batch headers that define EIGROT_BATCH_LAYER or include one that does): one
# ctest test per single-rotation and detail header preprocesses it alone with
# -H (GCC and Clang print every file opened) and fails, printing the chain of
# includes, if anything of the batch layer (eigrot/batch/, eigrot/batch.hpp)
# is in it. check_include_tree.cmake does the work.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(_tree_dirs "${PROJECT_SOURCE_DIR}/cpp/include" ${_eigen_inc})
  list(JOIN _tree_dirs "|" _tree_dirs)
  foreach(h IN LISTS _eigrot_headers)
    if(h MATCHES "^eigrot/(batch/|batch\\.hpp$|eigrot\\.hpp$)")
      continue()  # the batch layer and the umbrellas may include it
    endif()
    string(REGEX REPLACE "\\.hpp$" "" _name "${h}")
    string(REPLACE "/" "_" _name "${_name}")
    set(_src "${CMAKE_CURRENT_BINARY_DIR}/include_tree/${_name}.cpp")
    file(CONFIGURE OUTPUT "${_src}" CONTENT "#include <${h}>\n")
    add_test(NAME "layering: <${h}> has no batch header in its include tree"
             COMMAND "${CMAKE_COMMAND}" "-DCXX=${CMAKE_CXX_COMPILER}" "-DHEADER=${h}"
                     "-DSOURCE=${_src}" "-DINCLUDES=${_tree_dirs}"
                     "-DFORBID=/eigrot/batch(/|[.]hpp$)"
                     -P "${CMAKE_CURRENT_SOURCE_DIR}/check_include_tree.cmake")
  endforeach()
endif()
endif()  # EIGROT_TEST_LAYERING

add_library(eigrot_test_main OBJECT test_main.cpp)
target_link_libraries(eigrot_test_main PUBLIC eigrot::eigrot doctest::doctest)
target_compile_options(eigrot_test_main PRIVATE ${_eigrot_test_warnings})

# One test file per header: tests/cpp mirrors cpp/include/eigrot, test file
# <dir>/test_<name>.cpp for the header eigrot/<dir>/<name>.hpp; the tests are
# named after the header ("batch/euler: ..."). All of them make one executable,
# eigrot_tests, compiled as a unity build (CMake's UNITY_BUILD: a few files per
# translation unit, so Eigen and doctest are parsed a few times, not once per
# file, and there is one link): hence no two files may define the same name at
# namespace scope, anonymous namespaces included (give a file's helpers names of
# their own; shared ones go in the *_helpers.hpp headers). EIGROT_TEST_UNITY=OFF
# compiles each file alone (to check that one still compiles by itself).
option(EIGROT_TEST_UNITY "Compile the C++ test files as a unity build" ON)
set(EIGROT_TEST_UNITY_BATCH_SIZE 6 CACHE STRING "Test files per unity translation unit")
set(_eigrot_test_sources "")
set(_eigrot_test_files "")
foreach(t IN ITEMS
    types quaternion axis_angle matrix euler euler_series photogrammetry camera
    algebra rodrigues statistics davenport so3 derivatives
    batch batch/block batch/elements batch/quaternion batch/axis_angle batch/matrix
    batch/euler batch/euler_series batch/photogrammetry batch/algebra batch/rodrigues
    batch/statistics batch/davenport batch/so3 batch/derivatives
    detail/sincos detail/atan2 detail/half_angle detail/block_util detail/euler_relabel
    detail/euler_extract)
  get_filename_component(_dir "${t}" DIRECTORY)
  get_filename_component(_name "${t}" NAME)
  if(_dir)
    set(_file "${_dir}/test_${_name}.cpp")
  else()
    set(_file "test_${_name}.cpp")
  endif()
  list(APPEND _eigrot_test_sources "${_file}")
  list(APPEND _eigrot_test_files "${_file}=${t}")
endforeach()
add_executable(eigrot_tests ${_eigrot_test_sources})
target_include_directories(eigrot_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")  # helpers.hpp
target_link_libraries(eigrot_tests PRIVATE eigrot_test_main eigrot::eigrot doctest::doctest)
target_compile_options(eigrot_tests PRIVATE ${_eigrot_test_warnings})
set_target_properties(eigrot_tests PROPERTIES UNITY_BUILD ${EIGROT_TEST_UNITY}
                      UNITY_BUILD_BATCH_SIZE ${EIGROT_TEST_UNITY_BATCH_SIZE})

# One ctest test per TEST_CASE (as doctest_discover_tests, which serves one test
# file per executable), listed after each build by discover_tests.cmake.
list(JOIN _eigrot_test_files "|" _eigrot_test_files)
set(_ctest_tests_file "${CMAKE_CURRENT_BINARY_DIR}/eigrot_tests_tests.cmake")
add_custom_command(
  TARGET eigrot_tests POST_BUILD
  BYPRODUCTS "${_ctest_tests_file}"
  COMMAND "${CMAKE_COMMAND}" "-DTEST_EXECUTABLE=$<TARGET_FILE:eigrot_tests>"
          "-DTEST_WORKING_DIR=${CMAKE_CURRENT_BINARY_DIR}"
          "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}" "-DFILES=${_eigrot_test_files}"
          "-DCTEST_FILE=${_ctest_tests_file}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/discover_tests.cmake"
  VERBATIM)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/eigrot_tests_include.cmake"
  "if(EXISTS \"${_ctest_tests_file}\")\n"
  "  include(\"${_ctest_tests_file}\")\n"
  "else()\n"
  "  add_test(eigrot_tests_NOT_BUILT eigrot_tests_NOT_BUILT)\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
             "${CMAKE_CURRENT_BINARY_DIR}/eigrot_tests_include.cmake")
