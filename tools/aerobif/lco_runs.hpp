// LCO branches of a diagram: a periodic branch continued from every Hopf point found on the
// equilibrium branches ([continuation.periodic]).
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

/// One periodic branch per HB of `eq` (in label order), numbered from `first_id`.
std::vector<cont::po::PeriodicBranch> run_lco_branches(const ModelInstance& model, int free,
                                                       const CaseSpec& spec,
                                                       const std::vector<cont::Branch>& eq,
                                                       cont::Labeler& labels, int first_id,
                                                       const LcoObserver& observer);

}  // namespace aerobif
