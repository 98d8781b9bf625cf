// LCO branches of a diagram: a periodic branch continued from every Hopf point found on the
// equilibrium branches ([continuation.periodic]), or from a saved orbit (a restart).
#pragma once
#include <functional>
#include <vector>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "aerobif/case_file.hpp"
#include "aerobif/model_registry.hpp"

namespace aerobif {

struct LcoObserver {
  std::function<void(const cont::po::PeriodicBranch&)> on_point;
  std::function<void(const cont::po::PeriodicBranch&, const cont::po::PeriodicSpecialPoint&)> on_special;
  std::function<void(const cont::po::PeriodicBranch&)> on_branch_done;
  std::function<bool()> interrupted;
};

/// Periodic settings from the case: NTST, NCOL, points, range; steps from [continuation].
cont::po::PeriodicSettings periodic_settings(const CaseSpec& spec);

/// A Hopf point to start an LCO branch from.
struct HopfSeed {
  cont::Vec u;
  double p = 0.0, omega = 0.0;
  cont::CVec q;        ///< critical eigenvector, A q = iωq
  std::string label;
};
/// The Hopf points of equilibrium branches, in label order.
std::vector<HopfSeed> hopf_seeds(const std::vector<cont::Branch>& eq);

/// One periodic branch per seed, numbered from `first_id`.
std::vector<cont::po::PeriodicBranch> run_lco_branches(const ModelInstance& model, int free,
                                                       const CaseSpec& spec,
                                                       const std::vector<HopfSeed>& seeds,
                                                       cont::Labeler& labels, int first_id,
                                                       const LcoObserver& observer);

/// Periodic branches from a saved orbit, in both directions of its tangent.
std::vector<cont::po::PeriodicBranch> run_lco_from_orbit(const ModelInstance& model, int free,
                                                         const CaseSpec& spec,
                                                         const cont::po::Orbit& orbit,
                                                         const std::string& label,
                                                         cont::PointType type,
                                                         cont::Labeler& labels, int first_id,
                                                         const LcoObserver& observer);

}  // namespace aerobif
