// An LCO branch started from a simulation: `aerobif diagram CASE --from SIM_RUN`, SIM_RUN a run
// directory of `aerobif simulate` whose motion settled onto a cycle. Its last period of samples
// (simulation.csv, period from the mean crossings in simulation.json) is resampled onto the
// case's collocation mesh (NTST intervals of NCOL points, [continuation.periodic]), corrected by
// Newton at the simulated parameter value, and continued both ways (or the way
// [continuation.periodic] direction names) with Floquet stability: so isolated LCO families,
// not born at a Hopf point in the range, are reached (AUTO: a start from a time-integrated
// orbit, IPS = 2 with a user-supplied solution; MatCont's init_LC_LC).
//
//   aerobif simulate bru.toml --set b=2.5 --out runs/bru-sim
//   aerobif diagram bru.toml --from runs/bru-sim
#pragma once
#include <string>
#include <vector>

#include <cont/po/periodic_continuer.hpp>

#include "aerobif/campaigns/lco_runs.hpp"
#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace aerobif {

/// The settled cycle of a simulation, as a corrected collocation orbit.
struct SimulatedCycle {
  std::string run_dir;          ///< SIM_RUN as given
  cont::po::Orbit orbit;        ///< corrected: NTST × NCOL of the case, at the simulated parameter
  double simulated_period = 0;  ///< the period simulation.json gives (mean-crossing times)
  double samples_per_period = 0;  ///< of simulation.csv over the period used
  int newton_iterations = 0;
  /// Said in the run's warnings: the corrected orbit differs from the simulated one more than
  /// the sampling explains, or is unstable (a simulation settles onto stable cycles only).
  std::vector<std::string> warnings;
};

/// Whether `path` is a run directory of `aerobif simulate` (holds simulation.json).
bool is_simulation_run(const std::string& path);

/// Reads SIM_RUN/simulation.json and simulation.csv, checks that they fit the case (same model,
/// states and parameters except the continuation parameter, whose simulated value must lie in
/// the periodic range), takes one period of the settled cycle and Newton-corrects it.
/// InputError naming the file and the reason when the simulation did not settle onto a cycle,
/// settled onto an equilibrium, belongs to another model or parameters, or the corrector fails.
SimulatedCycle cycle_from_simulation(const std::string& run_dir, const ModelInstance& model, int free,
                                     const CaseSpec& spec);

/// The LCO branches through the cycle: both ways from it (or the way [continuation.periodic]
/// direction names), numbered from `first_id`; `from` of each is the simulation's directory.
std::vector<cont::po::PeriodicBranch> run_lco_from_simulation(const ModelInstance& model, int free,
                                                              const CaseSpec& spec,
                                                              const SimulatedCycle& cycle,
                                                              cont::Labeler& labels, int first_id,
                                                              const LcoObserver& observer);

}  // namespace aerobif
