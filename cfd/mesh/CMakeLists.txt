# cfd_mesh: layered hybrid wing meshes (O-grid + Gmsh triangles per layer), median duals, VTU output.
# Gmsh is GPL: it is run as an external program on a generated .geo file and never linked.
file(GLOB CFD_MESH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cfd_mesh STATIC ${CFD_MESH_SOURCES})
target_include_directories(cfd_mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cfd_mesh PUBLIC Eigen3::Eigen fmt::fmt)
