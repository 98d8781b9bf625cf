#include "aerobif/lco_runs.hpp"

#include <fmt/format.h>

namespace aerobif {

cont::po::PeriodicSettings periodic_settings(const CaseSpec& spec) {
  cont::po::PeriodicSettings ps;
  const cont::Settings& s = spec.continuation.settings;
  ps.ntst = spec.periodic.ntst;
  ps.ncol = spec.periodic.ncol;
  ps.max_points = spec.periodic.max_points;
  const auto range = spec.periodic.range.value_or(std::make_pair(spec.continuation.lo, spec.continuation.hi));
  ps.p_min = range.first;
  ps.p_max = range.second;
  ps.ds = s.ds;
  ps.ds_min = s.ds_min;
  ps.ds_max = s.ds_max;
  ps.corrector.tolerance = std::max(s.tolerance, 1e-10);
  ps.at = s.at;
  return ps;
}

std::vector<cont::po::PeriodicBranch> run_lco_branches(const ModelInstance& model, int free,
                                                       const CaseSpec& spec,
                                                       const std::vector<cont::Branch>& eq,
                                                       cont::Labeler& labels, int first_id,
                                                       const LcoObserver& observer) {
  std::vector<cont::po::PeriodicBranch> out;
  const cont::po::PeriodicSettings ps = periodic_settings(spec);
  int id = first_id;
  for (const cont::Branch& br : eq)
    for (const cont::SpecialPoint& hb : br.special) {
      if (hb.type != cont::PointType::HB || hb.critical_vectors.cols() == 0) continue;
      cont::Vec params = model.params;
      params[free] = hb.point.p;
      cont::po::PeriodicProblem prob(model.system, params, free, ps.ncol);
      cont::po::PeriodicContinuer run(
          prob, ps, labels,
          cont::po::start_from_hopf(prob, hb.point.u, hb.point.p, hb.omega, hb.critical_vectors.col(0), ps, hb.label),
          id++);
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
      out.push_back(std::move(run).take_branch());
      if (observer.on_branch_done) observer.on_branch_done(out.back());
      if (observer.interrupted && observer.interrupted()) return out;
    }
  return out;
}

}  // namespace aerobif
