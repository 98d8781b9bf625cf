# cfd: the direct-simulation verifier (mesh, then flux/solver/motion). Depends on Eigen and fmt only:
# never on continuation/ or models/ (tests/check_deps.sh).
add_subdirectory(mesh)
add_subdirectory(solver)
add_executable(cfd_mesh_example examples/mesh_wing.cpp)
target_link_libraries(cfd_mesh_example PRIVATE cfd_mesh)
set_target_properties(cfd_mesh_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)

# tests/ is configured after cfd/ and creates test_cfd (linked with cfd_mesh there); the solver
# tests in tests/cfd/ need cfd_solver too, so the link is added once everything is defined.
function(cfd_link_solver_tests)
  if(TARGET test_cfd)
    target_link_libraries(test_cfd PRIVATE cfd_solver)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL cfd_link_solver_tests)
