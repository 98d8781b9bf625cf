# aerobif — nonlinear aeroelastic stability of very flexible wings.
# Build:  cmake -S . -B build -G Ninja && cmake --build build && ctest --test-dir build
# Install: cmake --install build --prefix PREFIX (README "Install"); Debian package: cd build && cpack -G DEB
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

# Install layout (GNU): PREFIX/bin/aerobif, PREFIX/share/aerobif/{plot,python,cases},
# PREFIX/share/doc/aerobif, PREFIX/share/man/man1/aerobif.1, bash completion, and for C++ users
# PREFIX/include/{cont,models,cfd}, PREFIX/lib/*.a, PREFIX/lib/cmake/aerobif (find_package(aerobif)).
include(GNUInstallDirs)

enable_testing()
add_subdirectory(continuation)
add_subdirectory(models)
add_subdirectory(cfd)
add_subdirectory(tools)
add_subdirectory(bench)
add_subdirectory(tests)

# The libraries under the names a user's project sees (aerobif::cont_core, ...), in this build too.
foreach(lib cont_core cont_integrate models cfd_mesh cfd_solver cfd_parallel)
  if(TARGET ${lib})
    add_library(aerobif::${lib} ALIAS ${lib})
  endif()
endforeach()

# The exported CMake package: find_package(aerobif CONFIG REQUIRED), then
# target_link_libraries(app PRIVATE aerobif::cont_core) (examples/continuation-api/).
include(CMakePackageConfigHelpers)
set(AEROBIF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/aerobif)
# What the config asks find_dependency for: the link interfaces of the installed libraries.
set(AEROBIF_CONFIG_WITH_MPI OFF)
get_target_property(cfd_parallel_sources cfd_parallel SOURCES)
if("ranks_mpi.cpp" IN_LIST cfd_parallel_sources)
  set(AEROBIF_CONFIG_WITH_MPI ON)
endif()
install(EXPORT aerobifTargets NAMESPACE aerobif:: DESTINATION ${AEROBIF_CMAKE_DIR} COMPONENT development)
configure_package_config_file(cmake/aerobifConfig.cmake.in ${PROJECT_BINARY_DIR}/aerobifConfig.cmake
                              INSTALL_DESTINATION ${AEROBIF_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aerobifConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aerobifConfig.cmake ${PROJECT_BINARY_DIR}/aerobifConfigVersion.cmake
        DESTINATION ${AEROBIF_CMAKE_DIR} COMPONENT development)

# The project's documentation and its licence.
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
# For C++ users: the continuation library's guide and its example program.
install(FILES continuation/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME continuation-README.md
        COMPONENT development)
install(DIRECTORY examples/continuation-api DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT development)

include(cmake/aerobifPackaging.cmake)
