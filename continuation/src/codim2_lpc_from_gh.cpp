#include "cont/codim2/lpc_from_gh.hpp"

#include <cstdlib>

#include "cont/spectrum.hpp"

namespace cont {

std::optional<po::Orbit> lpc_near_generalised_hopf(std::shared_ptr<const System> sys,
                                                   const Vec& params, int pa, int pb,
                                                   const Curve& hopf, const CurveSpecialPoint& gh,
                                                   po::PeriodicSettings ps, double& pb_value,
                                                   std::string* why) {
  const int n = sys->dim();
  // Curve points next to GH on its subcritical side, nearest first.
  std::vector<std::size_t> rows;
  for (int k = 1; k <= 4; ++k)
    for (int sgn : {-1, +1}) {
      const long r = static_cast<long>(gh.row) + sgn * k;
      if (r < 0 || r >= static_cast<long>(hopf.points.size())) continue;
      const CurvePoint& pt = hopf.points[r];
      if (pt.data.l1 > 0 && pt.data.omega > 0 && pt.label.empty()) rows.push_back(r);
    }
  if (rows.empty()) {
    if (why) *why = "no Hopf point with l1 > 0 next to " + gh.label;
    return std::nullopt;
  }
  ps.max_points = std::min(ps.max_points, 80);
  for (std::size_t r : rows) {
    const CurvePoint& pt = hopf.points[r];
    Vec par = params;
    par[pa] = pt.pa;
    par[pb] = pt.pb;
    Mat A(n, n);
    sys->jacobian(pt.u, par, A);
    const CVec q = refine_eigenvector(A, Complex(0.0, pt.data.omega), CVec::Ones(n));
    po::PeriodicProblem prob(sys, par, pa, ps.ncol);
    Labeler scratch;  // the probing branch is not part of the run: its labels are not kept
    po::PeriodicContinuer lco(prob, ps, scratch,
                              po::start_from_hopf(prob, pt.u, pt.pa, pt.data.omega, q, ps, "HB"), 0);
    while (lco.advance()) {
      for (const auto& sp : lco.branch().special)
        if (sp.type == PointType::LPC && sp.located == Located::converged) {
          pb_value = pt.pb;
          return sp.point.orbit;
        }
    }
  }
  if (why) *why = "the cycles from the Hopf points next to " + gh.label + " do not fold";
  return std::nullopt;
}

}  // namespace cont
