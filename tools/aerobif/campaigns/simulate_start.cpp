#include "aerobif/campaigns/simulate_start.hpp"

#include <Eigen/LU>
#include <cmath>
#include <fmt/format.h>

#include <cont/spectrum.hpp>

#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_files.hpp"  // jacobian_not_finite

namespace aerobif {
namespace {

/// [simulate].initial as a full state vector, or an empty vector when not given.
cont::Vec initial_table(const CaseSpec& spec, const ModelInstance& model) {
  const auto& given = spec.simulate.initial;
  if (given.empty()) return {};
  const int n = static_cast<int>(model.state_names.size());
  cont::Vec u = cont::Vec::Zero(n);
  for (const auto& [name, value] : given) {
    const int k = model.state_index(name);
    if (k < 0) throw InputError(spec.path, "simulate.initial." + name, "unknown state");
    u[k] = value;
  }
  if (static_cast<int>(given.size()) != n) {
    std::string missing;
    for (const auto& s : model.state_names) {
      bool found = false;
      for (const auto& [name, v] : given) found = found || name == s;
      if (!found) missing += (missing.empty() ? "" : ", ") + s;
    }
    throw InputError(spec.path, "simulate.initial",
                     fmt::format("partial table: give every state or none (missing: {})", missing));
  }
  return u;
}

/// Damped Newton on f(u, p) = 0 from u; "" on success, else the reason.
std::string find_equilibrium(const cont::System& sys, const cont::Vec& p, cont::Vec& u, int& iterations) {
  const int n = sys.dim();
  cont::Vec f(n), ft(n);
  cont::Mat J(n, n);
  sys.rhs(u, p, f);
  if (!f.allFinite()) return "f is not finite at the guess";
  // The guess is the equilibrium: no Jacobian needed (it may be infinite there, as of x^0.5 at 0,
  // which the caller then reports as such).
  iterations = 0;
  if (f.lpNorm<Eigen::Infinity>() == 0.0) return "";
  for (iterations = 1; iterations <= 50; ++iterations) {
    sys.jacobian(u, p, J);
    if (!J.allFinite()) return "the Jacobian is not finite";
    const Eigen::FullPivLU<cont::Mat> lu(J);
    if (!lu.isInvertible()) return "singular Jacobian";
    const cont::Vec du = lu.solve(-f);
    double lambda = 1.0;
    cont::Vec ut;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, lambda *= 0.5) {
      ut = u + lambda * du;
      sys.rhs(ut, p, ft);
      accepted = ft.allFinite() && ft.norm() <= (1.0 - 1e-4 * lambda) * f.norm() + 1e-300;
    }
    if (!accepted) return "no decrease of |f| along the Newton direction";
    const double step = (ut - u).lpNorm<Eigen::Infinity>();
    u = ut;
    f = ft;
    if (step <= 1e-12 * std::max(1.0, u.lpNorm<Eigen::Infinity>()) || f.lpNorm<Eigen::Infinity>() == 0.0)
      return "";
  }
  return "no convergence in 50 iterations";
}

}  // namespace

Start initial_state(const CaseSpec& spec, const ModelInstance& model) {
  Start s;
  const cont::Vec table = initial_table(spec, model);
  if (!spec.simulate.perturb) {
    s.u0 = table;
    return s;
  }
  const cont::System& sys = *model.system;
  const int n = sys.dim();
  cont::Vec u = table.size() ? table : cont::Vec::Zero(n);
  const std::string why = find_equilibrium(sys, model.params, u, s.newton_iterations);
  if (!why.empty())
    throw InputError(spec.path, "simulate.perturb",
                     fmt::format("no equilibrium found by Newton from {}: {}",
                                 table.size() ? "simulate.initial" : "the zero state", why));
  cont::Mat J(n, n);
  sys.jacobian(u, model.params, J);
  if (const std::string bad = jacobian_not_finite(J, u, model.state_names); !bad.empty())
    throw InputError(spec.path, "simulate.perturb", bad + " (start from simulate.initial without perturb)");
  const cont::Spectrum spec_j = cont::compute_spectrum(J, true);
  // Rightmost eigenvalue (first: sorted by decreasing real part); for a complex pair, the
  // eigenvector rotated so that its largest component is real, then its real part.
  cont::CVec v = spec_j.vectors.col(0);
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  v *= std::conj(v[k]) / std::abs(v[k]);
  cont::Vec d = v.real();
  d /= d.lpNorm<Eigen::Infinity>();
  s.from_equilibrium = true;
  s.equilibrium = u;
  s.direction = d;
  s.eigenvalue = spec_j.values[0];
  s.u0 = u + *spec.simulate.perturb * d;
  return s;
}

}  // namespace aerobif
