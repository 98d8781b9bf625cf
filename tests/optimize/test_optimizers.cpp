// Each optimiser (NLopt BOBYQA and COBYLA, Ipopt) finds known optima of problems built to have
// one: an interior maximum of the flutter value, a constrained minimum with both constraints
// (V_F >= required, supercritical) active, a maximum at a flutter-mode switch (where warm starts
// must be rejected and the diagram used), and the HGW stiffness/mass-balance trade-off of
// models/cases/hgw-optimize-stiffness.toml.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/campaigns/optimize_ipopt.hpp"
#include "aerobif/campaigns/optimize_nlopt.hpp"
#include "aerobif/campaigns/optimize_problem.hpp"
#include "optimize_support.hpp"

namespace {

struct Run {
  aerobif::OptimizeOutcome out;
  cont::Vec theta;
  double flutter = NAN, l1 = NAN, cost = NAN;
  bool feasible = false;
  int evaluations = 0;
  bool diagram_after_start = false;  ///< some evaluation after the first needed the diagram
};

Run optimise(const std::string& name, const std::string& text, const std::string& method) {
  optest::CaseFile file(name + "-" + method, text);
  const aerobif::CaseSpec spec =
      aerobif::read_case_file(file.path(), {"optimize.method=" + method}, aerobif::CaseUse::optimize);
  aerobif::FlutterDesign design(spec, aerobif::make_model(spec));
  REQUIRE(design.evaluate(design.to_x(design.start())).ok);
  Run r;
  r.out = method == "ipopt" ? aerobif::run_ipopt(design, spec.optimize) : aerobif::run_nlopt(design, spec.optimize);
  const aerobif::DesignEvaluation& fin = design.evaluate(r.out.x);
  r.theta = fin.theta;
  r.flutter = fin.flutter;
  r.l1 = fin.l1;
  r.cost = fin.cost;
  r.feasible = fin.feasible;
  r.evaluations = static_cast<int>(design.history().size());
  for (std::size_t i = 1; i < design.history().size(); ++i)
    r.diagram_after_start = r.diagram_after_start || design.history()[i].source == "diagram";
  return r;
}

}  // namespace

TEST_SUITE("optimize") {

TEST_CASE("every optimiser finds the interior flutter maximum a = 0.3 b = 0.6 to 1e-5") {
  for (const char* method : {"bobyqa", "cobyla", "ipopt"}) {
    CAPTURE(method);
    const Run r = optimise("quadratic", optest::quadratic_case(R"([optimize]
objective = "max_flutter"
[optimize.design]
a = { bounds = [0.0, 1.0] }
b = { bounds = [0.0, 1.0] }
)"),
                           method);
    CHECK(r.out.converged);
    CHECK(std::abs(r.theta[0] - 0.3) < 1e-5);
    CHECK(std::abs(r.theta[1] - 0.6) < 1e-5);
    CHECK(r.flutter == doctest::Approx(2.0).epsilon(1e-9));
    CHECK(r.evaluations < 100);
  }
}

TEST_CASE("every optimiser finds the constrained minimum a = 0.4 b = 0.6 with both constraints active") {
  for (const char* method : {"bobyqa", "cobyla", "ipopt"}) {
    CAPTURE(method);
    const Run r = optimise("constrained", optest::constrained_case(method), method);
    CHECK(r.out.converged);
    CHECK(r.feasible);
    CHECK(std::abs(r.theta[0] - 0.4) < 1e-5);
    CHECK(std::abs(r.theta[1] - 0.6) < 1e-5);
    CHECK(r.cost == doctest::Approx(0.52).epsilon(1e-6));
    CHECK(r.flutter == doctest::Approx(2.0).epsilon(1e-6));
    CHECK(std::abs(r.l1) < 1e-5);  // on the supercritical boundary (l1 = 0 at a = 0.4)
  }
}

TEST_CASE("derivative-free optimisers find the maximum at a flutter-mode switch through the diagram fallback") {
  for (const char* method : {"bobyqa", "cobyla"}) {
    CAPTURE(method);
    const Run r = optimise("mode-switch", optest::mode_switch_case(method), method);
    CHECK(r.out.converged);
    CHECK(std::abs(r.theta[0] - 0.5) < 1e-5);
    CHECK(r.flutter == doctest::Approx(1.5).epsilon(1e-5));
    CHECK(r.diagram_after_start);  // warm starts past the switch were rejected
  }
}

TEST_CASE("cobyla and ipopt agree on the HGW stiffness and mass-balance optimum") {
  const std::string table = R"([optimize]
objective = "min_cost"
cost = "D_xi/9.871e5 + 20*(0.792 - x_cg)^2"
v_required = 20.0
supercritical = true
[optimize.design]
D_xi = { bounds = [7.0e5, 1.5e6], start = 9.871e5 }
x_cg = { bounds = [0.70, 0.85], start = 0.792 }
)";
  const Run c = optimise("hgw-stiffness", optest::hgw_case(table), "cobyla");
  const Run i = optimise("hgw-stiffness", optest::hgw_case(table), "ipopt");
  for (const Run* r : {&c, &i}) {
    CHECK(r->out.converged);
    CHECK(r->feasible);
    CHECK(r->flutter == doctest::Approx(20.0).epsilon(1e-6));  // the flutter constraint is active
    CHECK(r->l1 < 0.0);                                          // the supercritical one is not
  }
  CHECK(c.theta[0] == doctest::Approx(8.64474e5).epsilon(1e-5));  // measured: 864474.7 / 864474.2
  CHECK(c.theta[1] == doctest::Approx(0.72066).epsilon(1e-5));
  CHECK(i.theta[0] == doctest::Approx(c.theta[0]).epsilon(1e-5));
  CHECK(i.theta[1] == doctest::Approx(c.theta[1]).epsilon(1e-5));
  CHECK(i.cost == doctest::Approx(c.cost).epsilon(1e-7));
  CHECK(i.evaluations < c.evaluations);  // gradients pay off
}

}  // TEST_SUITE
