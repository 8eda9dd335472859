# benchmarks/cpp: eigrot side by side with Eigen (issue #13) and the Eigen
# helper of benchmarks/accuracy.py (issue #14). A project of its own:
#   cmake -S benchmarks/cpp -B build/bench-cpp -DCMAKE_BUILD_TYPE=Release \
#         -DCMAKE_PREFIX_PATH="$(python -m cmeel cmake)"
#   cmake --build build/bench-cpp
# (benchmarks/cpp/run.sh does both and runs the comparison.)
cmake_minimum_required(VERSION 3.15)
project(eigrot_benchmarks_cpp LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED CONFIG)
# eigrot from this source tree (header-only).
set(EIGROT_INCLUDE "${CMAKE_CURRENT_SOURCE_DIR}/../../cpp/include")

# Two builds of the comparison, Eigen and eigrot alike: with the flags the
# README's C++ section documents for eigrot's kernels (-fno-math-errno
# -fno-trapping-math: no result changes, GCC vectorises the batch loops) and
# with plain -O3 (what a project that sets nothing gets).
add_executable(eigen_compare eigen_compare.cpp)
target_compile_options(eigen_compare PRIVATE -fno-math-errno -fno-trapping-math)
add_executable(eigen_compare_plain eigen_compare.cpp)
target_compile_definitions(eigen_compare_plain PRIVATE EIGROT_BENCH_PLAIN)
foreach(t eigen_compare eigen_compare_plain)
  target_include_directories(${t} PRIVATE "${EIGROT_INCLUDE}")
  target_link_libraries(${t} PRIVATE Eigen3::Eigen)
endforeach()

# Eigen's conversions on raw arrays, for accuracy.py (ctypes).
add_library(eigen_helper SHARED eigen_helper.cpp)
target_link_libraries(eigen_helper PRIVATE Eigen3::Eigen)
