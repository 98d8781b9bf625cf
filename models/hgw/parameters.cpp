#include "models/hgw/parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "models/hgw/atmosphere.hpp"

namespace models::hgw {

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names{
      "V",    "beta_eta", "L",      "alpha0_deg", "rho",  "altitude",    "b",
      "m",    "D_zeta",   "D_xi",   "I_xi",       "I_eta", "I_zeta",     "x_ea",
      "x_cg", "CLa",      "alpha_s_deg", "CD0",   "CD2",  "zeta",        "W_eff"};
  return names;
}

const std::vector<std::string>& parameter_units() {
  static const std::vector<std::string> units{
      "m/s", "-",     "m",     "deg",   "kg/m^3", "m",   "m",
      "kg/m", "N*m^2", "N*m^2", "kg*m", "kg*m",   "kg*m", "m",
      "m",   "1/rad", "deg",   "-",     "-",      "-",   "N"};
  return units;
}

Eigen::VectorXd preset_parameters(const std::string& preset) {
  Eigen::VectorXd p(kNumParams);
  // [C07] Table 1 (hgw-model.md §e); aerodynamic constants of §c.
  p[kV] = 10.0;
  p[kBetaEta] = 144.0;
  p[kL] = 30.48;  // 100 ft
  p[kAlpha0Deg] = 0.0;
  p[kRho] = 1.225;
  p[kAltitude] = 0.0;
  p[kB] = 0.9144;  // 3 ft
  p[kM] = 538.57;
  p[kDZeta] = 9.772e6;
  p[kDXi] = 9.871e5;
  p[kIXi] = 111.955;
  p[kIEta] = 0.0;
  p[kIZeta] = 0.0;
  p[kXEa] = 0.6096;  // 1/3 chord
  p[kXCg] = 0.792;
  p[kCLa] = 2.0 * std::numbers::pi;
  p[kAlphaSDeg] = 15.0;
  p[kCD0] = 0.01;
  p[kCD2] = 0.0;
  p[kZeta] = 0.0;
  p[kWEff] = 0.0;
  if (preset == "hgw") return p;
  if (preset == "hgw20") {
    p[kL] = 6.096;  // 20 ft, [C07] Table 1
    return p;
  }
  if (preset == "goland") {
    // Goland (1945): c = 6 ft, EA at one third of the chord ("33 %"), CG 0.1c aft of it,
    // m = 0.746 slug/ft, I_α = 1.943 slug·ft²/ft, EI = 23.66e6 lb·ft², GJ = 2.39e6 lb·ft²
    // (hgw-model.md §e). The EA is at exactly c/3 (a = −1/3, as for the HGW, which is "the Goland
    // stiffness and geometry"): this is what reproduces the spec's reference flutter numbers
    // (Theodorsen k-method 136.0 m/s, k = 0.471; C = 1: 62.08 m/s); with 0.33c and 0.43c they
    // come out at 136.95 and 64.52 m/s instead (tests/hgw/test_hopf.cpp).
    // In-plane stiffness is not part of the classical data: β_η = 144 as for the HGW; it does not
    // enter the α0 = 0 linear flutter.
    const double c = 1.8288;
    p[kL] = 6.096;
    p[kB] = 0.5 * c;
    p[kM] = 35.71;
    p[kDZeta] = 9.77e6;
    p[kDXi] = 0.987e6;
    p[kIXi] = 8.64;
    p[kXEa] = c / 3.0;
    p[kXCg] = c / 3.0 + 0.1 * c;
    p[kV] = 100.0;
    return p;
  }
  throw std::invalid_argument("model.options.preset: must be \"hgw\", \"hgw20\" or \"goland\", got \"" +
                              preset + "\"");
}

namespace {
std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
/// "L: must lie in [0.001, 100000] m (got 1e-300): outside it the model's matrices overflow or lose all precision"
std::string fmt_range(const std::string& name, double lo, double hi, bool lo_open, double v, const std::string& unit) {
  return name + ": must lie in " + (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + "]" + unit +
         " (got " + number_text(v) + "): outside it the model's matrices overflow or lose all precision";
}
}  // namespace

std::string check_parameters(const Eigen::Ref<const Eigen::VectorXd>& p, bool trim, bool isa) {
  const auto& n = parameter_names();
  if (p.size() != kNumParams)
    return "p: expected " + std::to_string(kNumParams) + " parameters, got " + std::to_string(p.size());
  for (int i = 0; i < kNumParams; ++i)
    if (!std::isfinite(p[i])) return n[i] + ": must be finite";
  auto positive = [&](int i) -> std::string { return p[i] > 0.0 ? "" : n[i] + ": must be > 0"; };
  auto nonneg = [&](int i) -> std::string { return p[i] >= 0.0 ? "" : n[i] + ": must be >= 0"; };
  for (int i : {kV, kBetaEta, kL, kB, kM, kDZeta, kDXi, kIXi})
    if (auto r = positive(i); !r.empty()) return r;
  for (int i : {kIEta, kIZeta, kCLa, kCD0, kCD2, kZeta, kWEff})
    if (auto r = nonneg(i); !r.empty()) return r;
  // Scales the model's matrices can carry: the beam terms go as D/L^3, m*L, I/L, the aerodynamic
  // ones as rho*V^2*b*L; far outside these ranges they overflow or lose every digit in double
  // (L = 1e-300 gives an infinite stiffness matrix). Generous bounds around any real wing.
  struct Range {
    int i;
    double lo, hi;
    bool lo_open;  ///< true: lo itself excluded ("> lo")
  };
  for (const Range& r : {Range{kV, 0.0, 1e4, true}, Range{kBetaEta, 1e-6, 1e6, false}, Range{kL, 1e-3, 1e5, false},
                         Range{kB, 1e-4, 1e3, false}, Range{kM, 1e-6, 1e8, false}, Range{kDZeta, 1e-6, 1e15, false},
                         Range{kDXi, 1e-6, 1e15, false}, Range{kIXi, 1e-12, 1e9, false}, Range{kIEta, 0.0, 1e9, false},
                         Range{kIZeta, 0.0, 1e9, false}, Range{kRho, 0.0, 1e4, false}, Range{kCLa, 0.0, 1e3, false},
                         Range{kCD0, 0.0, 1e3, false}, Range{kCD2, 0.0, 1e3, false}, Range{kWEff, 0.0, 1e12, false}})
    if (p[r.i] > r.hi || (r.i != kRho && p[r.i] < r.lo) || (r.lo_open && p[r.i] <= r.lo)) {
      const std::string unit = parameter_units()[r.i] == "-" ? "" : " " + parameter_units()[r.i];
      return fmt_range(n[r.i], r.lo, r.hi, r.lo_open, p[r.i], unit);
    }
  if (!isa && p[kRho] < 0.0) return "rho: must be >= 0";
  if (isa && !(p[kAltitude] >= kIsaMinAltitude && p[kAltitude] <= kIsaMaxAltitude))
    return "altitude: must lie in the ISA troposphere [-1000, 11000] m";
  if (trim && !isa && p[kRho] <= 0.0) return "rho: must be > 0 in trim mode";
  if (trim && p[kCLa] <= 0.0) return "CLa: must be > 0 in trim mode";
  if (!(p[kXEa] > 0.0 && p[kXEa] < 2.0 * p[kB])) return "x_ea: must lie inside the chord (0, 2b)";
  if (!(p[kXCg] > 0.0 && p[kXCg] < 2.0 * p[kB])) return "x_cg: must lie inside the chord (0, 2b)";
  if (!(p[kAlphaSDeg] > 0.0 && p[kAlphaSDeg] < 90.0)) return "alpha_s_deg: must lie in (0, 90)";
  if (std::abs(p[kAlpha0Deg]) >= 90.0) return "alpha0_deg: must lie in (-90, 90)";
  if (p[kZeta] >= 1.0) return "zeta: must be < 1";
  const double e = p[kXCg] - p[kXEa];
  if (p[kIXi] <= p[kM] * e * e)
    return "I_xi: must exceed m*(x_cg - x_ea)^2 (the section mass matrix must be positive definite)";
  return "";
}

Resolved resolve(const Eigen::Ref<const Eigen::VectorXd>& p, bool trim, bool isa) {
  constexpr double deg = std::numbers::pi / 180.0;
  Resolved r{};
  r.V = p[kV];
  r.L = p[kL];
  r.b = p[kB];
  r.m = p[kM];
  r.rho = isa ? isa_density(p[kAltitude]) : p[kRho];
  r.D_zeta = p[kDZeta];
  r.D_eta = p[kBetaEta] * p[kDZeta];
  r.D_xi = p[kDXi];
  r.I_xi = p[kIXi];
  r.I_eta = p[kIEta];
  r.I_zeta = p[kIZeta];
  r.a = p[kXEa] / p[kB] - 1.0;
  r.e = p[kXCg] - p[kXEa];
  r.CLa = p[kCLa];
  const double as = p[kAlphaSDeg] * deg;
  r.CL3 = p[kCLa] / (3.0 * as * as);  // peak of C_L at α_s
  r.CD0 = p[kCD0];
  r.CD2 = p[kCD2];
  r.alpha0 = trim ? p[kWEff] / (r.rho * r.V * r.V * r.b * r.CLa * r.L) : p[kAlpha0Deg] * deg;
  r.zeta = p[kZeta];
  return r;
}

}  // namespace models::hgw
