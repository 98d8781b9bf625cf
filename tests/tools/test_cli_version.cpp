// aerobif --version (version, git commit, optional parts, plot directories) and where the plot
// scripts and the Python package are taken from (rundir/plotting.cpp). The installed tree is
// checked by tests/install/check_install.py; these run the build tree's binary.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <regex>

#include "cli_cases.hpp"
#include "cli_harness.hpp"

using clitest::Scratch;

namespace {
/// Sets (or with nullopt removes) an environment variable for the scope, then restores it.
class EnvVar {
 public:
  EnvVar(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value->c_str(), 1);
    else ::unsetenv(name);
  }
  ~EnvVar() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// The value of "KEY: value" in `text`, or nullopt.
std::optional<std::string> field(const std::string& text, const std::string& key) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex("(^|\n)" + key + ": ([^\n]*)"))) return m[2].str();
  return std::nullopt;
}

/// Exit status of a shell command.
int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST_CASE("version gives the project version - the git commit and MPI and CGNS yes or no") {
  Scratch s("version");
  const EnvVar no_plot_dir("AEROBIF_PLOT_DIR", std::nullopt);
  const auto r = s.run("--version");
  CHECK(r.code == 0);
  CHECK(r.out.rfind(std::string("aerobif ") + AEROBIF_VERSION + "\n", 0) == 0);
  const auto commit = field(r.out, "commit");
  REQUIRE(commit);
  CAPTURE(*commit);
  const bool source_in_git = shell(std::string("git -C '") + AEROBIF_SOURCE_DIR + "' rev-parse HEAD >/dev/null 2>&1") == 0;
  if (source_in_git) {
    // The commit the binary was built from is a commit of the source tree's repository (HEAD may
    // have moved on since the build).
    REQUIRE(std::regex_match(*commit, std::regex("[0-9a-f]{12}(-dirty)?")));
    CHECK(shell(std::string("git -C '") + AEROBIF_SOURCE_DIR + "' cat-file -e " + commit->substr(0, 12) +
                "^{commit} 2>/dev/null") == 0);
  } else {
    CHECK(*commit == "unknown");
  }
  for (const char* part : {"MPI", "CGNS"}) {
    CAPTURE(part);
    const auto v = field(r.out, part);
    REQUIRE(v);
    CHECK((v->rfind("yes", 0) == 0 || v->rfind("no", 0) == 0));
  }
  // The build tree's binary has no PREFIX/share/aerobif/plot next to it: the source tree's scripts.
  CHECK(field(r.out, "plot scripts") == std::string(AEROBIF_SOURCE_DIR) + "/tools/plot");
}

TEST_CASE("AEROBIF_PLOT_DIR names the plot scripts and its sibling python directory goes first on PYTHONPATH") {
  Scratch s("plotdir");
  // An installed-style tree share/aerobif/{plot,python/aerobif} with a plot script that records
  // the PYTHONPATH it was started with.
  const auto plot = s.dir / "share" / "aerobif" / "plot";
  const auto python = s.dir / "share" / "aerobif" / "python";
  clitest::fs::create_directories(plot);
  clitest::fs::create_directories(python / "aerobif");
  s.write("share/aerobif/python/aerobif/__init__.py", "");
  s.write("share/aerobif/plot/plot_diagram.py",
          "import os, sys\nopen(os.path.join(os.path.dirname(__file__), 'pythonpath.txt'), 'w')"
          ".write(os.environ.get('PYTHONPATH', '<unset>'))\n");
  s.write("case.toml", clitest::kBrusselatorCase);
  const EnvVar plot_dir("AEROBIF_PLOT_DIR", plot.string());
  {
    const auto r = s.run("--version");
    CHECK(field(r.out, "plot scripts") == plot.string());
    CHECK(field(r.out, "python package") == python.string());
  }
  SUBCASE("without a PYTHONPATH of the user's: the package directory alone") {
    const EnvVar user("PYTHONPATH", std::nullopt);
    const auto r = s.run("diagram case.toml --out run --quiet");
    CHECK(r.code == 0);
    CHECK(clitest::slurp(plot / "pythonpath.txt") == python.string());
  }
  SUBCASE("with the user's PYTHONPATH: the package directory, then the user's") {
    const EnvVar user("PYTHONPATH", std::string("/opt/mine:/opt/other"));
    const auto r = s.run("diagram case.toml --out run --quiet");
    CHECK(r.code == 0);
    CHECK(clitest::slurp(plot / "pythonpath.txt") == python.string() + ":/opt/mine:/opt/other");
  }
}
