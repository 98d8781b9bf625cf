# The aerobif command line: glue between continuation/ and models/ (and later cfd/).
# tools/aerobif by job: commands/ (one handler per subcommand), input/ (case files and their
# checks), model_adapters/ (models/ as continuation problems), rundir/ (run directories, their
# formats, locks, signals, plots), campaigns/ (sweep, LCO runs, optimisation driving the engine).
file(GLOB_RECURSE AEROBIF_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/*.cpp)
list(FILTER AEROBIF_LIB_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
add_library(aerobif_lib STATIC ${AEROBIF_LIB_SOURCES})
target_include_directories(aerobif_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aerobif_lib PUBLIC cont_core cont_integrate models cfd_solver cfd_parallel fmt::fmt tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json CLI11::CLI11 NLopt::nlopt Ipopt::Ipopt)
target_compile_definitions(aerobif_lib PUBLIC AEROBIF_VERSION="${PROJECT_VERSION}"
                           AEROBIF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(aerobif ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/main.cpp)
target_link_libraries(aerobif PRIVATE aerobif_lib)
