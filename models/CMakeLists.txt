# models: reduced-order models in state-space form. Depends on Eigen only (never on cont or cfd).
file(GLOB_RECURSE MODELS_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/expression/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hgw/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(models STATIC ${MODELS_SOURCES})
target_include_directories(models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(models PUBLIC Eigen3::Eigen)
