// Branches that stall (issue 14, item 10): a branch that runs into a pole creeps towards it and
// would spend all its max_points there; a step that stays at ds_min never gets anywhere. Both end
// the branch incomplete with a stop reason that says so (the command then warns, exit 3), while
// a fold, a branch opening up slowly and a branch leaving its range end as before.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>

#include "problems.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;

namespace {
/// f = −x + 1/(p − 0.5): x = 1/(p − 0.5) → −∞ as p → 0.5 from below (a pole of the branch).
struct Pole {
  std::vector<std::string> names{"p"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const { f[0] = -x[0] + 1.0 / (p[0] - 0.5); }
};

/// f = p − c x²: x = √(p/c) opens up slowly (dp/ds small at first, then growing).
struct SlowParabola {
  double c = 1e-3;
  std::vector<std::string> names{"p"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const { f[0] = p[0] - c * x[0] * x[0]; }
};

/// f = x − p with a Jacobian twice too large: Newton converges only linearly (error × 1/2 an
/// iteration), so the corrector needs many iterations at any step and the step sinks to ds_min.
struct WrongJacobian {
  std::vector<std::string> names{"p"};
  int dim() const { return 1; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef x, CVecRef p, VecRef f) const { f[0] = x[0] - p[0]; }
  void jacobian(CVecRef, CVecRef, MatRef J) const { J(0, 0) = 2.0; }
};

EquilibriumRun run_model(std::shared_ptr<System> sys, double p0, double x0, const Settings& s) {
  Vec params(1);
  params << p0;
  EquilibriumProblem prob(sys, params, 0);
  Labeler labels;
  BranchStart start = start_from_guess(prob, Vec::Constant(1, x0), s);
  return run_equilibria(prob, s, labels, start);
}

/// The defaults aerobif derives for a range of width 1 (case_file.cpp).
Settings unit_range_settings() {
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  s.ds = 0.01;
  s.ds_max = 0.05;
  s.ds_min = 1e-9;
  s.max_points = 500;
  return s;
}
}  // namespace

TEST_CASE("a branch into the pole of -x + 1/(p - 0.5) ends incomplete as a stall before max_points") {
  const Settings s = unit_range_settings();
  const EquilibriumRun r = run_model(wrap(Pole{}), 0.0, -2.0, s);
  REQUIRE(r.branches.size() == 1);
  const Branch& br = r.branches[0];
  CAPTURE(br.stop_reason);
  CHECK(!br.complete);
  CHECK(!r.complete);
  CHECK(br.stop_reason.find("the parameter stalls at p = 0.4") != std::string::npos);
  CHECK(br.stop_reason.find("grows without bound") != std::string::npos);
  CHECK(static_cast<int>(br.points.size()) < s.max_points);
  // It stopped close to the pole, on the branch: x = 1/(p - 0.5) at its last point.
  const Point& last = br.points.back();
  CHECK(last.p < 0.5);
  CHECK(last.p > 0.4);
  CHECK_REL(last.u[0], 1.0 / (last.p - 0.5), 1e-8);
  CHECK(last.u[0] < -20.0);  // |u| over 10 x max(1, |u| at the start = 2)
  // The end is an EP whose note gives the reason.
  const auto eps = br.special_points(PointType::EP);
  REQUIRE(eps.size() == 1);
  CHECK(eps[0]->note == br.stop_reason);
}

TEST_CASE("the stall test can be switched off: the pole branch then runs to max_points") {
  Settings s = unit_range_settings();
  s.stall_window = 0;
  const EquilibriumRun r = run_model(wrap(Pole{}), 0.0, -2.0, s);
  REQUIRE(r.branches.size() == 1);
  CHECK(r.branches[0].stop_reason == "max_points reached");
  CHECK(static_cast<int>(r.branches[0].points.size()) == s.max_points);
}

TEST_CASE("a fold with small steps is not a stall") {
  // -p - x^2 from x = -1 at p = -1, through the fold at p = 0 and back, with steps small
  // enough that a whole window lies next to the fold where p hardly moves.
  Settings s;
  s.p_min = -1.0;
  s.p_max = 1.0;
  s.ds = 1e-3;
  s.ds_max = 2e-3;
  s.ds_min = 1e-9;
  s.max_points = 10000;
  const EquilibriumRun r = run_model(wrap(testproblems::Fold{}), -1.0, -1.0, s);
  REQUIRE(r.branches.size() == 1);
  CAPTURE(r.branches[0].stop_reason);
  CHECK(r.complete);
  CHECK(r.branches[0].stop_reason == "left the parameter range");
  CHECK(r.branches[0].special_points(PointType::LP).size() == 1);
}

TEST_CASE("a branch opening up slowly is not a stall") {
  // p = 1e-3 x^2 from x = 1 to x = 10: p moves little per arclength but ever faster.
  Settings s;
  s.p_min = 0.0;
  s.p_max = 0.1;
  s.ds = 0.01;
  s.ds_max = 0.05;
  s.ds_min = 1e-9;
  s.max_points = 2000;
  const EquilibriumRun r = run_model(wrap(SlowParabola{}), 1e-3, 1.0, s);
  REQUIRE(r.branches.size() == 1);
  CAPTURE(r.branches[0].stop_reason);
  CHECK(r.complete);
  CHECK(r.branches[0].stop_reason == "left the parameter range");
  CHECK_REL(r.branches[0].points.back().u[0], 10.0, 1e-6);
}

TEST_CASE("a step that stays at ds_min ends the branch incomplete") {
  Settings s = unit_range_settings();
  s.ds_min = 5e-8;
  const EquilibriumRun r = run_model(wrap(WrongJacobian{}), 0.0, 0.0, s);
  REQUIRE(r.branches.size() == 1);
  const Branch& br = r.branches[0];
  CAPTURE(br.stop_reason);
  CHECK(!br.complete);
  CHECK(br.stop_reason.find("the step stayed at ds_min = 5e-08 for 20 steps") != std::string::npos);
  CHECK(static_cast<int>(br.points.size()) < s.max_points);
}

TEST_CASE("a fixed step (ds_min = ds_max) is not a step stuck at ds_min") {
  Settings s = unit_range_settings();
  s.ds = s.ds_min = s.ds_max = 0.01;
  const EquilibriumRun r = run_model(wrap(testproblems::Fold{}), -1.0, -1.0, [&] {
    Settings f = s;
    f.p_min = -1.0;
    return f;
  }());
  REQUIRE(r.branches.size() == 1);
  CAPTURE(r.branches[0].stop_reason);
  CHECK(r.complete);
  CHECK(r.branches[0].stop_reason == "left the parameter range");
}
