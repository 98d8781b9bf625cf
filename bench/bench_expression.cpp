// Evaluation speed of user-defined expression models (models::ExpressionModel tapes) against the
// same vector fields hand-written as C++ lambdas.
//
// Run:  ninja -C build bench_expression && build/bench/bench_expression
// Prints evaluations per second of f and of ∂f/∂x (and B, C on the tape) for the Brusselator
// and for a generated 20-state Lorenz-96 ring with a sine term:
//   x_i' = (x_{i+1} - x_{i-2}) x_{i-1} - x_i + F + c sin(x_i)   (indices mod 20).
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/core.h>
#include <string>
#include <vector>

#include "cont/system.hpp"
#include "models/expression/expression_model.hpp"

// The model plugs into the continuation engine with every derivative exact (cont::wrap).
static_assert(cont::VectorField<models::ExpressionModel> && cont::HasJacobian<models::ExpressionModel> &&
              cont::HasParamDerivative<models::ExpressionModel> && cont::HasSecondDerivative<models::ExpressionModel> &&
              cont::HasThirdDerivative<models::ExpressionModel>);

namespace {

using Clock = std::chrono::steady_clock;
double sink = 0.0;  // results feed this, so the compiler cannot drop the work

/// Calls `body(i)` repeatedly for ~`seconds`, five times, and returns the best calls per second
/// (the machine may be shared: the best run is the least disturbed one).
template <class Body>
double rate(Body&& body, double seconds = 0.1) {
  double best = 0.0;
  long calls = 0;
  for (int rep = 0; rep < 5; ++rep) {
    long done = 0;
    long batch = 64;
    const auto start = Clock::now();
    double elapsed = 0.0;
    while (elapsed < seconds) {
      for (long i = 0; i < batch; ++i) body(calls + i);
      calls += batch;
      done += batch;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
      batch *= 2;
    }
    best = std::max(best, static_cast<double>(done) / elapsed);
  }
  return best;
}

void row(const char* what, double tape, double cpp) {
  if (cpp > 0) {
    fmt::print("  {:<24} {:>12.3e} /s   C++ {:>12.3e} /s   tape/C++ = {:.2f}\n", what, tape, cpp, tape / cpp);
  } else {
    fmt::print("  {:<24} {:>12.3e} /s\n", what, tape);
  }
}

/// Benchmarks one model against its lambdas. `x` is perturbed each call (loop-carried input).
template <class Rhs, class Jac>
void run(const char* title, const models::ExpressionModel& m, Eigen::VectorXd x, const Eigen::VectorXd& p,
         Rhs&& cpp_rhs, Jac&& cpp_jac) {
  const int n = m.dim();
  Eigen::VectorXd f(n), g(n);
  Eigen::MatrixXd J(n, n), K(n, n);
  // Same answer first: the benchmark compares equal work.
  m.rhs(x, p, f);
  cpp_rhs(x, p, g);
  m.jacobian(x, p, J);
  cpp_jac(x, p, K);
  fmt::print("{} (n = {}, {} Jacobian nonzeros, f tape {} instr / {} slots, J tape {} instr / {} slots)\n",
             title, n, m.jacobian_pattern().size(), m.rhs_tape().code().size(), m.rhs_tape().num_slots(),
             m.jacobian_tape().code().size(), m.jacobian_tape().num_slots());
  fmt::print("  max |f_tape - f_C++| = {:.2e}, max |J_tape - J_C++| = {:.2e}\n", (f - g).cwiseAbs().maxCoeff(),
             (J - K).cwiseAbs().maxCoeff());
  auto nudge = [&](long i) { x[i % n] += (i & 1 ? 1e-9 : -1e-9); };

  const double r_tape = rate([&](long i) { nudge(i); m.rhs(x, p, f); sink += f[0]; });
  const double r_cpp = rate([&](long i) { nudge(i); cpp_rhs(x, p, f); sink += f[0]; });
  row("rhs", r_tape, r_cpp);
  const double j_tape = rate([&](long i) { nudge(i); m.jacobian(x, p, J); sink += J(0, 0); });
  const double j_cpp = rate([&](long i) { nudge(i); cpp_jac(x, p, J); sink += J(0, 0); });
  row("jacobian", j_tape, j_cpp);
  const double fj_tape = rate([&](long i) { nudge(i); m.rhs_and_jacobian(x, p, f, J); sink += J(0, 0) + f[0]; });
  const double fj_cpp = rate([&](long i) {
    nudge(i);
    cpp_rhs(x, p, f);
    cpp_jac(x, p, J);
    sink += J(0, 0) + f[0];
  });
  row("rhs_and_jacobian", fj_tape, fj_cpp);
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(n, 0.1, 0.9), b = Eigen::VectorXd::LinSpaced(n, -1, 1);
  row("B(a, b) (Taylor<2>)", rate([&](long i) { nudge(i); m.second_derivative(x, p, a, b, f); sink += f[0]; }), 0);
  row("C(a, b, a) (Taylor<3>)", rate([&](long i) { nudge(i); m.third_derivative(x, p, a, b, a, f); sink += f[0]; }), 0);
}

}  // namespace

int main() {
  {
    const models::ExpressionModel m({"x", "y"}, {{"a", 1.0}, {"b", 3.0}},
                                    {{"x", "a - (b + 1)*x + x^2*y"}, {"y", "b*x - x^2*y"}});
    auto rhs = [](const Eigen::VectorXd& u, const Eigen::VectorXd& p, Eigen::VectorXd& f) {
      const double x = u[0], y = u[1], a = p[0], b = p[1];
      f[0] = a - (b + 1) * x + x * x * y;
      f[1] = b * x - x * x * y;
    };
    auto jac = [](const Eigen::VectorXd& u, const Eigen::VectorXd& p, Eigen::MatrixXd& J) {
      const double x = u[0], y = u[1], b = p[1];
      J(0, 0) = -(b + 1) + 2 * x * y;
      J(0, 1) = x * x;
      J(1, 0) = b - 2 * x * y;
      J(1, 1) = -x * x;
    };
    run("Brusselator", m, Eigen::Vector2d(1.1, 2.9), m.default_params(), rhs, jac);
  }
  {
    constexpr int n = 20;
    std::vector<std::string> states;
    std::vector<std::pair<std::string, std::string>> eqs;
    for (int i = 0; i < n; ++i) states.push_back(fmt::format("x{}", i));
    for (int i = 0; i < n; ++i) {
      const auto s = [&](int k) { return states[static_cast<std::size_t>((i + k + n) % n)]; };
      eqs.emplace_back(states[static_cast<std::size_t>(i)],
                       fmt::format("({} - {})*{} - {} + F + c*sin({})", s(1), s(-2), s(-1), s(0), s(0)));
    }
    const models::ExpressionModel m(states, {{"F", 8.0}, {"c", 0.5}}, eqs);
    auto rhs = [](const Eigen::VectorXd& x, const Eigen::VectorXd& p, Eigen::VectorXd& f) {
      for (int i = 0; i < n; ++i) {
        f[i] = (x[(i + 1) % n] - x[(i + n - 2) % n]) * x[(i + n - 1) % n] - x[i] + p[0] + p[1] * std::sin(x[i]);
      }
    };
    auto jac = [](const Eigen::VectorXd& x, const Eigen::VectorXd& p, Eigen::MatrixXd& J) {
      J.setZero();
      for (int i = 0; i < n; ++i) {
        const int ip = (i + 1) % n, im = (i + n - 1) % n, imm = (i + n - 2) % n;
        J(i, ip) = x[im];
        J(i, imm) = -x[im];
        J(i, im) = x[ip] - x[imm];
        J(i, i) = -1 + p[1] * std::cos(x[i]);
      }
    };
    Eigen::VectorXd x0(n);
    for (int i = 0; i < n; ++i) x0[i] = std::sin(0.7 * i) + 0.1;
    run("Lorenz-96 + sine, 20 states (generated)", m, x0, m.default_params(), rhs, jac);
  }
  fmt::print("(checksum {:.3g})\n", sink);
  return 0;
}
