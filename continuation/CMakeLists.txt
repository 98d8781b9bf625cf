# cont_core: generic numerical continuation (knows nothing of wings). Depends on Eigen and fmt only.
file(GLOB CONT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cont_core STATIC ${CONT_SOURCES})
target_include_directories(cont_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cont_core PUBLIC Eigen3::Eigen fmt::fmt)
