# cfd: the direct-simulation verifier (mesh, then flux/solver/motion). Depends on Eigen and fmt only:
# never on continuation/ or models/ (tests/check_deps.sh).
add_subdirectory(mesh)
add_subdirectory(solver)
add_subdirectory(parallel)

# Installed as aerobif::cfd_mesh, aerobif::cfd_solver, aerobif::cfd_parallel, headers with their paths
# (#include <cfd/solver/steady.hpp>). The include root is the source tree while building and
# PREFIX/include once installed (cfd/mesh/CMakeLists.txt gives the build one only).
set_property(TARGET cfd_mesh PROPERTY INTERFACE_INCLUDE_DIRECTORIES
             $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS cfd_mesh cfd_solver cfd_parallel EXPORT aerobifTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
foreach(dir mesh solver parallel)
  install(DIRECTORY ${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cfd COMPONENT development
          FILES_MATCHING PATTERN "*.hpp")
endforeach()

add_executable(cfd_mesh_example examples/mesh_wing.cpp)
target_link_libraries(cfd_mesh_example PRIVATE cfd_mesh)
set_target_properties(cfd_mesh_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)

# The tests of cfd/ (tests/cfd/, executable test_cfd) and the long validations are registered in
# tests/CMakeLists.txt, which is configured after tools/ (the command tests need the aerobif binary).

add_executable(cfd_solver_bench examples/solver_bench.cpp)
target_link_libraries(cfd_solver_bench PRIVATE cfd_solver)
set_target_properties(cfd_solver_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)

add_executable(cfd_residual_probe examples/residual_probe.cpp)
target_link_libraries(cfd_residual_probe PRIVATE cfd_solver)
set_target_properties(cfd_residual_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)
