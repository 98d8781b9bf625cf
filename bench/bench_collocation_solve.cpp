// One collocation Newton iteration taken apart, in CPU seconds (load-independent, unlike the wall
// clock on a shared machine): Jacobian assembly (PeriodicProblem::linearize), one linear solve by
// each route — condensation + sparse LU of the mesh-point system, or one sparse LU of the whole
// uncondensed system (pattern analysed once, as along a branch) — and the Floquet multipliers
// (chain reduction of the condensed blocks; the sparse_lu route must condense for them first).
//   run: build/bench/bench_collocation_solve      (tools/bench runs every benchmark; 8 CPU s)
// NTST = 50, NCOL = 4, at a fixed non-trivial orbit (the cost hardly depends on its values):
// the oscillator chain of bench/oscillator_chain.hpp with n = 10, 20, 100 states and the HGW
// with 2+2+2 modes (12 states, hgw-fig7a parameters, V = 21 m/s).
#include <ctime>
#include <malloc.h>
#include <fmt/format.h>

#include <cont/po/floquet.hpp>
#include <cont/po/periodic_problem.hpp>

#include "bench/oscillator_chain.hpp"
#include "models/hgw/hgw_model.hpp"

namespace {
using namespace cont;
using namespace cont::po;

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/// CPU seconds per call of f: the best of three rounds of `reps` calls (the least disturbed).
template <class F>
double per_call(F&& f, int reps) {
  double best = 1e300;
  for (int round = 0; round < 3; ++round) {
    const double t0 = cpu_now();
    for (int i = 0; i < reps; ++i) f();
    best = std::min(best, (cpu_now() - t0) / reps);
  }
  return best;
}

/// An orbit whose state i is amp_i (cos, sin)(2πt + phase) pairwise, on a uniform mesh.
Orbit orbit(int n, double T, double p, const Vec& amp) {
  constexpr int kNtst = 50, kNcol = 4;
  Orbit o;
  o.mesh = uniform_mesh(kNtst);
  o.m = kNcol;
  o.U.resize(n, kNtst * kNcol + 1);
  for (int c = 0; c < o.nodes(); ++c) {
    const double t = 2 * M_PI * c / (o.nodes() - 1);
    for (int i = 0; i < n; ++i) o.U(i, c) = amp[i] * (i % 2 ? std::sin(t + 0.1 * i) : std::cos(t + 0.1 * i));
  }
  o.T = T;
  o.p = p;
  return o;
}

void time_one_iteration(const std::string& name, std::shared_ptr<System> sys, const Vec& params, int free,
                        const Orbit& o, int reps) {
  const int n = sys->dim(), m = o.m;
  PeriodicProblem prob(sys, params, free, m);
  const CollocationScheme& cs = prob.scheme();
  BorderRow phase, palc;  // the corrector's two border rows, shapes as in PeriodicProblem::correct
  phase.W = integral_weights(o, cs, derivative_at_gauss_points(o, cs));
  palc.W = integral_weights(o, cs, at_gauss_points(o, cs));
  palc.wT = palc.wp = 0.5;
  palc.rhs = 1e-3;
  const Vec per = Vec::Zero(n);
  std::vector<IntervalBlocks> blocks = prob.linearize(o);
  const double t_jac = per_call([&] { blocks = prob.linearize(o); }, reps);
  std::vector<CondensedInterval> cond;
  const double t_condense = per_call([&] { cond = condense(blocks, n, m); }, reps);
  CondensedSolver condensed;
  Vec d1 = condensed.solve(cond, per, phase, palc, n, m);
  const double t_reduced = per_call([&] { d1 = condensed.solve(cond, per, phase, palc, n, m); }, reps);
  SparseLuSolver sparse;
  Vec d2 = sparse.solve(blocks, per, phase, palc, n, m);  // pattern analysis, once per mesh size
  const double t_sparse = per_call([&] { d2 = sparse.solve(blocks, per, phase, palc, n, m); }, reps);
  Vec flow(n);
  sys->rhs(o.U.col(0), params, flow);
  FloquetResult fl;
  const double t_floquet = per_call([&] { fl = floquet_multipliers(cond, n, &flow); }, reps);
  const double diff = (d1 - d2).lpNorm<Eigen::Infinity>() / d1.lpNorm<Eigen::Infinity>();
  fmt::print("{:<10} {:>3} {:>6} | {:>9.5f} | {:>9.5f} {:>9.5f} {:>9.5f} | {:>9.5f} {:>5.2f} | {:>9.5f} | {:>8} {:>8} "
             "| {:.0e}\n",
             name, n, o.size(), t_jac, t_condense, t_reduced, t_condense + t_reduced, t_sparse,
             t_sparse / (t_condense + t_reduced), t_floquet, sparse.matrix_nonzeros(), sparse.factor_nonzeros(), diff);
  std::fflush(stdout);
}
}  // namespace

int main() {
  // Freed memory stays with the process, as it does along a branch (other live allocations pin
  // the heap there). Without this, glibc hands the ~80 MB of interval blocks of n = 100 back to
  // the OS after every call and faults them in again: measured 0.25 s instead of 0.0075 s per
  // Jacobian assembly, and 10x at n = 10 when it ran first.
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  fmt::print("one collocation Newton iteration, NTST = 50, NCOL = 4, CPU seconds per call (best of 3 rounds)\n"
             "jacobian: linearize; condensed route = condense + reduced (sparse LU of the mesh-point system);\n"
             "sparse_lu: the whole system (ratio: sparse_lu / condensed); floquet: from the condensed blocks\n");
  fmt::print("{:<10} {:>3} {:>6} | {:>9} | {:>9} {:>9} {:>9} | {:>9} {:>5} | {:>9} | {:>8} {:>8} | {}\n", "problem", "n",
             "size", "jacobian", "condense", "reduced", "condensed", "sparse_lu", "ratio", "floquet", "nnz(A)",
             "nnz(LU)", "diff");
  for (int n : {10, 20, 100}) {
    Vec params(1);
    params << 1.0;
    Vec amp(n);
    for (int i = 0; i < n; ++i) amp[i] = std::exp(-0.05 * (i / 2));  // a profile decaying along the chain
    time_one_iteration("chain", wrap(bench::OscillatorChain(n)), params, 0, orbit(n, 6.0, 1.0, amp),
                       n == 100 ? 2 : 10);
  }
  models::hgw::Options opt;
  opt.modes_v = opt.modes_w = opt.modes_phi = 2;
  auto wing = std::make_shared<const models::hgw::HgwModel>(opt);
  Vec p = wing->default_params();
  p[wing->param_index("zeta")] = 0.003;
  const int iV = wing->param_index("V");
  p[iV] = 21.0;
  const int n = wing->dim();
  time_one_iteration("hgw 2+2+2", wrap(wing), p, iV, orbit(n, 1.47, 21.0, Vec::Constant(n, 0.01)), 10);
  return 0;
}
