# FindIpopt: the Ipopt interior-point optimiser (COIN-OR, EPL), found through pkg-config (ipopt.pc;
# Debian: coinor-libipopt-dev, which installs it in /usr/lib/pkgconfig).
#   find_package(Ipopt REQUIRED)  ->  imported target Ipopt::Ipopt, Ipopt_VERSION
# Only libipopt itself is linked: the shared library brings its own dependencies (MUMPS, LAPACK);
# the static-link list of ipopt.pc is not used.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(PC_IPOPT QUIET ipopt)
endif()
find_path(Ipopt_INCLUDE_DIR NAMES IpIpoptApplication.hpp
          HINTS ${PC_IPOPT_INCLUDE_DIRS} PATH_SUFFIXES coin coin-or)
find_library(Ipopt_LIBRARY NAMES ipopt HINTS ${PC_IPOPT_LIBRARY_DIRS})
set(Ipopt_VERSION ${PC_IPOPT_VERSION})
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Ipopt REQUIRED_VARS Ipopt_LIBRARY Ipopt_INCLUDE_DIR VERSION_VAR Ipopt_VERSION)
if(Ipopt_FOUND AND NOT TARGET Ipopt::Ipopt)
  add_library(Ipopt::Ipopt UNKNOWN IMPORTED)
  set_target_properties(Ipopt::Ipopt PROPERTIES IMPORTED_LOCATION "${Ipopt_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${Ipopt_INCLUDE_DIR}")
  # Ipopt 3.11's headers need HAVE_CSTDDEF (ipopt.pc's Cflags) to find size_t.
  set(_ipopt_defs ${PC_IPOPT_CFLAGS_OTHER})
  list(FILTER _ipopt_defs INCLUDE REGEX "^-D")
  list(TRANSFORM _ipopt_defs REPLACE "^-D" "")
  if(NOT _ipopt_defs)
    set(_ipopt_defs HAVE_CSTDDEF)
  endif()
  set_target_properties(Ipopt::Ipopt PROPERTIES INTERFACE_COMPILE_DEFINITIONS "${_ipopt_defs}")
endif()
mark_as_advanced(Ipopt_INCLUDE_DIR Ipopt_LIBRARY)
