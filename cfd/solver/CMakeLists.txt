# cfd_solver: steady Euler on the median dual of cfd_mesh (Roe + MUSCL + Venkatakrishnan,
# multistage Runge–Kutta with local time stepping, forces, solution output, checkpoints).
file(GLOB CFD_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfd_solver STATIC ${CFD_SOLVER_SOURCES})
target_link_libraries(cfd_solver PUBLIC cfd_mesh Eigen3::Eigen fmt::fmt)

# CGNS output when Debian's libcgns-dev is there (it ships no CMake config); else .vtu only.
find_path(CGNS_INCLUDE_DIR cgnslib.h)
find_library(CGNS_LIBRARY cgns)
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  target_include_directories(cfd_solver PRIVATE ${CGNS_INCLUDE_DIR})
  target_link_libraries(cfd_solver PRIVATE ${CGNS_LIBRARY})
  set_source_files_properties(cgns_output.cpp PROPERTIES COMPILE_DEFINITIONS AEROBIF_WITH_CGNS)
  message(STATUS "cfd: CGNS output with ${CGNS_LIBRARY}")
else()
  message(STATUS "cfd: libcgns not found: solution output as .vtu only")
endif()
