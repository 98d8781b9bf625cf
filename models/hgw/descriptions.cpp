#include "models/hgw/descriptions.hpp"

namespace models::hgw {

const std::vector<ParameterInfo>& parameter_info() {
  // Ranges: check_parameters() in parameters.cpp (the bounds keep the matrices finite in double).
  static const std::vector<ParameterInfo> info{
      {"V", "m/s", "free-stream speed", "(0, 1e4]"},
      {"beta_eta", "-", "in-plane over out-of-plane bending stiffness, D_eta / D_zeta", "[1e-6, 1e6]"},
      {"L", "m", "semi-span (length of the cantilever)", "[1e-3, 1e5]"},
      {"alpha0_deg", "deg", "root angle of attack (replaced by the trim angle when trim = true)", "(-90, 90)"},
      {"rho", "kg/m^3", "air density (atmosphere = \"fixed\"; > 0 with trim)", "[0, 1e4]"},
      {"altitude", "m", "altitude in the ISA troposphere (atmosphere = \"isa\")", "[-1000, 11000] with isa, else unused"},
      {"b", "m", "semichord", "[1e-4, 1e3]"},
      {"m", "kg/m", "mass per unit span", "[1e-6, 1e8]"},
      {"D_zeta", "N*m^2", "out-of-plane bending stiffness EI", "[1e-6, 1e15]"},
      {"D_xi", "N*m^2", "torsional stiffness GJ", "[1e-6, 1e15]"},
      {"I_xi", "kg*m", "pitch inertia per unit span about the elastic axis", "[1e-12, 1e9], > m (x_cg - x_ea)^2"},
      {"I_eta", "kg*m", "rotary inertia per unit span of the in-plane bending slope w' (term I_eta w_t'^2 / 2)", "[0, 1e9]"},
      {"I_zeta", "kg*m", "rotary inertia per unit span of the out-of-plane bending slope v' (term I_zeta v_t'^2 / 2)", "[0, 1e9]"},
      {"x_ea", "m", "elastic axis aft of the leading edge", "(0, 2b)"},
      {"x_cg", "m", "centre of gravity aft of the leading edge", "(0, 2b)"},
      {"CLa", "1/rad", "lift-curve slope C_L_alpha", "[0, 1e3] (> 0 with trim)"},
      {"alpha_s_deg", "deg", "stall angle: the peak of C_L(alpha) = CLa alpha - CL3 alpha^3", "(0, 90)"},
      {"CD0", "-", "drag coefficient at zero lift", "[0, 1e3]"},
      {"CD2", "-", "quadratic drag coefficient, C_D = CD0 + CD2 alpha^2", "[0, 1e3]"},
      {"zeta", "-", "structural damping ratio of every in-vacuo mode", "[0, 1)"},
      {"W_eff", "N", "effective weight the lift carries in trim (trim = true)", "[0, 1e12]"},
  };
  return info;
}

const std::vector<OptionInfo>& option_info() {
  static const std::vector<OptionInfo> info{
      {"preset", "string", "\"hgw\", \"hgw20\", \"goland\"", "\"hgw\"",
       "parameter defaults: HGW L = 100 ft, HGW L = 20 ft, or the classical Goland wing"},
      {"modes_v", "integer", "[0, 40]", "4", "out-of-plane bending modes (clamped-free beam modes)"},
      {"modes_w", "integer", "[0, 40]", "4", "in-plane bending modes"},
      {"modes_phi", "integer", "[0, 40]", "4", "torsion modes (sine modes); at least one mode in all"},
      {"quadrature_points", "integer", "[1, 2000], > largest mode count", "24", "spanwise Gauss-Legendre points"},
      {"aero", "string", "\"quasi_steady_theodorsen\", \"relative_wind\", \"qs0\"", "\"quasi_steady_theodorsen\"",
       "aerodynamic variant (docs/wing-model.md, Aerodynamics)"},
      {"trim", "boolean", "true, false", "false", "root angle alpha0(V) = W_eff / (rho V^2 b CLa L) instead of alpha0_deg"},
      {"atmosphere", "string", "\"fixed\", \"isa\"", "\"fixed\"", "air density: rho, or the ISA density at altitude"},
  };
  return info;
}

const std::vector<MonitorInfo>& monitor_info() {
  static const std::vector<MonitorInfo> info{
      {"v_mid", "m", "out-of-plane displacement at mid-span, v(L/2)"},
      {"v_tip", "m", "out-of-plane tip displacement, v(L)"},
      {"w_tip", "m", "in-plane tip displacement, w(L)"},
      {"phi_tip_deg", "deg", "tip twist, phi(L)"},
  };
  return info;
}

}  // namespace models::hgw
