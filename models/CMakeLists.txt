# models: reduced-order models in state-space form. Depends on Eigen only (never on cont or cfd).
file(GLOB_RECURSE MODELS_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/expression/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/hgw/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(models STATIC ${MODELS_SOURCES})
target_include_directories(models PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(models PUBLIC Eigen3::Eigen)

# Installed as aerobif::models; headers keep their paths: #include <models/hgw/hgw_model.hpp>.
install(TARGETS models EXPORT aerobifTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
foreach(dir common expression hgw)
  install(DIRECTORY ${dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/models COMPONENT development
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
# The shipped cases (commented, the paper's configurations): aerobif diagram PREFIX/share/aerobif/cases/X.toml
file(GLOB MODEL_CASES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cases/*.toml)
install(FILES ${MODEL_CASES} DESTINATION ${CMAKE_INSTALL_DATADIR}/aerobif/cases COMPONENT runtime)
