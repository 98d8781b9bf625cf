# The aerobif command line: glue between continuation/ and models/ (and later cfd/).
# tools/aerobif by job: commands/ (one handler per subcommand), input/ (case files and their
# checks), model_adapters/ (models/ as continuation problems), rundir/ (run directories, their
# formats, locks, signals, plots), campaigns/ (sweep, LCO runs, optimisation driving the engine).
file(GLOB_RECURSE AEROBIF_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/*.cpp)
list(FILTER AEROBIF_LIB_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")

# The git commit, written at every build (rewritten only when it changes): aerobif --version.
set(AEROBIF_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/build_commit.cpp)
set(aerobif_commit_command ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${AEROBIF_COMMIT_SOURCE}
    -P ${PROJECT_SOURCE_DIR}/cmake/aerobifGitCommit.cmake)
execute_process(COMMAND ${aerobif_commit_command})  # so that the file exists at configure time
add_custom_target(aerobif_git_commit COMMAND ${aerobif_commit_command} BYPRODUCTS ${AEROBIF_COMMIT_SOURCE}
                  COMMENT "aerobif: git commit of the source tree" VERBATIM)

add_library(aerobif_lib STATIC ${AEROBIF_LIB_SOURCES} ${AEROBIF_COMMIT_SOURCE})
add_dependencies(aerobif_lib aerobif_git_commit)
target_include_directories(aerobif_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aerobif_lib PUBLIC cont_core cont_integrate models cfd_solver cfd_parallel fmt::fmt tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json CLI11::CLI11 NLopt::nlopt Ipopt::Ipopt)
target_compile_definitions(aerobif_lib PUBLIC AEROBIF_VERSION="${PROJECT_VERSION}"
                           AEROBIF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The optional parts built in (aerobif --version), as cfd/parallel and cfd/solver decided them.
get_target_property(cfd_parallel_sources cfd_parallel SOURCES)
if("ranks_mpi.cpp" IN_LIST cfd_parallel_sources)
  get_directory_property(mpi_version DIRECTORY ${PROJECT_SOURCE_DIR}/cfd/parallel DEFINITION MPI_CXX_VERSION)
  set(mpi_built 1)
  set(mpi_detail "MPI ${mpi_version}, mpiexec ${MPIEXEC_EXECUTABLE}")
elseif(NOT AEROBIF_WITH_MPI)
  set(mpi_built 0)
  set(mpi_detail "AEROBIF_WITH_MPI=OFF: aerobif cfd on one rank")
else()
  set(mpi_built 0)
  set(mpi_detail "no MPI found (Debian: libopenmpi-dev): aerobif cfd on one rank")
endif()
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  set(cgns_built 1)
  set(cgns_detail "cfd solution.cgns, ${CGNS_LIBRARY}")
else()
  set(cgns_built 0)
  set(cgns_detail "no libcgns found (Debian: libcgns-dev): cfd solution as .vtu only")
endif()
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/version.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             AEROBIF_BUILT_WITH_MPI=${mpi_built} "AEROBIF_MPI_DETAIL=\"${mpi_detail}\""
             AEROBIF_BUILT_WITH_CGNS=${cgns_built} "AEROBIF_CGNS_DETAIL=\"${cgns_detail}\"")

# Where the installed binary finds the plot scripts and the Python package: PREFIX/share/aerobif,
# relative to PREFIX/bin (rundir/plotting.cpp), so that an installed tree can be moved.
if(IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(aerobif_data_from_bin "${CMAKE_INSTALL_DATADIR}/aerobif")
else()
  file(RELATIVE_PATH aerobif_data_from_bin /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_DATADIR}/aerobif)
endif()
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/rundir/plotting.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             "AEROBIF_INSTALL_DATA_DIR=\"${aerobif_data_from_bin}\"")

add_executable(aerobif ${CMAKE_CURRENT_SOURCE_DIR}/aerobif/main.cpp)
target_link_libraries(aerobif PRIVATE aerobif_lib)

# ---- install: the command and what it reads at run time (README "Install") ----
install(TARGETS aerobif RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
file(GLOB AEROBIF_PLOT_SCRIPTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.py)
install(PROGRAMS ${AEROBIF_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/aerobif/plot COMPONENT runtime)
# The Python package (pip install ./python, or PYTHONPATH=PREFIX/share/aerobif/python).
if(EXISTS ${PROJECT_SOURCE_DIR}/python/aerobif)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/aerobif DESTINATION ${CMAKE_INSTALL_DATADIR}/aerobif/python
          COMPONENT runtime PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
endif()

# The man page and the bash completion, generated from the built binary's --help (Python 3 of
# the standard library): tools/install/aerobif_help.py.
find_program(AEROBIF_DOC_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT AEROBIF_DOC_PYTHON)
  find_program(AEROBIF_DOC_PYTHON NAMES python3 REQUIRED)
endif()
set(aerobif_gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(aerobif_help_script ${CMAKE_CURRENT_SOURCE_DIR}/install/aerobif_help.py)
add_custom_command(OUTPUT ${aerobif_gen}/aerobif.1
                   COMMAND ${AEROBIF_DOC_PYTHON} ${aerobif_help_script} man $<TARGET_FILE:aerobif> ${aerobif_gen}/aerobif.1
                   DEPENDS aerobif ${aerobif_help_script} COMMENT "aerobif: man page from --help" VERBATIM)
add_custom_command(OUTPUT ${aerobif_gen}/aerobif.bash-completion
                   COMMAND ${AEROBIF_DOC_PYTHON} ${aerobif_help_script} bash $<TARGET_FILE:aerobif>
                           ${aerobif_gen}/aerobif.bash-completion
                   DEPENDS aerobif ${aerobif_help_script} COMMENT "aerobif: bash completion from --help" VERBATIM)
add_custom_target(aerobif_help_files ALL DEPENDS ${aerobif_gen}/aerobif.1 ${aerobif_gen}/aerobif.bash-completion)
install(FILES ${aerobif_gen}/aerobif.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
install(FILES ${aerobif_gen}/aerobif.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME aerobif COMPONENT runtime)
