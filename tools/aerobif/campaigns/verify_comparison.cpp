#include "aerobif/campaigns/verify_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace aerobif::verify {

double interpolation_uncertainty(const BranchValues& b, double chosen, double linear) {
  if (b.source != "interpolated") return 0.0;
  if (b.interpolation == "linear") return kNaN;
  return rel_diff(linear, chosen);
}

Comparison compare(const RunOutput& r, const BranchValues& b, const Context& c, double tolerance) {
  Comparison cmp;
  cmp.period_rel = rel_diff(r.overall.period, b.period);
  const double pu = interpolation_uncertainty(b, b.period, b.linear_period);
  cmp.period_judged = !(pu > tolerance);
  const cont::Vec bp = b.p2p();
  const double state_scale = c.names.n > 0 ? bp.head(c.names.n).cwiseAbs().maxCoeff() : 0.0;
  cmp.p2p_rel = cont::Vec::Constant(c.names.size(), kNaN);
  cmp.excluded.assign(static_cast<std::size_t>(c.names.size()), "");
  cmp.max_rel = cmp.period_judged ? cmp.period_rel : 0.0;
  cmp.worst = "period";
  double states_rel = 0.0;  // the worst judged state so far (states come before the monitors)
  for (int i = 0; i < c.names.size(); ++i) {
    const cont::Settled& s = r.settled[static_cast<std::size_t>(i)];
    const double sim = s.max - s.min;
    cmp.p2p_rel[i] = rel_diff(sim, bp[i]);
    const bool big = i < c.names.n ? std::abs(bp[i]) >= 1e-6 * state_scale && std::abs(bp[i]) > 0
                                   : std::abs(bp[i]) > 1e-9 * std::max({std::abs(b.max[i]), std::abs(b.min[i]), 1e-300});
    const double u = b.source == "interpolated" ? interpolation_uncertainty(b, bp[i], b.linear_max[i] - b.linear_min[i]) : 0.0;
    std::string& why = cmp.excluded[static_cast<std::size_t>(i)];
    // A monitor that hardly varies on the orbit (r2 = x² + y² on a circle): its peak-to-peak is
    // the difference of two nearly equal numbers, each known only to about the states' agreement
    // times its size, so its relative difference can be no sharper than that times size / swing.
    const double size = i < c.names.n ? 0.0 : std::max(std::abs(b.max[i]), std::abs(b.min[i]));
    const double conditioned = size > 0 && bp[i] != 0 ? states_rel * size / std::abs(bp[i]) : 0.0;
    if (!big) why = i < c.names.n ? "amplitude below 1e-6 of the largest" : "amplitude below 1e-9 of its value";
    else if (!std::isfinite(cmp.p2p_rel[i])) why = "no value";
    else if (u > tolerance) {
      why = fmt::format("interpolation between branch points uncertain to {:.1e}", u);
      ++cmp.n_excluded_interpolation;
    } else if (conditioned > tolerance) {
      why = fmt::format("nearly constant on the orbit (peak-to-peak {:.1e} of its value): with the states agreeing "
                        "to {:.1e} its peak-to-peak is known to {:.1e} only", std::abs(bp[i]) / size, states_rel,
                        conditioned);
    }
    if (why.empty() && i < c.names.n) states_rel = std::max(states_rel, cmp.p2p_rel[i]);
    if (why.empty() && !(cmp.p2p_rel[i] <= cmp.max_rel)) {
      cmp.max_rel = cmp.p2p_rel[i];
      cmp.worst = c.names.all[static_cast<std::size_t>(i)];
    }
  }
  return cmp;
}

}  // namespace aerobif::verify
