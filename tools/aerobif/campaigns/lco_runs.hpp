// LCO branches of a diagram: a periodic branch continued from every Hopf point found on the
// equilibrium branches ([continuation.periodic]), or from a saved orbit (a restart).
#pragma once
#include <functional>
#include <vector>

#include <cont/equilibrium_run.hpp>
#include <cont/po/periodic_continuer.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

struct LcoObserver {
  std::function<void(const cont::po::PeriodicBranch&)> on_point;
  std::function<void(const cont::po::PeriodicBranch&, const cont::po::PeriodicSpecialPoint&)> on_special;
  std::function<void(const cont::po::PeriodicBranch&)> on_branch_done;
  std::function<bool()> interrupted;
};

/// A Hopf point to start an LCO branch from.
struct HopfSeed {
  cont::Vec u;
  double p = 0.0, omega = 0.0;
  cont::CVec q;        ///< critical eigenvector, A q = iωq
  std::string label;
  /// Side of p_H (+1 / −1) where the Hopf normal form puts the small cycles: where the equilibrium
  /// is unstable if l1 < 0, stable if l1 > 0; 0 when l1 or the stability change is unknown.
  int cycle_side = 0;
  double p_uncertainty = 0.0;  ///< width of the Hopf point's final bracket in p
};

/// The steps of periodic branches in the (u, T, p) arclength norm, where the case does not give
/// them: fractions of L = (periodic parameter range width) + (the longest starting period), the
/// length a branch that crosses its range and changes its period by its own size has in that norm
/// (the range alone, as for equilibria, ignores T and u, which dominate that norm when the range
/// is narrow). The fractions are those of [continuation]: ds = 1 %, ds_max = 5 %, ds_min = 1e-9.
void resolve_periodic_steps(CaseSpec& spec, double start_period);
/// The longest period 2π/ω of the seeds (0 if none).
double longest_period(const std::vector<HopfSeed>& seeds);

/// Periodic settings from the case: NTST, NCOL, points, range, steps (resolve_periodic_steps first;
/// unresolved steps are resolved here from the start period).
cont::po::PeriodicSettings periodic_settings(const CaseSpec& spec, double start_period);
/// The Hopf points of equilibrium branches, in label order.
std::vector<HopfSeed> hopf_seeds(const std::vector<cont::Branch>& eq);

/// One periodic branch per seed, numbered from `first_id`.
std::vector<cont::po::PeriodicBranch> run_lco_branches(const ModelInstance& model, int free,
                                                       const CaseSpec& spec,
                                                       const std::vector<HopfSeed>& seeds,
                                                       cont::Labeler& labels, int first_id,
                                                       const LcoObserver& observer);

/// Periodic branches from a saved orbit, in both directions of its tangent (or the one
/// [continuation.periodic] direction names). `label` is the branches' `from` and, with
/// `label_first_row`, the first row's label and `type` its type.
std::vector<cont::po::PeriodicBranch> run_lco_from_orbit(const ModelInstance& model, int free,
                                                         const CaseSpec& spec,
                                                         const cont::po::Orbit& orbit,
                                                         const std::string& label,
                                                         cont::PointType type,
                                                         cont::Labeler& labels, int first_id,
                                                         const LcoObserver& observer,
                                                         bool label_first_row = true);

}  // namespace aerobif
