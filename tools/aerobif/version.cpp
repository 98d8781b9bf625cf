#include "aerobif/version.hpp"

#include <fmt/format.h>

#include "aerobif/rundir/plotting.hpp"

// AEROBIF_VERSION and the AEROBIF_WITH_* / AEROBIF_*_DETAIL strings come from tools/CMakeLists.txt
// (configure time); build_info::git_commit from the file cmake/aerobifGitCommit.cmake writes at
// every build.
namespace aerobif {
namespace build_info {
extern const char* const git_commit;
}

std::string version() { return AEROBIF_VERSION; }

std::string git_commit() { return build_info::git_commit; }

std::vector<BuildFeature> build_features() {
  return {
      {.name = "MPI", .built = AEROBIF_BUILT_WITH_MPI != 0, .detail = AEROBIF_MPI_DETAIL},
      {.name = "CGNS", .built = AEROBIF_BUILT_WITH_CGNS != 0, .detail = AEROBIF_CGNS_DETAIL},
  };
}

std::string version_report() {
  std::string out = fmt::format("aerobif {}\ncommit: {}\n", version(), git_commit());
  for (const BuildFeature& f : build_features())
    out += fmt::format("{}: {}{}\n", f.name, f.built ? "yes" : "no", f.detail.empty() ? "" : " (" + f.detail + ")");
  out += fmt::format("plot scripts: {}\n", plot_script_dir().string());
  const auto py = python_package_dir();
  out += fmt::format("python package: {}", py.empty() ? std::string("not found") : py.string());
  return out;
}

}  // namespace aerobif
