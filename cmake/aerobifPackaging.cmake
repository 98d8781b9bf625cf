# Debian packages of an aerobif build (CPack):  cd build && cpack -G DEB
#   aerobif_VERSION_ARCH.deb      the command, plot scripts, Python package, cases, docs, man page, completion
#   aerobif-dev_VERSION_ARCH.deb  headers, static libraries and the CMake package (find_package(aerobif))
# The command's Depends come from dpkg-shlibdeps (package dpkg-dev) on bin/aerobif: the Debian
# runtime packages of exactly the shared libraries it links (fmt, SUNDIALS, NLopt, Ipopt, CGNS, Open MPI).
set(CPACK_PACKAGE_NAME aerobif)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "aerobif")
set(CPACK_PACKAGE_CONTACT "aerobif developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Nonlinear aeroelastic stability of very flexible wings (bifurcation analysis)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
       "aerobif continues equilibria and limit cycles of aeroelastic models: flutter (Hopf) points with\n"
       "their criticality, LCO branches with Floquet stability, two-parameter curves, time integration,\n"
       "flutter-margin optimisation and an Euler CFD verifier.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # aerobif_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME aerobif)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# Plots: /usr/bin/python3 with matplotlib; the Python package (share/aerobif/python) reads runs
# into numpy arrays and pandas DataFrames.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, python3-pandas")
# gmsh meshes the cfd cases (run as a program); mpiexec runs aerobif cfd on several ranks.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "gmsh, openmpi-bin")
# (CPack puts CPACK_PACKAGE_DESCRIPTION_SUMMARY first, as the synopsis of both packages.)
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")

set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME aerobif-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
# What find_package(aerobif) finds in turn (cmake/aerobifConfig.cmake.in) and what the static
# libraries link.
set(aerobif_dev_depends "aerobif (= ${PROJECT_VERSION}), libeigen3-dev, libfmt-dev, libsundials-dev")
if(AEROBIF_CONFIG_WITH_MPI)
  string(APPEND aerobif_dev_depends ", libopenmpi-dev")
endif()
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  string(APPEND aerobif_dev_depends ", libcgns-dev")
endif()
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS "${aerobif_dev_depends}")
string(CONCAT CPACK_DEBIAN_DEVELOPMENT_DESCRIPTION
       "The C++ libraries of aerobif: the continuation engine (cont_core, cont_integrate), the models\n"
       "and the CFD verifier, static, with their headers and a CMake package: find_package(aerobif).")

include(CPack)
cpack_add_component(runtime DISPLAY_NAME "aerobif command")
cpack_add_component(development DISPLAY_NAME "aerobif libraries and headers" DEPENDS runtime)
