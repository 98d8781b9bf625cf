#include "aerobif/rundir/plotting.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <sys/wait.h>
#include <system_error>

// AEROBIF_INSTALL_DATA_DIR (tools/CMakeLists.txt): PREFIX/share/aerobif relative to PREFIX/bin
// ("../share/aerobif"), or absolute when CMAKE_INSTALL_DATADIR is; AEROBIF_SOURCE_DIR: the source
// tree this binary was built from.
namespace aerobif {
namespace fs = std::filesystem;

namespace {
/// PREFIX/share/aerobif for an executable PREFIX/bin/aerobif ("" if /proc/self/exe is unreadable).
fs::path installed_data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const fs::path data = fs::path(AEROBIF_INSTALL_DATA_DIR);
  return (data.is_absolute() ? data : exe.parent_path() / data).lexically_normal();
}

bool is_dir(const fs::path& p) {
  std::error_code ec;
  return !p.empty() && fs::is_directory(p, ec);
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

fs::path plot_script_dir() {
  if (const char* d = std::getenv("AEROBIF_PLOT_DIR"); d && *d) return d;
  const fs::path installed = installed_data_dir();
  if (is_dir(installed / "plot")) return installed / "plot";
  return fs::path(AEROBIF_SOURCE_DIR) / "tools" / "plot";
}

fs::path python_package_dir() {
  const fs::path plots = plot_script_dir().lexically_normal();
  const fs::path installed = installed_data_dir();
  for (const fs::path& dir : {plots.parent_path() / "python", plots.parent_path().parent_path() / "python",
                              installed.empty() ? fs::path() : installed / "python",
                              fs::path(AEROBIF_SOURCE_DIR) / "python"})
    if (is_dir(dir / "aerobif")) return dir.lexically_normal();
  return {};
}

std::string run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("AEROBIF_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  if (!fs::exists(python)) return fmt::format("no plot: {} not found (set AEROBIF_PYTHON)", python);
  const fs::path path = plot_script_dir() / script;
  if (!fs::exists(path)) return fmt::format("no plot: script {} not found", path.string());
  // The package first, the user's own path after it (an empty PYTHONPATH adds nothing: a
  // trailing ':' would put the working directory on the path).
  std::string cmd;
  if (const fs::path package = python_package_dir(); !package.empty()) {
    const char* user = std::getenv("PYTHONPATH");
    cmd = "PYTHONPATH=" + quote(package.string() + (user && *user ? ":" + std::string(user) : "")) + " ";
  }
  cmd += quote(python) + " " + quote(path.string());
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " 2>&1";
  std::string output;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return "no plot: could not start python";
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = pclose(pipe);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == 0) return "";
  while (!output.empty() && output.back() == '\n') output.pop_back();
  const auto last = output.rfind('\n');
  const std::string tail = last == std::string::npos ? output : output.substr(last + 1);
  if (code == 4) return "no plot: " + tail;  // the script's own "matplotlib missing" exit
  return fmt::format("no plot: {} failed ({})", script, tail);
}

}  // namespace aerobif
