#include "aerobif/campaigns/verify_outcome.hpp"

#include <fmt/format.h>

namespace aerobif::verify {
namespace {
/// A periodic outcome is "the LCO of branch B" when its amplitude is within 1 % of B's at p.
constexpr double kMatchTolerance = 1e-2;
/// A run that has not settled is reported as near the LCO of branch B within 5 % of B's amplitude.
constexpr double kNearTolerance = 5e-2;
/// Among the LCOs matching a settled motion, a stable one this close is preferred (see nearest_lco).
constexpr double kStableMatch = 1e-3;
}  // namespace

std::optional<Nearest> nearest_lco(const Context& c, double a, int mi, double within) {
  std::optional<Nearest> best;
  auto key = [](const Nearest& x) { return std::pair{!(x.lco.stable && x.rel <= kStableMatch), x.rel}; };
  for (BranchValues& v : periodic_candidates(c, c.params[c.free])) {
    const double d = rel_diff(a, v.p2p()[mi]);
    if (!std::isfinite(d) || d > within) continue;
    Nearest cand{std::move(v), d};
    if (!best || key(cand) < key(*best)) best = std::move(cand);
  }
  return best;
}

Outcome classify(const RunOutput& r, const Context& c, const cont::Vec& u_eq, double eq_scale, double bound, int mi) {
  Outcome o;
  o.p2p.resize(c.names.size());
  for (int i = 0; i < c.names.size(); ++i) o.p2p[i] = r.settled[static_cast<std::size_t>(i)].max - r.settled[static_cast<std::size_t>(i)].min;
  const std::string& mname = c.names.all[static_cast<std::size_t>(mi)];
  const std::string tunit = c.model.kind == "user" ? "" : " s";
  if (r.escaped) {
    o.kind = "grows";
    o.text = fmt::format("grows without bound (left |u - u_eq| <= {:.3g} at t = {:.6g}{})", bound, r.t_escape, tunit);
    if (r.status != cont::IntegrateStatus::stopped && r.status != cont::IntegrateStatus::complete)
      o.text += fmt::format("; the integration stopped there ({}: {}, |u - u_eq| = {:.3g})", cont::to_string(r.status),
                            r.message, (r.u_final - u_eq).lpNorm<Eigen::Infinity>());
    return o;
  }
  if (r.failed()) {
    o.kind = "failed";
    o.text = fmt::format("integration stopped at t = {:.6g}{}: {}", r.t_reached, tunit, r.message);
    if (u_eq.size() == r.u_final.size() && r.u_final.allFinite())
      o.text += fmt::format(" (|u - u_eq| = {:.3g} there)", (r.u_final - u_eq).lpNorm<Eigen::Infinity>());
    return o;
  }
  switch (r.overall.kind) {
    case cont::SettleKind::equilibrium: {
      o.distance = u_eq.size() ? (r.u_final - u_eq).lpNorm<Eigen::Infinity>() : kNaN;
      const bool same = u_eq.size() && o.distance <= 1e-4 * eq_scale;
      o.kind = same ? "equilibrium" : "other_equilibrium";
      o.text = same ? fmt::format("settles to the equilibrium (|u - u_eq| = {:.2e} at t = {:.6g}{})", o.distance,
                                  r.t_reached, tunit)
                    : fmt::format("settles to another equilibrium, |u - u_eq| = {:.4g}", o.distance);
      return o;
    }
    case cont::SettleKind::periodic: {
      o.kind = "periodic";
      o.period = r.overall.period;
      o.text = fmt::format("periodic, period {:.8g}{}, peak-to-peak {} {:.6g}", o.period, tunit, mname, o.p2p[mi]);
      if (auto m = nearest_lco(c, o.p2p[mi], mi, kMatchTolerance)) {
        o.match = m->lco;
        o.match_rel = m->rel;
      }
      if (o.match)
        o.text += fmt::format(" - the {} LCO of branch {} at this {} ({:.6g}, rel. diff {})",
                              stability_word(*o.match), o.match->branch, c.pname, o.match->p2p()[mi],
                              fmt_rel(o.match_rel));
      return o;
    }
    case cont::SettleKind::transient: {
      o.kind = r.overall.trend == cont::Trend::growing ? "grows" : r.overall.trend == cont::Trend::decaying ? "decays" : "irregular";
      o.text = fmt::format("not settled at t = {:.6g}{} ({}; peak-to-peak {} {:.6g} at the end)", r.t_reached, tunit,
                           cont::to_string(r.overall.trend), mname, o.p2p[mi]);
      // Back within 1 % of the start's distance from the equilibrium over the last quarter of the
      // run: returning to it, whatever the beating of slowly decaying modes makes of the trend.
      if (u_eq.size() == c.names.n && !r.t.empty()) {
        const double start = (r.setup.u0 - u_eq).lpNorm<Eigen::Infinity>();
        const double t_from = r.t.front() + 0.75 * (r.t.back() - r.t.front());
        double tail = 0.0;
        for (int i = 0; i < c.names.n; ++i) {
          const auto& x = r.x[static_cast<std::size_t>(i)];
          for (std::size_t k = x.size(); k-- > 0 && r.t[k] >= t_from;) tail = std::max(tail, std::abs(x[k] - u_eq[i]));
        }
        o.distance = tail;
        if (start > 0 && tail <= 1e-2 * start) {
          o.kind = "decays";
          o.text = fmt::format("returning to the equilibrium: |u - u_eq| fell from {:.3g} at the start to {:.3g} over the "
                               "last quarter of the run (t = {:.6g}{}), not yet settled",
                               start, tail, r.t_reached, tunit);
          return o;
        }
      }
      // Where it is heading: a weakly damped mode can keep a run beating around an LCO for
      // thousands of periods.
      o.near = nearest_lco(c, o.p2p[mi], mi, kNearTolerance);
      if (o.near)
        o.text += fmt::format(" - near the {} LCO of branch {} at this {} ({:.6g}, rel. diff {}{})",
                              stability_word(o.near->lco), o.near->lco.branch, c.pname,
                              o.near->lco.p2p()[mi], fmt_rel(o.near->rel),
                              std::isfinite(r.overall.period)
                                  ? fmt::format("; period {:.8g}{} vs {:.8g}{}", r.overall.period, tunit, o.near->lco.period, tunit)
                                  : std::string());
      return o;
    }
  }
  return o;
}

}  // namespace aerobif::verify
