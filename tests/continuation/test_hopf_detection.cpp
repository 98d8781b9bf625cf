// Hopf detection on equilibrium branches where a count of unstable complex eigenvalues misses
// or invents Hopf points (issue 13, classes 1-4 and 7), each at the step sizes a case file gets
// by default (ds = 1 %, ds_max = 5 % of the parameter range: tools/aerobif/input/case_file.cpp), on
// problems with closed-form Hopf points.
// Tolerances: located points to 1e-8 in p (the location tolerance is 1e-11 in arclength, and
// mission.md asks 1e-6); omega to 1e-6 relative (it is read off the spectrum at the located point,
// whose eigenvalues move by O(1e-11) there), checked by CHECK_REL (tests/approx_rel.hpp): doctest's
// Approx tolerance is epsilon·(1 + |x|), absolute for the small frequencies here.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <functional>

#include <cont/equilibrium_run.hpp>

#include "tests/approx_rel.hpp"

using namespace cont;

namespace {
/// The settings `aerobif diagram` gives a case with this parameter range.
Settings case_file_defaults(double lo, double hi) {
  Settings s;
  const double width = hi - lo;
  s.ds = 0.01 * width;
  s.ds_max = 0.05 * width;
  s.ds_min = 1e-9 * std::max(1.0, width);
  s.p_min = lo;
  s.p_max = hi;
  return s;
}

EquilibriumRun run_model(std::shared_ptr<System> sys, double p0, const Vec& guess,
                         const Settings& s) {
  Vec params(1);
  params << p0;
  EquilibriumProblem prob(sys, params, 0);
  Labeler labels;
  return run_equilibria(prob, s, labels, start_from_guess(prob, guess, s));
}

std::vector<const SpecialPoint*> all_of(const EquilibriumRun& r, PointType t) {
  std::vector<const SpecialPoint*> out;
  for (const auto& b : r.branches)
    for (const auto* sp : b.special_points(t)) out.push_back(sp);
  return out;
}

/// Oscillator with a small frequency and a destabilising cubic damping:
///   x' = y,  y' = −ω² x + (μ − μ0) y + x² y.
/// Hopf at μ = μ0 with frequency ω; the pair is complex only for |μ − μ0| < 2ω, far less than a
/// step. Averaging gives ṙ = ((μ−μ0)/2) r + r³/8 (in the coordinates ωx, y): subcritical, l1 > 0.
struct SlowSubcriticalOscillator {
  double omega = 2e-3, mu0 = 0.3;
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = -omega * omega * u[0] + (p[0] - mu0) * u[1] + u[0] * u[0] * u[1];
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    J << 0.0, 1.0, -omega * omega + 2 * u[0] * u[1], p[0] - mu0 + u[0] * u[0];
  }
};

/// Liénard system with a Hopf point just before a fold:
///   x' = y,  y' = x − x³ − μ + (x_H − x) y.
/// Equilibria μ = x − x³; Jacobian [[0, 1], [1 − 3x², x_H − x]]: Hopf at x = x_H (trace 0)
/// where 1 − 3x_H² < 0, ω² = 3x_H² − 1; fold at x_F = 1/√3. Started at large x, the branch
/// meets the Hopf point at μ_H = x_H − x_H³ and then the fold at μ_F = 2/(3√3), 9e-4 later in μ:
/// between them the unstable focus turns into a node, so the pair is complex-unstable over a
/// sliver of the branch only.
struct HopfBeforeFold {
  double xH = 0.6;
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = u[0] - u[0] * u[0] * u[0] - p[0] + (xH - u[0]) * u[1];
  }
  void jacobian(CVecRef u, CVecRef, MatRef J) const {
    J << 0.0, 1.0, 1.0 - 3 * u[0] * u[0] - u[1], xH - u[0];
  }
};

/// Hopf normal form whose growth rate a(μ) is supplied, in coordinates mixed with a fast stable
/// mode z (rate −K) by a fixed rotation, so that no state is the fast one alone:
///   (x, y, z) = R (ξ, η, ζ),  ξ' = a ξ − ω η + σ ξ ρ²,  η' = ω ξ + a η + σ η ρ²,  ζ' = −K ζ.
struct MixedHopf {
  double omega = 1.0, sigma = -1.0, K = 0.0;
  std::function<double(double)> a;
  std::vector<std::string> names{"mu"};
  Eigen::Matrix3d R;
  MixedHopf() {
    // A rotation about (1, 1, 1) by 0.7 rad: every state mixes all three modes.
    R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix();
  }
  int dim() const { return 3; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const Eigen::Vector3d w = R.transpose() * Eigen::Vector3d(u[0], u[1], u[2]);
    const double rho2 = w[0] * w[0] + w[1] * w[1], m = a(p[0]);
    const Eigen::Vector3d g(m * w[0] - omega * w[1] + sigma * w[0] * rho2,
                            omega * w[0] + m * w[1] + sigma * w[1] * rho2, -K * w[2]);
    const Eigen::Vector3d out = R * g;
    f[0] = out[0], f[1] = out[1], f[2] = out[2];
  }
};

/// Two oscillators (frequencies ωA, ωB) coupled by a fixed orthogonal change of coordinates;
/// mode A's growth rate is μ − cA, mode B's is cB − μ: A goes unstable at cA while B recovers at
/// cB — the aeroelastic mode switch, where the count of unstable eigenvalues stays 2.
struct ModeSwitch {
  double omegaA = 1.0, omegaB = 1.15, cA = 0.5, cB = 0.52;
  std::vector<std::string> names{"mu"};
  Eigen::Matrix4d Q;
  ModeSwitch() {
    Eigen::Matrix4d M;
    M << 1, 2, 0, 1, 0, 1, 3, 1, 2, 0, 1, 1, 1, 1, 1, 3;
    Q = Eigen::HouseholderQR<Eigen::Matrix4d>(M).householderQ();
  }
  int dim() const { return 4; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const Eigen::Vector4d w = Q.transpose() * Eigen::Vector4d(u[0], u[1], u[2], u[3]);
    const double a = p[0] - cA, b = cB - p[0];
    const double rA = w[0] * w[0] + w[1] * w[1], rB = w[2] * w[2] + w[3] * w[3];
    const Eigen::Vector4d g(a * w[0] - omegaA * w[1] - w[0] * rA, omegaA * w[0] + a * w[1] - w[1] * rA,
                            b * w[2] - omegaB * w[3] - w[2] * rB, omegaB * w[2] + b * w[3] - w[3] * rB);
    const Eigen::Vector4d out = Q * g;
    for (int i = 0; i < 4; ++i) f[i] = out[i];
  }
};

/// x' = y, y' = −x + μ y − y³: an unstable focus for 0 < μ < 2 that becomes an unstable node at
/// μ = 2; no Hopf point for μ > 0.
struct FocusToNode {
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = -u[0] + p[0] * u[1] - u[1] * u[1] * u[1];
  }
};

/// The real parts jump from −0.1 to +0.1 at μ = c without passing zero (a switched damping):
/// a count of unstable eigenvalues changes, but there is no Hopf point.
struct SwitchedDamping {
  double c = 0.37;
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double a = p[0] < c ? -0.1 : 0.1;
    f[0] = a * u[0] - u[1];
    f[1] = u[0] + a * u[1];
  }
};

/// x' = μ x + y, y' = x + μ y − y³ (eigenvalues μ ± 1 at the origin): a saddle throughout whose
/// eigenvalue sum crosses zero at μ = 0 — a neutral saddle, not a Hopf point.
struct NeutralSaddle {
  std::vector<std::string> names{"mu"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = p[0] * u[0] + u[1];
    f[1] = u[0] + p[0] * u[1] - u[1] * u[1] * u[1];
  }
};
}  // namespace

TEST_CASE("hopf with omega far below the step is found as subcritical at its closed form") {
  const SlowSubcriticalOscillator m;
  const Settings s = case_file_defaults(-0.7, 1.3);
  const auto r = run_model(wrap(m), -0.7, Vec::Zero(2), s);
  const auto hb = all_of(r, PointType::HB);
  REQUIRE(hb.size() == 1);
  CHECK(std::abs(hb[0]->point.p - m.mu0) < 1e-8);
  CHECK_REL(hb[0]->omega, m.omega, 1e-6);
  CHECK(hb[0]->located == Located::converged);
  CHECK(hb[0]->first_lyapunov > 0.0);
  CHECK(hb[0]->criticality == "subcritical");
}

TEST_CASE("hopf point a fraction of a step before a fold is found with the fold") {
  const HopfBeforeFold m;
  const double muH = m.xH - std::pow(m.xH, 3), muF = 2.0 / (3.0 * std::sqrt(3.0));
  const Settings s = case_file_defaults(-0.2, 0.8);
  const auto r = run_model(wrap(m), -0.2, Vec::Constant(2, 1.1), s);
  const auto hb = all_of(r, PointType::HB);
  const auto lp = all_of(r, PointType::LP);
  REQUIRE(hb.size() == 1);
  REQUIRE(lp.size() == 1);
  CHECK(std::abs(hb[0]->point.p - muH) < 1e-8);
  CHECK(std::abs(hb[0]->point.u[0] - m.xH) < 1e-7);
  CHECK_REL(hb[0]->omega, std::sqrt(3 * m.xH * m.xH - 1), 1e-6);
  CHECK(std::abs(lp[0]->point.p - muF) < 1e-8);
  CHECK(hb[0]->row < lp[0]->row);  // the Hopf point comes first along the branch
}

TEST_CASE("hopf point hidden by a fast stable mode in a stiff spectrum is found") {
  // max|λ| = 1e7 and ω = 0.02: the pair's Im λ is 2e-9 of max|λ|, yet 1e7 times its round-off.
  MixedHopf m;
  m.K = 1e7;
  m.omega = 0.02;
  m.a = [](double mu) { return mu - 0.4; };
  const Settings s = case_file_defaults(0.0, 1.0);
  const auto r = run_model(wrap(m), 0.0, Vec::Zero(3), s);
  const auto hb = all_of(r, PointType::HB);
  REQUIRE(hb.size() == 1);
  CHECK(std::abs(hb[0]->point.p - 0.4) < 1e-8);
  CHECK_REL(hb[0]->omega, 0.02, 1e-6);
  CHECK(hb[0]->criticality == "supercritical");
}

TEST_CASE("two hopf points closer than one step are both found") {
  // a(μ) = ε − (μ − 1)²: unstable only for |μ − 1| < √ε = 0.015, a 0.03-wide window in a
  // range of width 2 whose default longest step is 0.1.
  MixedHopf m;
  m.K = 3.0;
  m.a = [](double mu) { return 2.25e-4 - (mu - 1.0) * (mu - 1.0); };
  const Settings s = case_file_defaults(0.0, 2.0);
  const auto r = run_model(wrap(m), 0.0, Vec::Zero(3), s);
  const auto hb = all_of(r, PointType::HB);
  REQUIRE(hb.size() == 2);
  CHECK(std::abs(hb[0]->point.p - 0.985) < 1e-8);
  CHECK(std::abs(hb[1]->point.p - 1.015) < 1e-8);
  CHECK_REL(hb[0]->omega, 1.0, 1e-6);
  const auto& pts = r.branches[0].points;
  CHECK(pts[hb[0]->row + 1].n_unstable == 2);
  CHECK(pts[hb[1]->row + 1].n_unstable == 0);
}

TEST_CASE("two pairs crossing in opposite directions within one step are both found") {
  const ModeSwitch m;
  const Settings s = case_file_defaults(0.0, 1.0);
  const auto r = run_model(wrap(m), 0.0, Vec::Zero(4), s);
  const auto hb = all_of(r, PointType::HB);
  REQUIRE(hb.size() == 2);
  CHECK(std::abs(hb[0]->point.p - m.cA) < 1e-8);
  CHECK_REL(hb[0]->omega, m.omegaA, 1e-6);
  CHECK(std::abs(hb[1]->point.p - m.cB) < 1e-8);
  CHECK_REL(hb[1]->omega, m.omegaB, 1e-6);
  // The count of unstable eigenvalues is 2 on both sides of the pair of events.
  const auto& pts = r.branches[0].points;
  CHECK(pts.front().n_unstable == 2);
  CHECK(pts.back().n_unstable == 2);
}

TEST_CASE("an unstable focus turning into an unstable node costs no extra steps") {
  const Settings s = case_file_defaults(0.5, 4.5);
  const auto r = run_model(wrap(FocusToNode{}), 0.5, Vec::Zero(2), s);
  CHECK(all_of(r, PointType::HB).empty());
  const auto& pts = r.branches[0].points;
  // The branch is u = 0 for every μ: steps grow from ds to ds_max = 0.2 and stay there, about
  // 4 / 0.2 + 5 points; halving to ds_min at the transition (as before) took dozens more.
  CHECK(pts.size() < 30);
  double shortest = 1e300;  // the last interval ends at the bound (EP): not a step
  for (std::size_t i = 1; i + 1 < pts.size(); ++i)
    shortest = std::min(shortest, pts[i].p - pts[i - 1].p);
  CHECK(shortest >= 0.04 * (1 - 1e-9));  // never shorter than the first step, ds = 0.04
}

TEST_CASE("real parts that jump over the axis give no hopf point and a warning") {
  const SwitchedDamping m;
  const Settings s = case_file_defaults(0.0, 1.0);
  const auto r = run_model(wrap(m), 0.0, Vec::Zero(2), s);
  CHECK(all_of(r, PointType::HB).empty());
  REQUIRE(!r.branches[0].warnings.empty());
  CHECK(r.branches[0].warnings[0].find("without crossing") != std::string::npos);
}

TEST_CASE("a neutral saddle is not reported as a hopf point") {
  const Settings s = case_file_defaults(-0.5, 0.5);
  const auto r = run_model(wrap(NeutralSaddle{}), -0.5, Vec::Zero(2), s);
  CHECK(all_of(r, PointType::HB).empty());
  CHECK(r.branches[0].warnings.empty());
}

namespace {
/// f = −√x·(1 + μ): its Jacobian −(1 + μ)/(2√x) is infinite at the equilibrium x = 0.
struct SquareRootSink {
  std::vector<std::string> names{"mu"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const { f[0] = -std::sqrt(u[0]) * (1 + p[0]); }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const { J(0, 0) = -(1 + p[0]) / (2 * std::sqrt(u[0])); }
};
}  // namespace

TEST_CASE("a start where the jacobian is infinite is reported as not finite rather than singular") {
  const Settings s = case_file_defaults(0.0, 1.0);
  Vec params(1);
  params << 0.0;
  EquilibriumProblem prob(wrap(SquareRootSink{}), params, 0);
  std::string message;
  try {
    start_from_guess(prob, Vec::Zero(1), s);
  } catch (const StartError& e) {
    message = e.what();
  }
  CHECK(message.find("the Jacobian is not finite (entry (1, 1) = -inf)") != std::string::npos);
  CHECK(message.find("singular") == std::string::npos);
}

namespace {
/// Bogdanov–Takens normal form with a small Hopf frequency: x' = y, y' = b − ω²x + x² + xy.
/// Along x² − ω²x + b = 0 the trace is x and the determinant ω² − 2x: a Hopf point at b = 0
/// (x = 0) with frequency ω, a fold ω⁴/4 later; the pair is nearly defective (condition ~1/ω).
struct SlowBogdanovTakens {
  double omega = 1e-2;
  std::vector<std::string> names{"b"};
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f[0] = u[1];
    f[1] = p[0] - omega * omega * u[0] + u[0] * u[0] + u[0] * u[1];
  }
  void jacobian(CVecRef u, CVecRef, MatRef J) const {
    J << 0.0, 1.0, -omega * omega + 2 * u[0] + u[1], u[0];
  }
};
}  // namespace

TEST_CASE("l1 next to a bogdanov takens point is given while accurate and withheld when not") {
  const Settings s = case_file_defaults(-1.0, 1.0);
  SUBCASE("omega 1e-2: subcritical") {
    const auto r = run_model(wrap(SlowBogdanovTakens{.omega = 1e-2}), -1.0, Vec::Constant(2, -1.0), s);
    const auto hb = all_of(r, PointType::HB);
    REQUIRE(hb.size() == 1);
    CHECK(std::abs(hb[0]->point.p) < 1e-8);
    CHECK_REL(hb[0]->omega, 1e-2, 1e-6);
    CHECK(hb[0]->criticality == "subcritical");
  }
  SUBCASE("omega 1e-6: the pair is too near defective for the sign of l1") {
    const auto r = run_model(wrap(SlowBogdanovTakens{.omega = 1e-6}), -1.0, Vec::Constant(2, -1.0), s);
    const auto hb = all_of(r, PointType::HB);
    REQUIRE(hb.size() == 1);
    CHECK(std::abs(hb[0]->point.p) < 1e-8);
    CHECK(std::isnan(hb[0]->first_lyapunov));
    CHECK(hb[0]->criticality == "unknown");
    CHECK(hb[0]->note.find("not reliable") != std::string::npos);
  }
}

TEST_CASE("hopf point with omega 1e-13 of the matrix norm is found next to a mode of -1e8") {
  // ε‖A‖ ≈ 2e-8, so ω = 1e-5 is about 450 times the pair's round-off.
  MixedHopf m;
  m.K = 1e8;
  m.omega = 1e-5;
  m.a = [](double mu) { return mu - 0.3; };
  const Settings s = case_file_defaults(0.0, 1.0);
  const auto r = run_model(wrap(m), 0.0, Vec::Zero(3), s);
  const auto hb = all_of(r, PointType::HB);
  REQUIRE(hb.size() == 1);
  CHECK(std::abs(hb[0]->point.p - 0.3) < 1e-8);
  // ω is read off a spectrum of norm ‖A‖ ≈ 1e8: its round-off ε‖A‖ ≈ 2e-8 is 2e-3 of ω, so the
  // claim is ω to 1e-2 relative (measured: 4e-4).
  CHECK_REL(hb[0]->omega, 1e-5, 1e-2);
}
