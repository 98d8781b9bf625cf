# cont_core: generic numerical continuation (knows nothing of wings). Depends on Eigen and fmt only.
# Installed (with its headers, include/cont/) as aerobif::cont_core: continuation/README.md.
file(GLOB CONT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cont_core STATIC ${CONT_SOURCES})
target_include_directories(cont_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cont_core PUBLIC Eigen3::Eigen fmt::fmt)
set(cont_installed cont_core)

# cont_integrate: time integration of a cont::System with SUNDIALS (CVODE).
file(GLOB CONT_INTEGRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/integrate/*.cpp)
if(CONT_INTEGRATE_SOURCES)
  add_library(cont_integrate STATIC ${CONT_INTEGRATE_SOURCES})
  target_link_libraries(cont_integrate PUBLIC cont_core SUNDIALS::cvode_shared
                        SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::nvecserial_shared)
  list(APPEND cont_installed cont_integrate)
endif()

# Installed as aerobif::cont_core, aerobif::cont_integrate (the export set of the top-level
# CMakeLists.txt); the headers keep their paths: #include <cont/equilibrium_run.hpp>.
install(TARGETS ${cont_installed} EXPORT aerobifTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
install(DIRECTORY include/cont DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development
        FILES_MATCHING PATTERN "*.hpp")
