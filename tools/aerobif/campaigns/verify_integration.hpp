// The time integration of `aerobif verify`: one run from a start (CVODE BDF, the model's
// Jacobian), streamed to its history CSV, extended chunk by chunk until cont::settle says the
// motion has settled, escaped or the longest run is reached. See verify_integration.cpp for why
// the tolerances are what they are.
#pragma once
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <cont/integrate/integrate.hpp>
#include <cont/integrate/settle.hpp>
#include <cont/types.hpp>

#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_json.hpp"
#include "aerobif/rundir/progress.hpp"

namespace aerobif::verify {

constexpr int kSamplesPerPeriod = 200;   ///< output samples per reference period
/// Step budget of the integrator: this many steps per shortest oscillation period of the diagram.
constexpr long kStepsPerPeriod = 5000;

/// One start of the simulation.
struct RunSetup {
  std::string name;   ///< on_orbit | inside | outside | perturbed_equilibrium
  std::string file;   ///< history file name in the output directory
  cont::Vec u0;
  std::string start;  ///< how u0 was made, for the report
};

/// A finished (or stopped) run: the integrator's account, the samples of every name, what settled.
struct RunOutput {
  RunSetup setup;
  cont::IntegrateStatus status = cont::IntegrateStatus::complete;
  std::string message;
  double t_reached = 0.0;
  double t_max = 0.0;  ///< longest run allowed
  cont::Vec u_final;
  cont::IntegrateStats stats;
  int chunks = 0, samples = 0;
  bool escaped = false;
  double t_escape = kNaN;
  bool interrupted = false;
  double wall = 0.0;
  std::vector<double> t;
  std::vector<std::vector<double>> x;  ///< per name
  std::vector<cont::Settled> settled;  ///< per name
  cont::Settled overall;               ///< combined over the states
  bool failed() const { return status != cont::IntegrateStatus::complete && !escaped; }
};

/// How long to integrate and what counts as settled.
struct IntegrationPlan {
  double t_ref = 1.0;   ///< reference period
  int periods = 50, max_periods = 500;
  double rtol = 1e-10, atol = 1e-12;
  cont::SettleOptions settle;
  bool extend_when_decaying = true;  ///< false for equilibrium checks (decay is the answer)
  cont::Vec centre;     ///< escape test: |u − centre|∞ > bound ends the run as "grows"
  double bound = INFINITY;
  /// The shortest oscillation period of the diagram (2π/ω of its Hopf points, its LCO periods) or
  /// t_ref if shorter: the step budget is per such period, since a long-period orbit of a model
  /// with faster modes (the HGW's in-plane LCOs, 6–19 s, over its 1.5 s torsion) needs the steps
  /// of the fast motion.
  double t_fast = INFINITY;
  /// The period the run should settle to (the branch's), NaN when none is expected. A motion that
  /// repeats only over several such periods (a weakly damped mode at another frequency still
  /// beating with the LCO) has not settled on the branch's orbit: the run goes on.
  double expected_period = kNaN;
  /// The slowest nontrivial Floquet multiplier of the expected orbit and the state with the largest
  /// amplitude on it: a run approaching a weakly attracting LCO (|mu| near 1, as next to a Hopf
  /// point) changes its amplitude by only (1 - |mu|) x its remaining distance per period, so cycles
  /// repeating to cycle_tolerance do not yet mean it is there. Settled only when the remaining
  /// distance this implies, remaining_distance(), is below cycle_tolerance too.
  double slowest = kNaN;
  int main_state = -1;
};

/// Relative distance from the limit cycle implied by the amplitude change per period of the main
/// state and the slowest multiplier (monotone approach: change = (1 - |mu|) x distance); 0 when
/// not applicable (no multiplier, unstable orbit, not periodic).
double remaining_distance(const std::vector<cont::Settled>& settled, const IntegrationPlan& plan);

/// Quantities (states and monitors) whose settled period is a multiple (> 1.5 x) of `period`.
std::vector<int> slower_quantities(const std::vector<cont::Settled>& settled, double period);

/// Integrates from setup.u0, writing dir/setup.file (t, states, monitors) as it goes; `what` names
/// the point in the progress line. Stops at the next sample on Ctrl-C (RunOutput::interrupted).
RunOutput integrate_run(const RunSetup& setup, const Context& c, const IntegrationPlan& plan,
                        const std::filesystem::path& dir, Progress& progress, const std::string& what);

}  // namespace aerobif::verify
