#include "cont/equilibrium_run.hpp"

#include <deque>
#include <fmt/format.h>
#include <limits>

#include "cont/branch_switch.hpp"
#include "cont/lyapunov.hpp"

namespace cont {
namespace {
/// l1 is reported only while its estimated relative error κ³ε stays below this: beyond it, not
/// even its sign (the criticality) can be trusted to a margin.
constexpr double kLyapunovMaxRelativeError = 0.1;
}  // namespace

void annotate_hopf(const EquilibriumProblem& prob, SpecialPoint& sp) {
  const Vec& params = prob.params_at([&] {
    Vec y(prob.n() + 1);
    y << sp.point.u, sp.point.p;
    return y;
  }());
  const Vec par = params;  // params_at returns a scratch reference; keep a copy
  const LyapunovResult r =
      first_lyapunov_coefficient(prob.system(), sp.point.u, par, sp.omega, sp.critical_vectors.col(0));
  sp.first_lyapunov = r.l1;
  sp.critical_vectors.resize(prob.n(), 2);
  sp.critical_vectors.col(0) = r.q;
  sp.critical_vectors.col(1) = r.p;
  // Exact derivatives leave round-off only; finite-difference third derivatives carry a relative
  // error near 1e-6 (ε^(1/3) steps on an exact B, more without): call |l1| below that degenerate.
  const double scale = std::max(1.0, std::abs(r.l1));
  const double zero = r.derivatives == Derivative::exact ? 1e-12 * scale : 1e-6 * scale;
  sp.criticality = criticality(r.l1, zero);
  // Near a Bogdanov–Takens point the Hopf pair is nearly defective: with ⟨p, q⟩ = 1 and |q| = 1,
  // κ = |p| grows like 1/ω, and the formula's solves lose about κ³ε of relative accuracy
  // (measured on BT normal forms: 0.7 % at κ³ε = 7e-3, a wrong sign at κ³ε = 2e2).
  const double kappa = r.p.norm();
  const double l1_error = kappa * kappa * kappa * std::numeric_limits<double>::epsilon();
  if (std::isfinite(r.l1) && l1_error > kLyapunovMaxRelativeError) {
    sp.note = fmt::format(
        "l1 not reliable: the Hopf pair is nearly defective (omega = {:.3g}, eigenvalue condition "
        "{:.3g}: near a Bogdanov-Takens point), estimated relative error {:.2g} of the computed "
        "value {:.6g}",
        sp.omega, kappa, l1_error, r.l1);
    sp.first_lyapunov = std::nan("");
    sp.criticality = "unknown";
  }
}

namespace {
double distance_to_branch(const Vec& y, const Branch& br) {
  double best = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(y.size()) - 1;
  Vec a(n + 1), b(n + 1);
  for (std::size_t i = 0; i + 1 < br.points.size(); ++i) {
    a << br.points[i].u, br.points[i].p;
    b << br.points[i + 1].u, br.points[i + 1].p;
    const Vec d = b - a;
    const double len2 = d.squaredNorm();
    const double tt = len2 > 0 ? std::clamp((y - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + tt * d - y).norm());
  }
  if (br.points.size() == 1) {
    a << br.points[0].u, br.points[0].p;
    best = (a - y).norm();
  }
  return best;
}
}  // namespace

EquilibriumRun run_equilibria(const EquilibriumProblem& prob, const Settings& s, Labeler& labels,
                              BranchStart start, int first_branch_id,
                              const RunObserver& observer) {
  const int n = prob.n();
  EquilibriumRun run;
  struct KnownBP {
    Vec y;
    std::string label;
  };
  std::vector<KnownBP> known_bps;
  std::deque<BranchStart> queue{std::move(start)};
  int next_id = first_branch_id;

  auto hook = [&](SpecialPoint& sp) {
    if (sp.type == PointType::HB) annotate_hopf(prob, sp);
  };

  while (!queue.empty() && static_cast<int>(run.branches.size()) < s.max_branches) {
    BranchStart bs = std::move(queue.front());
    queue.pop_front();
    EquilibriumContinuer cont(prob, s, labels, bs, next_id++, hook);
    std::size_t reported = 0;
    auto report_specials = [&] {
      for (; reported < cont.branch().special.size(); ++reported)
        if (observer.on_special) observer.on_special(cont.branch(), cont.branch().special[reported]);
    };
    // A switched branch that runs into a branch point already handled stops there: beyond it
    // every branch is already queued or computed.
    // A model that throws mid-branch (a NaN guard, a failed solve) ends this branch, not the
    // run: what was computed stays.
    auto advance = [&] {
      try {
        return cont.advance();
      } catch (const std::exception& e) {
        cont.stop(fmt::format("error: {}", e.what()), false);
        return false;
      }
    };
    while (advance()) {
      report_specials();
      if (observer.on_point) observer.on_point(cont.branch());
      if (observer.interrupted && observer.interrupted()) {
        cont.stop("interrupted", false);
        break;
      }
      const Branch& br = cont.branch();
      if (bs.from != "start" && !br.special.empty() && br.special.back().type == PointType::BP) {
        const SpecialPoint& sp = br.special.back();
        Vec y(n + 1);
        y << sp.point.u, sp.point.p;
        bool known = false;
        for (const auto& k : known_bps)
          known = known || (k.y - y).norm() <= 1e-6 * std::max(1.0, y.norm());
        if (known) {
          cont.stop(fmt::format("reached a known branch point"), true);
          break;
        }
      }
    }
    report_specials();
    Branch br = std::move(cont).take_branch();
    // Queue the branches through each new BP of this branch.
    for (SpecialPoint& sp : br.special) {
      if (sp.type != PointType::BP) continue;
      Vec y(n + 1);
      y << sp.point.u, sp.point.p;
      bool known = false;
      for (const auto& k : known_bps)
        known = known || (k.y - y).norm() <= 1e-6 * std::max(1.0, y.norm());
      if (known) continue;
      known_bps.push_back({y, sp.label});
      const BranchSwitch sw = switch_direction(prob, y, sp.point.tangent);
      sp.critical_vectors = sw.null_space.cast<Complex>();
      if (!sw.ok) {
        sp.note = sw.reason;
        continue;
      }
      sp.switch_tangent = sw.new_tangent;
      if (!s.switch_at_bp) continue;
      for (double dir : {1.0, -1.0}) {
        BranchStart child;
        child.y = y;
        child.t = dir * sw.new_tangent;
        child.from = sp.label;
        child.start_label = sp.label;
        child.start_type = PointType::BP;
        // Skip a direction that runs along a branch already computed (or this one).
        const Vec probe = y + std::max(s.ds_min, std::abs(s.ds)) * child.t;
        bool followed = distance_to_branch(probe, br) < 0.1 * std::abs(s.ds);
        for (const Branch& old : run.branches)
          followed = followed || distance_to_branch(probe, old) < 0.1 * std::abs(s.ds);
        if (!followed) queue.push_back(std::move(child));
      }
    }
    run.complete = run.complete && br.complete;
    run.branches.push_back(std::move(br));
    if (observer.on_branch_done) observer.on_branch_done(run.branches.back());
  }
  return run;
}

}  // namespace cont
