# cfd: the direct-simulation verifier (mesh, then flux/solver/motion). Depends on Eigen and fmt only:
# never on continuation/ or models/ (tests/check_deps.sh).
add_subdirectory(mesh)
add_subdirectory(solver)
add_executable(cfd_mesh_example examples/mesh_wing.cpp)
target_link_libraries(cfd_mesh_example PRIVATE cfd_mesh)
set_target_properties(cfd_mesh_example PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)

# tests/ is configured after cfd/ and creates test_cfd (linked with cfd_mesh there); the solver
# tests in tests/cfd/ need cfd_solver and the aerobif binary too, so they are added once
# everything is defined. The long validations are doctest cases marked skip (so not discovered
# into the default suite), run here with --no-skip under the ctest label "long".
function(cfd_link_solver_tests)
  if(TARGET test_cfd)
    target_link_libraries(test_cfd PRIVATE cfd_solver nlohmann_json::nlohmann_json)
    if(TARGET aerobif)
      add_dependencies(test_cfd aerobif)
      target_compile_definitions(test_cfd PRIVATE AEROBIF_CFD_BINARY="$<TARGET_FILE:aerobif>")
    endif()
    foreach(name "NACA 0012 M 0.5 at 1.25 deg CI slab converges to 1e-8 with CL in the published band"
                 "NACA 0012 M 0.8 at 1.25 deg CI slab has CL and CD in the targets bands")
      add_test(NAME "long: cfd ${name}" COMMAND test_cfd --no-skip "-tc=cfd-solver-long: ${name}")
      set_tests_properties("long: cfd ${name}" PROPERTIES LABELS long TIMEOUT 3600)
    endforeach()
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL cfd_link_solver_tests)

add_executable(cfd_solver_bench examples/solver_bench.cpp)
target_link_libraries(cfd_solver_bench PRIVATE cfd_solver)
set_target_properties(cfd_solver_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/examples)
