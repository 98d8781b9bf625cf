// The Lorenz system as a user expression model, end to end through the engine: pitchfork BP at
// r = 1, subcritical Hopf points at r_H = σ(σ + β + 3)/(σ − β − 1) = 24.7368… on both nontrivial
// branches, and their (unstable) cycles growing back to the homoclinic explosion at r ≈ 13.926
// (Sparrow, "The Lorenz equations", 1982), where the period grows without bound.
#include <doctest/doctest.h>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "models/expression/expression_model.hpp"
#include "tests/approx_rel.hpp"

using namespace cont;

TEST_CASE("Lorenz: pitchfork at r = 1 and subcritical Hopf points at r_H") {
  const double s_ = 10.0, b = 8.0 / 3.0, rH = s_ * (s_ + b + 3.0) / (s_ - b - 1.0);
  auto model = std::make_shared<const models::ExpressionModel>(
      std::vector<std::string>{"x", "y", "z"},
      std::vector<std::pair<std::string, double>>{{"s", s_}, {"r", 0.5}, {"b", b}},
      std::vector<std::pair<std::string, std::string>>{{"x", "s*(y - x)"}, {"y", "r*x - y - x*z"}, {"z", "x*y - b*z"}});
  auto sys = wrap(model);
  EquilibriumProblem prob(sys, model->default_params(), 1);
  Settings st;
  st.p_min = 0.5;
  st.p_max = 30.0;
  st.ds = 0.3;
  st.ds_max = 1.5;
  Labeler labels;
  const auto run = run_equilibria(prob, st, labels, start_from_guess(prob, Vec::Zero(3), st));
  REQUIRE(run.branches.size() == 3);
  const auto bps = run.branches[0].special_points(PointType::BP);
  REQUIRE(bps.size() == 1);
  CHECK(bps[0]->point.p == doctest::Approx(1.0).epsilon(1e-8));
  for (int k = 1; k <= 2; ++k) {
    const auto hbs = run.branches[k].special_points(PointType::HB);
    REQUIRE(hbs.size() == 1);
    CHECK(std::abs(hbs[0]->point.p - rH) <= 1e-6 * rH);
    CHECK(hbs[0]->criticality == "subcritical");
  }
  SUBCASE("the cycles from HB1 end at the homoclinic explosion near r = 13.926") {
    const SpecialPoint& hb = *run.branches[1].special_points(PointType::HB)[0];
    po::PeriodicSettings ps;
    ps.p_min = 0.5;
    ps.p_max = 30.0;
    ps.ds = 0.3;
    ps.ds_max = 1.5;
    ps.max_points = 200;
    po::PeriodicProblem pp(sys, model->default_params(), 1, ps.ncol);
    po::PeriodicContinuer pc(pp, ps, labels,
                             po::start_from_hopf(pp, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label),
                             4);
    while (pc.advance()) {
    }
    const po::PeriodicBranch& br = pc.branch();
    CHECK(br.stop_reason.find("homoclinic") != std::string::npos);
    MESSAGE(fmt::format("last point r = {:.7f}, period {:.4g}", br.points.back().orbit.p, br.points.back().orbit.T));
  // Sparrow's 13.926 (5 digits: a unit of the last is 7.2e-5 relative); the branch stops at a finite
  // period, measured at 13.92670 (5.0e-5). Approx(13.926).epsilon(1e-3) was 1.1e-3 relative.
  CHECK_REL(br.points.back().orbit.p, 13.926, 1e-4);
    // Saddle cycles, wherever the multipliers are trustworthy (trivial multiplier within 1e-6 of 1;
    // close to the homoclinic orbit they span 1e±30 and are not).
    for (std::size_t i = 1; i < br.points.size(); ++i)
      if (br.points[i].floquet.trivial_error < 1e-6) {
        CAPTURE(br.points[i].orbit.p);
        CHECK(!br.points[i].stable);
      }
  }
}
