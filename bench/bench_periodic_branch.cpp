// Periodic-orbit continuation, whole branches: seconds per 100-point LCO branch and where the
// time goes (Jacobian assembly, linear solves, Floquet multipliers, mesh adaptation, rest), for
// both linear-algebra routes of the collocation Newton systems (condensation + sparse LU of the
// mesh-point system, or one sparse LU of the whole uncondensed system).
//   run: build/bench/bench_periodic_branch [--all]      (tools/bench runs it without --all: 20 s)
//   --all adds the chain of n = 100 states (6 CPU minutes: the condensation is O(n³) per interval)
// Problems, NTST = 50, NCOL = 4, adaptive mesh every 3 steps, LPC/PD/NS/BP detection on, each
// branch started from the first Hopf point of an equilibrium continuation, as `aerobif diagram`
// does (with its step settings: ds = 1 %, ds_max = 5 % of the equilibrium range, unless noted):
//  - a chain of n/2 diffusively coupled Stuart–Landau (Hopf normal-form) oscillators, n states;
//  - the Heavy Goland Wing, 2+2+2 modes (12 states), hgw-fig7a parameters (zeta = 0.003),
//    LCO range 17 m/s to 80 ft/s as in models/cases/hgw-fig7a.toml.
// Only the periodic branch is timed (the equilibrium run before it is not).
#include <cstring>
#include <ctime>
#include <fmt/format.h>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "bench/oscillator_chain.hpp"
#include "models/hgw/hgw_model.hpp"

namespace {
using namespace cont;
using namespace cont::po;

struct Case {
  std::string name;
  std::shared_ptr<System> sys;
  Vec params;
  int free = 0;
  double lo = 0, hi = 1;            ///< equilibrium range (sets the step sizes, as the tools do)
  double po_lo = 0, po_hi = 1;      ///< periodic range
  Vec guess;                        ///< equilibrium guess at lo
  double ds_max = 0.05;             ///< of the equilibrium range (the tools' default)
};

struct Result {
  PeriodicBranch branch;
  double cpu_seconds = 0.0;  ///< process CPU time of the branch: the machine may be shared
  int steps = 0;
};

/// CPU seconds of this (single-threaded) process.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

constexpr int kNtst = 50, kPoints = 100;

Result run_branch(const Case& c, LinearSolver route) {
  const double width = c.hi - c.lo;
  Settings s;
  s.p_min = c.lo;
  s.p_max = c.hi;
  s.ds = std::min(0.01, c.ds_max) * width;
  s.ds_max = c.ds_max * width;
  s.ds_min = 1e-9 * std::max(1.0, width);
  EquilibriumProblem eq(c.sys, c.params, c.free);
  Labeler labels;
  const auto run = run_equilibria(eq, s, labels, start_from_guess(eq, c.guess, s));
  const auto hbs = run.branches.at(0).special_points(PointType::HB);
  if (hbs.empty()) throw std::runtime_error(c.name + ": no Hopf point");
  const SpecialPoint& hb = *hbs[0];
  PeriodicSettings ps;
  ps.ntst = kNtst;
  ps.ncol = 4;
  ps.max_points = kPoints;
  ps.p_min = c.po_lo;
  ps.p_max = c.po_hi;
  ps.ds = s.ds;
  ps.ds_min = s.ds_min;
  ps.ds_max = s.ds_max;
  ps.corrector.tolerance = std::max(s.tolerance, 1e-10);
  ps.corrector.linear_solver = route;
  PeriodicProblem prob(c.sys, c.params, c.free, ps.ncol);
  Result r;
  const double cpu0 = cpu_now();
  PeriodicContinuer pc(prob, ps, labels,
                       start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label),
                       2);
  while (pc.advance()) ++r.steps;
  ++r.steps;  // the last advance() made a step too (it ended the branch)
  r.cpu_seconds = cpu_now() - cpu0;
  r.branch = std::move(pc).take_branch();
  return r;
}

const char* route_name(LinearSolver r) { return r == LinearSolver::condensed ? "condensed" : "sparse_lu"; }

void report(const Case& c, LinearSolver route, const Result& r) {
  const PeriodicTimings& t = r.branch.timings;
  const int pts = static_cast<int>(r.branch.points.size());
  auto pc = [&](double x) { return 100.0 * x / t.total; };
  std::string specials;
  for (const auto& sp : r.branch.special) specials += (specials.empty() ? "" : " ") + sp.label;
  fmt::print("{:<10} {:>3} {:>4} {:<9} {:>4} {:>8.3f} {:>8.3f} {:>8.4f} {:>9.5f} | {:5.1f} {:5.1f} {:5.1f} {:5.1f} "
             "{:5.1f} | {:5.1f} | {:>4} {:>5} | {}{}\n",
             c.name, c.sys->dim(), kNtst, route_name(route), pts, t.total * kPoints / pts,
             r.cpu_seconds * kPoints / pts, t.total / r.steps,
             t.solve / std::max(1L, t.linear_solves), pc(t.jacobian), pc(t.solve), pc(t.floquet), pc(t.mesh),
             pc(t.rest()), pc(t.locate), t.newton_iterations, t.linear_solves, specials,
             pts < kPoints ? fmt::format(" (ended early: {}; s/100 scaled)", r.branch.stop_reason) : "");
  std::fflush(stdout);
}

/// Largest difference between the two routes' branches, row by row, in p and T (relative).
void compare(const Result& a, const Result& b) {
  if (a.branch.points.size() != b.branch.points.size()) {
    fmt::print("{:<10} routes differ: {} vs {} rows\n", "", a.branch.points.size(), b.branch.points.size());
    return;
  }
  double dp = 0, dT = 0;
  for (std::size_t i = 0; i < a.branch.points.size(); ++i) {
    const Orbit &x = a.branch.points[i].orbit, &y = b.branch.points[i].orbit;
    dp = std::max(dp, std::abs(x.p - y.p) / std::max(1.0, std::abs(x.p)));
    dT = std::max(dT, std::abs(x.T - y.T) / std::abs(x.T));
  }
  fmt::print("{:<10} routes agree: max rel. difference p {:.1e}, T {:.1e}\n", "", dp, dT);
}

Case chain(int n) {
  // The periodic range is open above: the branch ends at 100 rows (near mu = 8).
  return Case{"chain", wrap(bench::OscillatorChain(n)), Vec::Zero(1), 0, -0.5, 2.0, -0.5, 100.0, Vec::Zero(n)};
}

Case hgw() {
  models::hgw::Options opt;
  opt.modes_v = opt.modes_w = opt.modes_phi = 2;
  auto wing = std::make_shared<const models::hgw::HgwModel>(opt);
  Vec p = wing->default_params();  // L = 30.48 m, beta_eta = 144, alpha0 = 0: the hgw preset
  p[wing->param_index("zeta")] = 0.003;
  const int iV = wing->param_index("V");
  p[iV] = 6.096;
  // ds_max = 0.3 % of the range (not the default 5 %: 25 rows from the Hopf point to 80 ft/s),
  // so that 100 rows reach 76.6 ft/s: HB at 59.66 ft/s, NS1 at 71.46 ft/s, BP1 at 74.90 ft/s.
  return Case{"hgw 2+2+2", wrap(wing), p, iV, 6.096, 24.384, 17.0, 24.384, Vec::Zero(wing->dim()), 0.003};
}
}  // namespace

int main(int argc, char** argv) {
  const bool all = argc > 1 && std::strcmp(argv[1], "--all") == 0;
  fmt::print("periodic branches of {} points, NTST = {}, NCOL = 4, mesh adapted every 3 steps, detection on\n"
             "s/100: wall seconds per 100-point branch (cpu/100: CPU seconds); s/step: per continuation step;\n"
             "s/solve: per linear solve; "
             "split in % of the branch time: jacobian, solve, floquet, mesh, rest (locate overlaps them)\n",
             kPoints, kNtst);
  fmt::print("{:<10} {:>3} {:>4} {:<9} {:>4} {:>8} {:>8} {:>8} {:>9} | {:>5} {:>5} {:>5} {:>5} {:>5} | {:>5} | {:>4} "
             "{:>5} | labels\n",
             "problem", "n", "NTST", "route", "rows", "s/100", "cpu/100", "s/step", "s/solve", "jac", "solve", "floq", "mesh",
             "rest", "locat", "newt", "solvs");
  std::vector<Case> cases{chain(10), chain(20), hgw()};
  if (all) cases.push_back(chain(100));
  for (const Case& c : cases) {
    const Result a = run_branch(c, LinearSolver::condensed);
    report(c, LinearSolver::condensed, a);
    const Result b = run_branch(c, LinearSolver::sparse_lu);
    report(c, LinearSolver::sparse_lu, b);
    compare(a, b);
  }
  return 0;
}
