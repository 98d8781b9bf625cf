# cfd_solver: steady Euler on the median dual of cfd_mesh (Roe + MUSCL + Venkatakrishnan,
# multistage Runge–Kutta with local time stepping, forces, solution output, checkpoints).
file(GLOB CFD_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfd_solver STATIC ${CFD_SOLVER_SOURCES})
target_link_libraries(cfd_solver PUBLIC cfd_mesh Eigen3::Eigen fmt::fmt)
