# aerobif — nonlinear aeroelastic stability of very flexible wings.
# Build:  cmake -S . -B build -G Ninja && cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.22)
project(aerobif VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(doctest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
# Design optimisation (aerobif optimize): NLopt (MIT/LGPL) and Ipopt (EPL, cmake/FindIpopt.cmake).
# Ipopt must not be linked with GPL code in one binary: check `ldd aerobif` when adding a dependency.
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(NLopt REQUIRED)
find_package(Ipopt REQUIRED)

# MPI for `mpiexec -n N aerobif cfd` (cfd/parallel); without it aerobif runs cfd on one rank.
option(AEROBIF_WITH_MPI "Run aerobif cfd on MPI ranks when Open MPI is found" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

enable_testing()
add_subdirectory(continuation)
add_subdirectory(models)
add_subdirectory(cfd)
add_subdirectory(tools)
add_subdirectory(bench)
add_subdirectory(tests)
