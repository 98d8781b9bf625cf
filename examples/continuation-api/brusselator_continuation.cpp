// The continuation library on its own: the Brusselator, its equilibria continued in b, the Hopf
// point detected with its first Lyapunov coefficient, the branch of limit cycles born there, and
// the Hopf point continued in the two parameters (a, b).
//
// Sample runs (after building with examples/continuation-api/CMakeLists.txt):
//   brusselator_continuation          a = 2: Hopf at b = 1 + a^2 = 5 with omega = a = 2
//   brusselator_continuation 1.5      a = 1.5: Hopf at b = 3.25
//
// The Brusselator (Prigogine and Lefever 1968):
//   x' = a - (b + 1) x + x^2 y,    y' = b x - x^2 y,
// has the one equilibrium (x, y) = (a, b/a) for every b; its Jacobian there has trace b - 1 - a^2
// and determinant a^2, so a pair of eigenvalues +-i a crosses the imaginary axis at b = 1 + a^2:
// a supercritical Hopf bifurcation (l1 < 0), stable limit cycles of period near 2 pi / a for b just
// above it; the Hopf curve in (a, b) is the parabola b = 1 + a^2. The program prints what the
// library finds; compare with those closed forms.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <numbers>
#include <string>
#include <vector>

#include <cont/codim2/curve_continuer.hpp>  // cont::follow_curve_both_ways
#include <cont/codim2/curve_problems.hpp>    // cont::HopfCurveProblem
#include <cont/equilibrium_run.hpp>          // cont::run_equilibria, start_from_guess
#include <cont/po/periodic_continuer.hpp>    // cont::po::PeriodicContinuer, start_from_hopf

namespace {

/// The model: it only has to fit the shape of cont::VectorField (dim, param_names, rhs); the exact
/// Jacobian is optional (finite differences otherwise). It never includes a cont header itself.
struct Brusselator {
  std::vector<std::string> names{"a", "b"};  ///< parameters, in the order of p
  int dim() const { return 2; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(cont::CVecRef u, cont::CVecRef p, cont::VecRef f) const {
    const double x = u[0], y = u[1], a = p[0], b = p[1];
    f[0] = a - (b + 1) * x + x * x * y;
    f[1] = b * x - x * x * y;
  }
  void jacobian(cont::CVecRef u, cont::CVecRef p, cont::MatRef J) const {
    const double x = u[0], y = u[1], b = p[1];
    J << -(b + 1) + 2 * x * y, x * x, b - 2 * x * y, -x * x;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const double a = argc > 1 ? std::atof(argv[1]) : 2.0;
  if (!(a > 0)) {
    fmt::print(stderr, "usage: brusselator_continuation [a > 0]\n");
    return 2;
  }
  const auto system = cont::wrap(Brusselator{});  // a cont::System: derivatives it lacks by differences
  cont::Vec params(2);
  params << a, 1.0;  // start at b = 1, below the Hopf point
  const int b_index = 1;

  // 1. Equilibria: pseudo-arclength continuation in b from a guess near (a, b/a).
  cont::EquilibriumProblem problem(system, params, b_index);
  cont::Settings settings;  // AUTO's names: DS, DSMAX, RL0, RL1
  settings.ds = 0.05;
  settings.ds_max = 0.2;
  settings.p_min = 0.5;
  settings.p_max = 2.0 + a * a;
  cont::Labeler labels;  // run-wide labels: HB1, EP1, ...
  cont::Vec guess(2);
  guess << 1.1 * a, 0.9 / a;
  const cont::BranchStart start = cont::start_from_guess(problem, guess, settings);
  const cont::EquilibriumRun run = cont::run_equilibria(problem, settings, labels, start);
  const cont::Branch& equilibria = run.branches.at(0);
  fmt::print("equilibria: {} points, b from {:.6g} to {:.6g}, {} special points\n", equilibria.points.size(),
             equilibria.points.front().p, equilibria.points.back().p, equilibria.special.size());

  // 2. The Hopf point: located, with omega and the first Lyapunov coefficient l1.
  const auto hopf_points = equilibria.special_points(cont::PointType::HB);
  if (hopf_points.size() != 1) {
    fmt::print(stderr, "expected one Hopf point, found {}\n", hopf_points.size());
    return 1;
  }
  const cont::SpecialPoint& hb = *hopf_points[0];
  fmt::print("{}: b = {:.12f}  omega = {:.12f}  l1 = {:.6g} ({}, {})\n", hb.label, hb.point.p, hb.omega,
             hb.first_lyapunov, hb.criticality, cont::to_string(hb.located));
  fmt::print("closed form: b = 1 + a^2 = {:.12f}  omega = a = {:.12f}\n", 1 + a * a, a);

  // 3. Limit cycles from the Hopf point: orthogonal collocation (NTST x NCOL), Floquet multipliers.
  cont::po::PeriodicSettings ps;  // AUTO: NTST, NCOL, DS, DSMAX, RL1, UZR
  ps.ntst = 40;
  ps.ncol = 4;
  ps.ds = 0.02;
  ps.ds_max = 0.2;
  ps.p_min = settings.p_min;
  ps.p_max = hb.point.p + 1.0;
  ps.at = {hb.point.p + 0.5};  // a UZ point half a unit of b above the Hopf point
  cont::po::PeriodicProblem cycles(system, params, b_index, ps.ncol);
  cont::po::PeriodicContinuer lco(cycles, ps, labels,
                                  cont::po::start_from_hopf(cycles, hb.point.u, hb.point.p, hb.omega,
                                                            hb.critical_vectors.col(0), ps, hb.label),
                                  /*branch_id=*/2);
  while (lco.advance()) {
    // the caller owns the loop: print progress, check for an interrupt, stop with lco.stop(...)
  }
  const cont::po::PeriodicBranch& branch = lco.branch();
  const cont::po::PeriodicPoint& first = branch.points.at(1);  // the smallest cycle after the HB row
  fmt::print("cycles: {} points from {}, complete = {}\n", branch.points.size(), branch.from, branch.complete);
  fmt::print("smallest cycle: b = {:.9f}  period = {:.9f} (2 pi / omega = {:.9f})  stable = {}\n",
             first.orbit.p, first.orbit.T, 2 * std::numbers::pi / hb.omega, first.stable);
  for (const cont::po::PeriodicSpecialPoint& sp : branch.special) {
    if (sp.type != cont::PointType::UZ) continue;
    const cont::Mat samples = cont::po::sample(sp.point.orbit, cycles.scheme(), 8);
    const double amplitude = samples.row(0).maxCoeff() - samples.row(0).minCoeff();
    fmt::print("{}: b = {:.9f}  period = {:.9f}  x peak-to-peak = {:.6f}  stable = {}  trivial multiplier error = {:.2e}\n",
               sp.label, sp.point.orbit.p, sp.point.orbit.T, amplitude, sp.point.stable,
               sp.point.floquet.trivial_error);
  }

  // 4. The Hopf point in two parameters: the curve through HB1 in (b, a), for a in [0.5, 3].
  cont::HopfCurveProblem hopf_curve(system, params, /*pa=*/b_index, /*pb=*/0);
  cont::Vec z = hopf_curve.make_start(hb.point.u, hb.point.p, a, hb.omega, hb.critical_vectors.col(0));
  if (!hopf_curve.correct_at_fixed_pb(z, 1e-12, 20)) {
    fmt::print(stderr, "the Hopf curve does not start at HB1\n");
    return 1;
  }
  cont::CurveSettings cs;
  cs.ds = 0.05;
  cs.ds_max = 0.2;
  cs.pb_min = 0.5;
  cs.pb_max = 3.0;
  const cont::Curve curve = cont::follow_curve_both_ways(hopf_curve, z, cs, labels);
  double a_lo = curve.points.front().pb, a_hi = a_lo, worst = 0.0;
  for (const cont::CurvePoint& pt : curve.points) {  // pa = b, pb = a on this curve
    a_lo = std::min(a_lo, pt.pb);
    a_hi = std::max(a_hi, pt.pb);
    worst = std::max(worst, std::abs(pt.pa - (1 + pt.pb * pt.pb)) / (1 + pt.pb * pt.pb));
  }
  fmt::print("hopf curve: {} points, a from {:.6f} to {:.6f}, max |b - (1 + a^2)| / b = {:.2e}\n",
             curve.points.size(), a_lo, a_hi, worst);
  return 0;
}
