# C++ unit tests of the header-only library (cmake -DEIGROT_BUILD_TESTS=ON).
# doctest comes from the system (Debian: apt-get install doctest-dev).
find_package(doctest 2.4 CONFIG REQUIRED)
include(doctest)  # doctest_discover_tests: one ctest test per TEST_CASE

set(_eigrot_test_warnings "")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The headers are not SYSTEM here (Eigen's and doctest's are, as imported
  # targets), so every warning of eigrot's own code is reported.
  set(_eigrot_test_warnings ${EIGROT_WARNINGS})
endif()

# Every header compiles on its own (includes what it uses), under the warnings.
file(GLOB _eigrot_headers RELATIVE "${PROJECT_SOURCE_DIR}/cpp/include"
     CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/cpp/include/eigrot/*.hpp")
set(_eigrot_selfcontained_sources "")
foreach(h IN LISTS _eigrot_headers)
  get_filename_component(_name "${h}" NAME_WE)
  set(_src "${CMAKE_CURRENT_BINARY_DIR}/selfcontained/${_name}.cpp")
  file(CONFIGURE OUTPUT "${_src}" CONTENT "#include <${h}>\n#include <${h}>  // include guard\n")
  list(APPEND _eigrot_selfcontained_sources "${_src}")
endforeach()
add_library(eigrot_selfcontained OBJECT ${_eigrot_selfcontained_sources})
target_link_libraries(eigrot_selfcontained PRIVATE eigrot::eigrot)
target_compile_options(eigrot_selfcontained PRIVATE ${_eigrot_test_warnings})

add_library(eigrot_test_main OBJECT test_main.cpp)
target_link_libraries(eigrot_test_main PUBLIC eigrot::eigrot doctest::doctest)
target_compile_options(eigrot_test_main PRIVATE ${_eigrot_test_warnings})

# One executable per header.
foreach(t IN ITEMS quaternion axis_angle matrix batch euler sincos atan2 half_angle)
  add_executable(test_${t} test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE eigrot_test_main eigrot::eigrot doctest::doctest)
  target_compile_options(test_${t} PRIVATE ${_eigrot_test_warnings})
  doctest_discover_tests(test_${t} TEST_PREFIX "${t}: ")
endforeach()

# derivatives (issue #16)
foreach(t IN ITEMS derivatives)
  add_executable(test_${t} test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE eigrot_test_main eigrot::eigrot doctest::doctest)
  target_compile_options(test_${t} PRIVATE ${_eigrot_test_warnings})
  doctest_discover_tests(test_${t} TEST_PREFIX "${t}: ")
endforeach()
