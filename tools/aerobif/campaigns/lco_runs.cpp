#include "aerobif/campaigns/lco_runs.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <fmt/format.h>

#include <cont/po/period_doubling.hpp>

namespace aerobif {

void resolve_periodic_steps(CaseSpec& spec, double start_period) {
  PeriodicSpec& per = spec.periodic;
  const auto range = per.range.value_or(std::make_pair(spec.continuation.lo, spec.continuation.hi));
  const double scale = (range.second - range.first) + std::abs(start_period);
  // A default yields to the limits the case gives (ds_min ≤ ds ≤ ds_max holds among given values).
  if (!per.ds_max) per.ds_max = std::max(0.05 * scale, per.ds.value_or(0.0));
  if (!per.ds_min) per.ds_min = std::min(1e-9 * scale, per.ds.value_or(*per.ds_max));
  per.ds_min = std::min(*per.ds_min, *per.ds_max);
  if (!per.ds) per.ds = std::clamp(0.01 * scale, *per.ds_min, *per.ds_max);
}

double longest_period(const std::vector<HopfSeed>& seeds) {
  double t = 0.0;
  for (const HopfSeed& s : seeds)
    if (s.omega > 0) t = std::max(t, 2.0 * M_PI / s.omega);
  return t;
}

cont::po::PeriodicSettings periodic_settings(const CaseSpec& spec, double start_period) {
  CaseSpec resolved = spec;
  resolve_periodic_steps(resolved, start_period);
  cont::po::PeriodicSettings ps;
  const cont::Settings& s = spec.continuation.settings;
  ps.ntst = spec.periodic.ntst;
  ps.ncol = spec.periodic.ncol;
  ps.max_points = spec.periodic.max_points;
  const auto range = spec.periodic.range.value_or(std::make_pair(spec.continuation.lo, spec.continuation.hi));
  ps.p_min = range.first;
  ps.p_max = range.second;
  ps.ds = *resolved.periodic.ds;
  ps.ds_min = *resolved.periodic.ds_min;
  ps.ds_max = *resolved.periodic.ds_max;
  ps.corrector.tolerance = std::max(s.tolerance, 1e-10);
  ps.at = s.at;
  return ps;
}

namespace {
/// +1 / −1: the side of the Hopf point on the branch where the equilibrium has more unstable
/// eigenvalues (the neighbouring rows of the HB row); 0 if they do not differ.
int unstable_side(const cont::Branch& br, std::size_t row) {
  if (row == 0 || row + 1 >= br.points.size()) return 0;
  const cont::Point& a = br.points[row - 1];
  const cont::Point& b = br.points[row + 1];
  const int dn = b.n_unstable - a.n_unstable;
  const double dp = b.p - a.p;
  if (dn == 0 || dp == 0) return 0;
  return (dn > 0) == (dp > 0) ? 1 : -1;
}
}  // namespace

std::vector<HopfSeed> hopf_seeds(const std::vector<cont::Branch>& eq) {
  std::vector<HopfSeed> out;
  for (const cont::Branch& br : eq)
    for (const cont::SpecialPoint& hb : br.special)
      if (hb.type == cont::PointType::HB && hb.critical_vectors.cols() > 0) {
        HopfSeed seed{hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), hb.label};
        // Normal form r' = r(α(p − p_H) + l1 r²): cycles where α(p − p_H)/l1 < 0, i.e. on the
        // unstable side of the equilibrium if l1 < 0, on its stable side if l1 > 0.
        const int unstable = unstable_side(br, hb.row);
        if (std::isfinite(hb.first_lyapunov) && hb.first_lyapunov != 0.0 && hb.criticality != "degenerate")
          seed.cycle_side = hb.first_lyapunov < 0 ? unstable : -unstable;
        seed.p_uncertainty = std::abs(hb.bracket.hi - hb.bracket.lo);
        out.push_back(std::move(seed));
      }
  return out;
}

namespace {
/// An orbit is resolved when its trivial multiplier (exactly 1) comes out within this of 1 and
/// its period changes by less than this (relative) when the mesh is refined: a tenth of the
/// multipliers' own trust limit (PeriodicSettings::multiplier_error_limit = 1e-3).
constexpr double kResolvedError = 1e-4;
/// The accuracy the suggested NTST aims at (the same figures), well inside the trust limit.
constexpr double kSuggestedError = 1e-6;

/// The orbit on the mesh with every interval halved, corrected at its own p (the pseudo-arclength
/// row with tangent (0, 0, 1) fixes p), with its multipliers; false if Newton fails there.
bool refined(const cont::po::PeriodicProblem& prob, const cont::po::PeriodicSettings& ps, const cont::po::Orbit& o,
             cont::po::Orbit& fine, cont::po::FloquetResult& fl) {
  const int N = o.intervals();
  cont::Vec mesh(2 * N + 1);
  for (int j = 0; j < N; ++j) {
    mesh[2 * j] = o.mesh[j];
    mesh[2 * j + 1] = 0.5 * (o.mesh[j] + o.mesh[j + 1]);
  }
  mesh[2 * N] = 1.0;
  fine = cont::po::remesh(o, prob.scheme(), mesh);
  cont::po::Orbit along_p = fine;
  along_p.U.setZero();
  along_p.T = 0.0;
  along_p.p = 1.0;
  const cont::po::Orbit guess = fine;
  if (!prob.correct(fine, guess, guess, along_p, ps.corrector).converged) return false;
  cont::po::Orbit tangent;
  return prob.tangent_and_floquet(fine, fine, along_p, tangent, fl) && fl.ok;
}

/// §5 of issue 15: a warning when the branch's orbits are not resolved by the mesh, from two
/// figures at its worst point (largest trivial-multiplier error): that error itself, and the
/// relative change of the period on the mesh refined twice (an error estimate of the period,
/// Richardson). The suggested NTST scales the refined mesh by (its error/1e-6)^(1/k), k the order
/// measured between the two meshes (the error's decrease per halving); else this mesh by the same
/// with the collocation's order 2·NCOL (superconvergence at the mesh points); rounded up to a
/// multiple of 10.
void check_resolution(const cont::po::PeriodicProblem& prob, const cont::po::PeriodicSettings& ps,
                      const std::string& pname, const std::string& unit, cont::po::PeriodicBranch& br) {
  const cont::po::PeriodicPoint* worst = nullptr;
  for (const auto& pt : br.points)
    if (pt.floquet.ok && pt.orbit.T > 0 && (pt.orbit.U.rowwise().maxCoeff() - pt.orbit.U.rowwise().minCoeff()).maxCoeff() > 0 &&
        (!worst || pt.floquet.trivial_error > worst->floquet.trivial_error))
      worst = &pt;
  if (!worst) return;
  const cont::po::Orbit& o = worst->orbit;
  const double e_mult = worst->floquet.trivial_error;
  // Only where the multiplier says so is the refinement paid for (one Newton and one Floquet
  // computation on 2·NTST intervals); its period change is then the second figure.
  if (e_mult <= kResolvedError) return;
  cont::po::Orbit fine;
  cont::po::FloquetResult fl;
  const bool ok = refined(prob, ps, o, fine, fl);
  const double e_period = ok ? std::abs(fine.T - o.T) / std::abs(fine.T) : std::nan("");
  const int N = o.intervals();
  double order = 2.0 * o.m;
  std::string how = fmt::format("order 2·NCOL = {} assumed", 2 * o.m);
  if (ok && fl.trivial_error > 0 && fl.trivial_error < e_mult) {
    const double k = std::log2(e_mult / fl.trivial_error);
    if (k >= 1.0) {
      order = std::min(k, 2.0 * o.m);
      how = fmt::format("order {:.2g} measured from NTST = {} to {}", k, N, 2 * N);
    }
  }
  // From the finer mesh where the order was measured (nearer the asymptotic regime), else from this one.
  const bool measured = how.rfind("order 2", 0) != 0;
  const double base_n = measured ? 2.0 * N : N;
  const double e = measured ? fl.trivial_error : std::max(e_mult, std::isfinite(e_period) ? e_period : 0.0);
  const double factor = std::max(1.0, std::pow(e / kSuggestedError, 1.0 / order));
  const int suggested = std::min(100000, std::max(N + 1, static_cast<int>(10 * std::ceil(base_n * factor / 10.0))));
  br.warnings.push_back(fmt::format(
      "the orbits are not resolved by the mesh (NTST = {}, NCOL = {}): at {} = {:.10g}{} the trivial multiplier is off "
      "1 by {:.3g}{} (above {:g}), so stability, PD, NS and BP are unreliable; set continuation.periodic.ntst = {} "
      "({})",
      N, o.m, pname, o.p, unit == "-" ? "" : " " + unit, e_mult,
      std::isfinite(e_period) ? fmt::format(" and the period changes by {:.2g} (relative) on the mesh halved", e_period)
                              : std::string(" (the mesh halved did not converge)"),
      kResolvedError, suggested, how));
}

/// Follows one periodic branch to its end, reporting as it goes; errors end the branch.
cont::po::PeriodicBranch follow(cont::po::PeriodicContinuer& run, const LcoObserver& observer) {
  std::size_t reported = 0;
  auto report = [&] {
    for (; reported < run.branch().special.size(); ++reported)
      if (observer.on_special) observer.on_special(run.branch(), run.branch().special[reported]);
  };
  auto advance = [&] {
    try {
      return run.advance();
    } catch (const std::exception& e) {
      run.stop(fmt::format("error: {}", e.what()), false);
      return false;
    }
  };
  while (advance()) {
    report();
    if (observer.on_point) observer.on_point(run.branch());
    if (observer.interrupted && observer.interrupted()) {
      run.stop("interrupted", false);
      break;
    }
  }
  report();
  return std::move(run).take_branch();
}
}  // namespace

std::vector<cont::po::PeriodicBranch> run_lco_branches(const ModelInstance& model, int free,
                                                       const CaseSpec& spec,
                                                       const std::vector<HopfSeed>& seeds,
                                                       cont::Labeler& labels, int first_id,
                                                       const LcoObserver& observer) {
  std::vector<cont::po::PeriodicBranch> out;
  const cont::po::PeriodicSettings ps = periodic_settings(spec, longest_period(seeds));
  cont::po::PeriodicProblem prob(model.system, model.params, free, ps.ncol);
  // Work: the Hopf seeds, then the period-doubled branch at every PD of their branches. PDs of the
  // doubled branches are reported, not followed (a cascade, as in Fig. 7b past 19 m/s, multiplies
  // the branches toward chaos): `--from RUN_DIR/PDk` continues from one of them.
  struct Work {
    std::optional<HopfSeed> hopf;
    cont::po::Orbit pd_orbit;
    std::string label;
    int depth = 0;
  };
  std::deque<Work> work;
  for (const HopfSeed& hb : seeds) work.push_back({hb, {}, hb.label, 0});
  int id = first_id;
  while (!work.empty()) {
    Work w = std::move(work.front());
    work.pop_front();
    cont::po::PeriodicStart start;
    try {
      start = w.hopf ? cont::po::start_from_hopf(prob, w.hopf->u, w.hopf->p, w.hopf->omega, w.hopf->q, ps, w.label)
                     : cont::po::start_from_period_doubling(prob, w.pd_orbit, w.label);
      if (w.hopf) {
        start.cycle_side = w.hopf->cycle_side;
        start.p_uncertainty = w.hopf->p_uncertainty;
      }
    } catch (const std::runtime_error&) {
      continue;  // no multiplier near −1 at this PD after all: nothing to switch onto
    }
    cont::po::PeriodicContinuer run(prob, ps, labels, std::move(start), id++);
    out.push_back(follow(run, observer));
    check_resolution(prob, ps, model.param_names[static_cast<std::size_t>(free)],
                     model.unit_of(model.param_names[static_cast<std::size_t>(free)]), out.back());
    if (observer.on_branch_done) observer.on_branch_done(out.back());
    if (observer.interrupted && observer.interrupted()) break;
    if (w.depth < 1)
      for (const auto& sp : out.back().special)
        if (sp.type == cont::PointType::PD) work.push_back({std::nullopt, sp.point.orbit, sp.label, w.depth + 1});
  }
  return out;
}

std::vector<cont::po::PeriodicBranch> run_lco_from_orbit(const ModelInstance& model, int free,
                                                         const CaseSpec& spec,
                                                         const cont::po::Orbit& orbit,
                                                         const std::string& label,
                                                         cont::PointType type,
                                                         cont::Labeler& labels, int first_id,
                                                         const LcoObserver& observer,
                                                         bool label_first_row) {
  std::vector<cont::po::PeriodicBranch> out;
  cont::po::PeriodicSettings ps = periodic_settings(spec, orbit.T);
  ps.ncol = orbit.m;
  cont::Vec params = model.params;
  params[free] = orbit.p;
  cont::po::PeriodicProblem prob(model.system, params, free, ps.ncol);
  // The tangent at the saved orbit, oriented towards increasing parameter.
  cont::po::Orbit guess = orbit;
  guess.U.setZero();
  guess.T = 0.0;
  guess.p = 1.0;
  cont::po::Orbit tangent;
  cont::po::FloquetResult fl;
  if (!prob.tangent_and_floquet(orbit, orbit, guess, tangent, fl))
    throw std::runtime_error("no tangent at the saved orbit " + label + " (singular collocation system)");
  int id = first_id;
  for (double dir : {1.0, -1.0}) {
    // Both ways, or only the one [continuation.periodic] names (direction or the sign of ds).
    if (spec.periodic.direction != 0 && dir != spec.periodic.direction) continue;
    cont::po::PeriodicStart st;
    st.orbit = orbit;
    st.tangent = tangent;
    st.tangent.U *= dir;
    st.tangent.T *= dir;
    st.tangent.p *= dir;
    st.reference = orbit;
    st.from = label;
    st.start_label = label_first_row ? label : "";
    st.start_type = label_first_row ? type : cont::PointType::EP;
    cont::po::PeriodicContinuer run(prob, ps, labels, st, id++);
    out.push_back(follow(run, observer));
    check_resolution(prob, ps, model.param_names[static_cast<std::size_t>(free)],
                     model.unit_of(model.param_names[static_cast<std::size_t>(free)]), out.back());
    if (observer.on_branch_done) observer.on_branch_done(out.back());
    if (observer.interrupted && observer.interrupted()) return out;
  }
  // From a PD label also the period-doubled branch (how a cascade is followed one level further).
  if (type == cont::PointType::PD) {
    try {
      cont::po::PeriodicContinuer run(prob, ps, labels, cont::po::start_from_period_doubling(prob, orbit, label), id++);
      out.push_back(follow(run, observer));
      check_resolution(prob, ps, model.param_names[static_cast<std::size_t>(free)],
                     model.unit_of(model.param_names[static_cast<std::size_t>(free)]), out.back());
      if (observer.on_branch_done) observer.on_branch_done(out.back());
    } catch (const std::runtime_error&) {
      // no multiplier near −1 at the saved orbit: nothing to switch onto
    }
  }
  return out;
}

}  // namespace aerobif
