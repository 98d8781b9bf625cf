# cont_core: generic numerical continuation (knows nothing of wings). Depends on Eigen and fmt only.
file(GLOB CONT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cont_core STATIC ${CONT_SOURCES})
target_include_directories(cont_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cont_core PUBLIC Eigen3::Eigen fmt::fmt)

# cont_integrate: time integration of a cont::System with SUNDIALS (CVODE).
file(GLOB CONT_INTEGRATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/integrate/*.cpp)
if(CONT_INTEGRATE_SOURCES)
  add_library(cont_integrate STATIC ${CONT_INTEGRATE_SOURCES})
  target_link_libraries(cont_integrate PUBLIC cont_core SUNDIALS::cvode_shared
                        SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared
                        SUNDIALS::nvecserial_shared)
endif()
