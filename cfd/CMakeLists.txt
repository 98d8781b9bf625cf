# cfd: the direct-simulation verifier (mesh, then flux/solver/motion). Depends on Eigen and fmt only:
# never on continuation/ or models/ (tests/check_deps.sh).
add_subdirectory(mesh)
