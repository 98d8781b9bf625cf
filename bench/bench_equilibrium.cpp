// Equilibrium continuation speed: points per second for n = 2, 20, 200 dense states, and where
// the time goes (corrector vs eigenvalues vs test functions vs location of special points).
//   run: build/bench/bench_equilibrium      (tools/bench runs every benchmark)
// The problem: u' = A(p) u − u³ (componentwise) with a dense, stable A whose leading 2×2 block is
// a Hopf normal form with growth p − 0.5, so the trivial branch has one HB at p = 0.5 and every
// point needs a dense n×n eigenvalue problem. Exact Jacobian, as a model would provide.
#include <chrono>
#include <fmt/format.h>
#include <random>

#include <cont/equilibrium_run.hpp>

namespace {
using namespace cont;

struct DenseHopf {
  int n;
  Mat A0;
  std::vector<std::string> names{"p"};
  explicit DenseHopf(int n_) : n(n_), A0(Mat::Zero(n_, n_)) {
    std::mt19937 rng(42);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A0(i, j) = g(rng) * 0.3 / std::sqrt(double(n));
    A0.diagonal().array() -= 2.0;
    A0.topRows(2).setZero();  // the Hopf pair does not feel the others: its growth is exactly p − 0.5
    A0(0, 1) = -1.0;
    A0(1, 0) = 1.0;
  }
  int dim() const { return n; }
  const std::vector<std::string>& param_names() const { return names; }
  void rhs(CVecRef u, CVecRef p, VecRef f) const {
    f.noalias() = A0 * u;
    f[0] += (p[0] - 0.5) * u[0];
    f[1] += (p[0] - 0.5) * u[1];
    f.array() -= u.array().cube();
  }
  void jacobian(CVecRef u, CVecRef p, MatRef J) const {
    J = A0;
    J(0, 0) += p[0] - 0.5;
    J(1, 1) += p[0] - 0.5;
    J.diagonal().array() -= 3.0 * u.array().square();
  }
};

void bench(int n, int repeats) {
  auto sys = wrap(DenseHopf(n));
  Vec params(1);
  params << 0.0;
  EquilibriumProblem prob(sys, params, 0);
  Settings s;
  s.p_min = 0.0;
  s.p_max = 1.0;
  s.ds = 0.005;
  s.ds_max = 0.005;  // a fixed step: the same number of points for every n
  s.max_points = 100000;
  Timings total;
  std::size_t points = 0;
  int hb = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    Labeler labels;
    const auto run = run_equilibria(prob, s, labels, start_from_guess(prob, Vec::Zero(n), s));
    const Branch& br = run.branches[0];
    points += br.points.size();
    hb += static_cast<int>(br.special_points(PointType::HB).size());
    total.corrector += br.timings.corrector;
    total.spectrum += br.timings.spectrum;
    total.tests += br.timings.tests;
    total.locate += br.timings.locate;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sum = total.corrector + total.spectrum + total.tests + total.locate;
  fmt::print("n = {:>3}: {:>8.0f} points/s ({} points, {} HB, {:.3f} s) | corrector {:4.1f}%  "
             "eigenvalues {:4.1f}%  tests {:4.1f}%  location+l1 {:4.1f}%\n",
             n, points / secs, points, hb, secs, 100 * total.corrector / sum,
             100 * total.spectrum / sum, 100 * total.tests / sum, 100 * total.locate / sum);
}
}  // namespace

int main() {
  fmt::print("equilibrium continuation, dense exact Jacobian, p in [0, 1], ds = 0.005\n");
  bench(2, 200);
  bench(20, 20);
  bench(200, 1);
  return 0;
}
