# A small C++ project using eigrot through its CMake package config.
#
#   From the Python package:
#     cmake -S examples/cpp -B build/example -Deigrot_DIR="$(python -m eigrot --cmakedir)"
#   From a plain install (cmake --install build --prefix PREFIX):
#     cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=PREFIX
#   then: cmake --build build/example && build/example/eigrot_example
cmake_minimum_required(VERSION 3.18...3.31)
project(eigrot_example LANGUAGES CXX)

find_package(eigrot 0.1 CONFIG REQUIRED)
message(STATUS "eigrot ${eigrot_VERSION} from ${eigrot_DIR}")

add_executable(eigrot_example main.cpp)
target_link_libraries(eigrot_example PRIVATE eigrot::eigrot)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(eigrot_example PRIVATE -Wall -Wextra -pedantic -Wconversion)
endif()
