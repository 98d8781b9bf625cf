// Helpers of the optimisation tests: case files written to a scratch directory, the HGW 2+2+2
// case (targets.md row 17: flutter at 18.18503 m/s) with an [optimize] table, and closed-form
// user models whose flutter (Hopf) value is a known function of the design.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace optest {
namespace fs = std::filesystem;

/// A case file in a fresh scratch directory, removed at the end.
class CaseFile {
 public:
  CaseFile(const std::string& name, const std::string& text)
      : dir_(fs::temp_directory_path() / ("aerobif-opt-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "case.toml") << text;
  }
  ~CaseFile() { fs::remove_all(dir_); }
  std::string path() const { return (dir_ / "case.toml").string(); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

/// The HGW, L = 100 ft, beta_eta = 144, alpha0 = 0, zeta = 0.003, 2+2+2 modes, V in [6.096, 40].
inline std::string hgw_case(const std::string& optimize_table) {
  return R"toml([model]
builtin = "hgw"
[model.parameters]
zeta = 0.003
[model.options]
modes_v = 2
modes_w = 2
modes_phi = 2
[continuation]
parameter = "V"
range = [6.096, 40.0]
)toml" + optimize_table;
}

/// Flutter at p = 2 − (a − 0.3)² − 2(b − 0.6)² (ω = 1, l1 < 0): max_flutter optimum a = 0.3, b = 0.6, p = 2.
inline std::string quadratic_case(const std::string& optimize_table) {
  return R"toml([model]
states = ["x", "y"]
[model.parameters]
p = 0.0
a = 0.8
b = 0.1
[model.equations]
x = "(p - (2 - (a - 0.3)^2 - 2*(b - 0.6)^2))*x - y - x*(x^2 + y^2)"
y = "x + (p - (2 - (a - 0.3)^2 - 2*(b - 0.6)^2))*y - y*(x^2 + y^2)"
[continuation]
parameter = "p"
range = [0.0, 4.0]
)toml" + optimize_table;
}

/// Flutter at p = 1 + a + b, l1 ∝ (a − 0.4): min a² + b² with p ≥ 2 and l1 ≤ 0 has its optimum at
/// a = 0.4, b = 0.6 (cost 0.52) with both constraints active.
inline std::string constrained_case(const std::string& method) {
  return R"toml([model]
states = ["x", "y"]
[model.parameters]
p = 0.0
a = 0.2
b = 0.9
[model.equations]
x = "(p - 1 - a - b)*x - y + (a - 0.4)*x*(x^2 + y^2)"
y = "x + (p - 1 - a - b)*y + (a - 0.4)*y*(x^2 + y^2)"
[continuation]
parameter = "p"
range = [0.0, 4.0]
[optimize]
objective = "min_cost"
cost = "a^2 + b^2"
v_required = 2.0
supercritical = true
method = ")toml" + method + R"toml("
[optimize.design]
a = { bounds = [0.0, 1.0] }
b = { bounds = [0.0, 1.0] }
)toml";
}

/// Two oscillators: mode 1 flutters at p = 1 + a (ω = 1), mode 2 at p = 2 − a (ω = 3). The flutter
/// speed min(1 + a, 2 − a) has its maximum 1.5 at the mode switch a = 0.5, where a warm start on
/// one mode finds the other unstable below it.
inline std::string mode_switch_case(const std::string& method) {
  return R"toml([model]
states = ["x1", "y1", "x2", "y2"]
[model.parameters]
p = 0.0
a = 0.1
[model.equations]
x1 = "(p - 1 - a)*x1 - y1 - x1*(x1^2 + y1^2)"
y1 = "x1 + (p - 1 - a)*y1 - y1*(x1^2 + y1^2)"
x2 = "(p - 2 + a)*x2 - 3*y2 - x2*(x2^2 + y2^2)"
y2 = "3*x2 + (p - 2 + a)*y2 - y2*(x2^2 + y2^2)"
[continuation]
parameter = "p"
range = [0.0, 4.0]
[optimize]
objective = "max_flutter"
method = ")toml" + method + R"toml("
[optimize.design]
a = { bounds = [0.0, 1.0] }
)toml";
}

}  // namespace optest
