// HGW model evaluation speed: right-hand sides and exact Jacobians per second for 2+2+2, 4+4+4
// and 6+6+6 modes (24 quadrature points), at a non-trivial state near the flutter speed.
//   run: build/bench/bench_hgw      (tools/bench runs every benchmark)
#include <chrono>
#include <fmt/format.h>

#include "models/hgw/hgw_model.hpp"

namespace {
template <class F>
double per_second(F&& f, double min_seconds = 0.3) {
  long n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double el = 0.0;
  do {
    for (int i = 0; i < 100; ++i) f();
    n += 100;
    el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (el < min_seconds);
  return n / el;
}
}  // namespace

int main() {
  fmt::print("HGW model, default aerodynamics, V = 18 m/s, zeta = 0.003\n");
  for (int modes : {2, 4, 6}) {
    models::hgw::Options opt;
    opt.modes_v = opt.modes_w = opt.modes_phi = modes;
    const models::hgw::HgwModel wing(opt);
    Eigen::VectorXd p = wing.default_params();
    p[wing.param_index("V")] = 18.0;
    p[wing.param_index("zeta")] = 0.003;
    const int n = wing.dim();
    Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -0.02, 0.03), f(n);
    Eigen::MatrixXd J(n, n);
    const double rhs = per_second([&] { wing.rhs(x, p, f); });
    const double jac = per_second([&] { wing.jacobian(x, p, J); });
    fmt::print("{}+{}+{} modes ({:>2} states): rhs {:>9.0f}/s ({:6.2f} us)   jacobian {:>8.0f}/s ({:7.1f} us)\n", modes,
               modes, modes, n, rhs, 1e6 / rhs, jac, 1e6 / jac);
  }
  return 0;
}
