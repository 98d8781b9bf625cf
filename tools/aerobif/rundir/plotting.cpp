#include "aerobif/rundir/plotting.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <sys/wait.h>

namespace aerobif {
namespace fs = std::filesystem;

fs::path plot_script_dir() {
  if (const char* d = std::getenv("AEROBIF_PLOT_DIR")) return d;
  return fs::path(AEROBIF_SOURCE_DIR) / "tools" / "plot";
}

namespace {
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  const char* env = std::getenv("AEROBIF_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  if (!fs::exists(python)) return fmt::format("no plot: {} not found (set AEROBIF_PYTHON)", python);
  const fs::path path = plot_script_dir() / script;
  if (!fs::exists(path)) return fmt::format("no plot: script {} not found", path.string());
  std::string cmd = quote(python) + " " + quote(path.string());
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
