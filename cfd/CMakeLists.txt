# cfd: the direct-simulation verifier (mesh, then flux/solver/motion). Depends on Eigen and fmt only:
# never on continuation/ or models/ (tests/check_deps.sh).
add_subdirectory(mesh)
add_subdirectory(solver)
add_subdirectory(parallel)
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
