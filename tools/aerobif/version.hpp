// Version of the aerobif tools: the project version, the git commit it was built from and the
// optional parts built in (`aerobif --version`, and the aerobif_version of every run's JSON).
#pragma once
#include <string>
#include <vector>

namespace aerobif {

/// "0.1.0" — the project version from CMake (project(aerobif VERSION ...)).
std::string version();

/// The git commit of the source tree at build time, "5bd56e8005ab" (12 hex digits), with
/// "-dirty" when tracked files had been changed; "unknown" when built outside git.
std::string git_commit();

/// An optional part of the build (a CMake option or a library found at configure time).
struct BuildFeature {
  std::string name;    ///< "MPI", "CGNS"
  bool built = false;  ///< compiled in
  std::string detail;  ///< what was found ("MPI 3.1, /usr/bin/mpiexec") or why it is not there
};

/// Every optional part, built in or not: MPI (aerobif cfd on ranks), CGNS (cfd solution output).
std::vector<BuildFeature> build_features();

/// The text of `aerobif --version`: version, commit, optional parts, where the plot scripts and
/// the Python package are found (multi-line, no trailing newline).
std::string version_report();

}  // namespace aerobif
