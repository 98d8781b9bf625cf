#include "cont/codim2/hopf_point.hpp"

#include <Eigen/LU>

#include "cont/codim2/hopf_system.hpp"
#include "cont/lyapunov.hpp"

namespace cont {

HopfPoint refine_hopf_point(std::shared_ptr<const System> sys, const Vec& params, int free,
                            const Vec& u0, double p0, double omega0, const CVec& q0, double tol,
                            int max_iterations) {
  HopfPoint hp;
  HopfSystem hs(sys, params, {free});
  Vec z = hs.make_unknowns(u0, Vec::Constant(1, p0), omega0, q0);
  Vec G;
  Mat Gz;
  for (hp.iterations = 1; hp.iterations <= max_iterations; ++hp.iterations) {
    hs.residual(z, G);
    if (!G.allFinite()) {
      hp.reason = "the Hopf system is not finite at the iterate";
      return hp;
    }
    hs.jacobian(z, Gz);
    Eigen::FullPivLU<Mat> lu(Gz);
    if (!lu.isInvertible()) {
      hp.reason = "singular Hopf system (a Bogdanov–Takens or degenerate point?)";
      return hp;
    }
    const Vec dz = lu.solve(-G);
    z += dz;
    hs.set_reference(z);
    if (!z.allFinite()) {
      hp.reason = "Newton diverged";
      return hp;
    }
    if (dz.lpNorm<Eigen::Infinity>() <= tol * std::max(1.0, z.lpNorm<Eigen::Infinity>())) {
      hp.converged = true;
      break;
    }
  }
  if (!hp.converged) {
    hp.reason = "Newton did not converge on the Hopf system";
    return hp;
  }
  if (hs.kappa(z) <= 0.0) {
    hp.converged = false;
    hp.reason = "converged to a neutral saddle (κ ≤ 0), not a Hopf point";
    return hp;
  }
  hp.u = hs.state(z);
  hp.p = hs.free_value(z, 0);
  hp.omega = std::sqrt(hs.kappa(z));
  const LyapunovResult lr =
      first_lyapunov_coefficient(*sys, hp.u, hs.params_at(z), hp.omega, hs.eigenvector(z));
  hp.l1 = lr.l1;
  hp.q = lr.q;
  return hp;
}

HopfSensitivity hopf_sensitivity(std::shared_ptr<const System> sys, const Vec& params, int free,
                                 const HopfPoint& hp, const std::vector<int>& design) {
  HopfSystem hs(sys, params, {free});
  Vec z = hs.make_unknowns(hp.u, Vec::Constant(1, hp.p), hp.omega, hp.q);
  Mat Gz;
  hs.jacobian(z, Gz);
  Eigen::PartialPivLU<Mat> lu(Gz);
  HopfSensitivity out;
  out.dp.resize(design.size());
  out.domega.resize(design.size());
  const int n = hs.n();
  for (std::size_t j = 0; j < design.size(); ++j) {
    const Vec dz = lu.solve(-hs.param_column(z, design[j]));
    out.dp[j] = dz[2 * n + 1];
    // κ = ω²: dω = dκ / (2ω).
    out.domega[j] = dz[2 * n] / (2.0 * hp.omega);
  }
  return out;
}

}  // namespace cont
