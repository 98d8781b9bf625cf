#include "aerobif/campaigns/verify_plan.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_files.hpp"  // jacobian_not_finite

namespace aerobif::verify {
namespace {
using nlohmann::json;
/// A run is over as "grows without bound" beyond this many times max(1, |u_eq|, the orbit's
/// amplitude) from the equilibrium, or when its integration fails out there: the HGW's beam and
/// stall terms blow up in finite time at a few hundred times its LCO amplitudes.
constexpr double kEscapeFactor = 100.0;
}  // namespace

VerifyPlan make_plan(const Context& c, const VerifyPoint& pt, const SampledOrbit* sampled, const cont::Vec& u_eq,
                     double eq_scale, const VerifySettings& s) {
  const int n = c.names.n;
  VerifyPlan vp;
  IntegrationPlan& plan = vp.integration;
  std::vector<RunSetup>& setups = vp.setups;
  std::optional<Leading>& lead = vp.lead;
  double& delta = vp.delta;
  int& growth_periods = vp.growth_periods;
  BranchValues& reference = vp.reference;
  plan.periods = s.periods;
  plan.max_periods = s.max_periods;
  plan.rtol = s.rtol;
  plan.atol = s.atol;
  plan.settle.cycle_tolerance = std::min(1e-3, s.tolerance / 10.0);
  // Every state and monitor is judged, and a small one (a high in-plane mode of the HGW) can be
  // dominated by a harmonic that crosses its mean 5 or more times per period of the LCO.
  plan.settle.max_crossings_per_period = 12;
  plan.centre = u_eq;
  // The fastest oscillation of the diagram: its Hopf frequencies and LCO periods.
  for (const json& br : c.doc.at("branches")) {
    for (const json& sp : br.at("special"))
      if (sp.value("type", "") == "HB" && num_of(sp.value("omega", json())) > 0)
        plan.t_fast = std::min(plan.t_fast, 2 * std::numbers::pi / num_of(sp["omega"]));
    if (br.value("kind", "") == "periodic")
      for (const json& q : br.at("points"))
        if (num_of(q.value("period", json())) > 0) plan.t_fast = std::min(plan.t_fast, num_of(q["period"]));
  }
  if (pt.orbit) {
    plan.t_ref = pt.orbit->T;
    reference.branch = pt.branch->at("id").get<int>();
    reference.p = pt.p;
    reference.period = pt.orbit->T;
    reference.stability_known = stability_of(*pt.special).has_value();
    reference.stable = stability_of(*pt.special).value_or(false);
    reference.min = sampled->min;
    reference.max = sampled->max;
    reference.source = "orbit";
    const cont::Vec u_orb = pt.orbit->U.col(0);
    if (pt.mode == Mode::orbit) {
      plan.expected_period = pt.orbit->T;
      reference.slowest = slowest_multiplier(*pt.special);
      plan.slowest = reference.slowest;
      reference.p2p().head(n).cwiseAbs().maxCoeff(&plan.main_state);
      setups.push_back({"on_orbit", "history.csv", u_orb, "u(0) of the collocation orbit"});
    } else {
      setups.push_back({"inside", "history-inside.csv", u_eq + (1 - s.epsilon) * (u_orb - u_eq),
                        fmt::format("u_eq + (1 - {:g})(u_orbit(0) - u_eq)", s.epsilon)});
      setups.push_back({"outside", "history-outside.csv", u_eq + (1 + s.epsilon) * (u_orb - u_eq),
                        fmt::format("u_eq + (1 + {:g})(u_orbit(0) - u_eq)", s.epsilon)});
    }
    const double amp = reference.p2p().head(n).cwiseAbs().maxCoeff();
    plan.bound = kEscapeFactor * std::max(eq_scale, amp);
  } else {
    cont::Mat J(n, n);
    c.model.system->jacobian(u_eq, c.params, J);
    if (const std::string bad = jacobian_not_finite(J, u_eq, c.model.state_names); !bad.empty())
      throw InputError(c.manifest_path.string(), pt.key, bad);
    lead = leading_mode(J);
    delta = s.perturb * eq_scale;
    setups.push_back({"perturbed_equilibrium", "history.csv", u_eq + delta * lead->d,
                      fmt::format("u_eq + {:.3g} d (d: real part of the eigenvector of the rightmost eigenvalue, max |d_i| = 1)", delta)});
    if (pt.mode == Mode::branch_periodic) {
      reference = pt.interpolated.front();
      plan.t_ref = reference.period;
      plan.expected_period = reference.period;
      if (reference.stable) {
        plan.slowest = reference.slowest;
        reference.p2p().head(n).cwiseAbs().maxCoeff(&plan.main_state);
      }
      plan.bound = kEscapeFactor * std::max(eq_scale, reference.p2p().head(n).cwiseAbs().maxCoeff());
      // From delta the oscillation needs ln(A/delta)/Re(lambda) to grow to the LCO's amplitude A
      // before it can settle at all: near a Hopf point (small Re lambda) far more than 10 x --periods.
      // Added to the default longest run (an explicit --max-periods is kept), at most 10 x that.
      const double amp = 0.5 * reference.p2p().head(n).cwiseAbs().maxCoeff();
      const double re = lead->lambda.real();
      if (!s.max_periods_given && re > 0 && amp > delta && plan.t_ref > 0 && std::isfinite(plan.t_ref)) {
        const double growth = std::log(amp / delta) / re / plan.t_ref;
        growth_periods = static_cast<int>(std::min(std::ceil(growth), 10.0 * s.max_periods));
        plan.max_periods = s.max_periods + growth_periods;
      }
    } else {
      plan.t_ref = lead->t_ref;
      plan.extend_when_decaying = false;
      plan.bound = kEscapeFactor * eq_scale;
    }
  }
  if (!(plan.t_ref > 0) || !std::isfinite(plan.t_ref))
    throw InputError(c.diagram_path.string(), pt.key, "no usable time scale (period) at this point");
  return vp;
}

}  // namespace aerobif::verify
