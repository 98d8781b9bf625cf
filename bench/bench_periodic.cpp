// Periodic-orbit continuation speed: seconds per continuation step (corrector, tangent and
// Floquet multipliers) as NTST grows (n = 10) and for n = 100 states, NCOL = 4.
//   run: build/bench/bench_periodic      (tools/bench runs every benchmark)
// The problem: a Hopf normal-form pair (growth p − 0.5, cubic saturation) driving n − 2 damped
// states through a dense coupling, u' = A u + nonlinear terms: every Gauss point needs a dense
// n×n Jacobian, and the Floquet problem is n-dimensional.
#include <chrono>
#include <fmt/format.h>
#include <random>

#include <cont/po/periodic_continuer.hpp>

namespace {
using namespace cont;
using namespace cont::po;

struct DrivenHopf {
  int n;
  Mat C;
  std::vector<std::string> names{"p"};
  explicit DrivenHopf(int n_) : n(n_), C(Mat::Zero(n_, n_)) {
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 2; i < n; ++i)
      for (int j = 0; j < n; ++j) C(i, j) = 0.3 * g(rng) / std::sqrt(double(n));
    for (int i = 2; i < n; ++i) C(i, i) = -2.0 - 0.1 * i;
  }
  int dim() const { return n; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    const double r2 = u[0] * u[0] + u[1] * u[1], g = p[0] - 0.5 - r2;
    f.noalias() = C * u;
    f[0] = g * u[0] - 2.0 * u[1];
    f[1] = 2.0 * u[0] + g * u[1];
    for (int i = 2; i < n; ++i) f[i] += u[0] * u[0];
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    const double r2 = u[0] * u[0] + u[1] * u[1], g = p[0] - 0.5 - r2;
    J = C;
    J(0, 0) = g - 2 * u[0] * u[0];
    J(0, 1) = -2.0 - 2 * u[0] * u[1];
    J(1, 0) = 2.0 - 2 * u[0] * u[1];
    J(1, 1) = g - 2 * u[1] * u[1];
    for (int i = 2; i < n; ++i) J(i, 0) += 2 * u[0];
  }
};

void bench(int n, int ntst, int steps) {
  auto sys = wrap(DrivenHopf(n));
  Vec params(1);
  params << 0.5;
  PeriodicSettings ps;
  ps.ntst = ntst;
  ps.ds = 0.02;
  ps.ds_max = 0.02;
  ps.p_min = 0.0;
  ps.p_max = 10.0;
  ps.max_points = steps + 1;
  ps.adapt_every = 0;
  PeriodicProblem prob(sys, params, 0, ps.ncol);
  CVec q = CVec::Zero(n);
  q[0] = 1.0 / std::sqrt(2.0);
  q[1] = Complex(0, -1.0 / std::sqrt(2.0));
  Labeler labels;
  PeriodicContinuer run(prob, ps, labels, start_from_hopf(prob, Vec::Zero(n), 0.5, 2.0, q, ps, "HB1"), 1);
  const auto t0 = std::chrono::steady_clock::now();
  int done = 0;
  while (run.advance()) ++done;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& br = run.branch();
  double worst = 0.0;
  for (const auto& pt : br.points) worst = std::max(worst, pt.floquet.trivial_error);
  fmt::print("n = {:>3}  NTST = {:>3}: {:7.4f} s per step ({} steps, {:.2f} s), trivial multiplier error <= {:.1e}\n",
             n, ntst, secs / std::max(1, done + 1), done + 1, secs, worst);
}
}  // namespace

int main() {
  fmt::print("periodic continuation, NCOL = 4, fixed step, no mesh adaptation\n");
  for (int ntst : {20, 40, 80, 160}) bench(10, ntst, 10);
  bench(100, 40, 5);
  return 0;
}
