// Time integration of an autonomous system u' = f(u, p) (a cont::System) with SUNDIALS CVODE.
//
//   cont::IntegrateOptions opt{.t_end = 50.0, .dt_output = 0.01};
//   cont::Trajectory traj;
//   const cont::IntegrateResult r = cont::integrate(*sys, u0, p, opt, traj.recorder());
//   if (r.status != cont::IntegrateStatus::complete) fmt::print("{} at t = {}\n", r.message, r.t_reached);
//
// Methods: BDF (variable order 1-5) with Newton iterations and the dense direct linear solver,
// its Jacobian from System::jacobian (exact when the model provides one, else the System's central
// differences), for stiff problems; or Adams-Moulton (order 1-12) with fixed-point (functional)
// iterations, no Jacobian at all, for non-stiff problems (CVODE user guide §2.1).
//
// Output: CVODE steps with its own adaptive step and is called in CV_NORMAL mode for every output
// time t_k = t0 + k·dt_output (the last one exactly t_end, which is also CVODE's stop time so f is
// never evaluated beyond it); the state at t_k is CVODE's interpolant of the current step, which
// has the accuracy of the step itself. The observer sees every sample, t0 included, as it is
// computed, so a caller can stream the samples to disk and stop the run at any sample.
//
// Failures never throw: a CVODE error, a non-finite state or right-hand side, or an exhausted step
// budget ends the run with a status, the time reached and CVODE's message; every sample before that
// has been delivered. Only inconsistent arguments (sizes, t_end ≤ t0, tolerances ≤ 0) throw
// std::invalid_argument.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cont/system.hpp"
#include "cont/types.hpp"

namespace cont {

/// Linear multistep family of CVODE [CV_BDF, CV_ADAMS].
enum class Method {
  bdf,    ///< backward differentiation formulae + Newton + dense LU: stiff problems
  adams,  ///< Adams-Moulton + fixed-point iteration: non-stiff problems, no Jacobian
};

std::string_view to_string(Method m);

struct IntegrateOptions {
  double t0 = 0.0;     ///< initial time (model time unit)
  double t_end = 1.0;  ///< final time; must exceed t0
  /// Spacing of the output samples; 0 = (t_end − t0)/2000.
  double dt_output = 0.0;
  /// Local error control: |e_i| ≤ rtol·|u_i| + atol for every component. The defaults keep
  /// about 8 significant digits per step, enough for periods and amplitudes to 1e-6 over hundreds
  /// of cycles (global error grows roughly linearly with the number of cycles), while atol = 1e-10
  /// only matters for components that pass through zero: it is far below any physically
  /// meaningful state in SI units (1e-10 m, 1e-10 rad) and above round-off of O(1) states.
  double rtol = 1e-8;
  double atol = 1e-10;
  Method method = Method::bdf;
  double max_step = 0.0;   ///< largest internal step; 0 = no limit
  double initial_step = 0.0;  ///< first internal step; 0 = CVODE's estimate
  /// Budget of internal steps over the whole run; exhausting it is IntegrateStatus::too_much_work.
  long max_steps = 1'000'000;
};

enum class IntegrateStatus {
  complete,       ///< reached t_end
  stopped,        ///< the observer asked to stop (e.g. an interrupt)
  too_much_work,  ///< the step budget max_steps was exhausted
  non_finite,     ///< the state or f(u, p) became NaN or infinite and CVODE could not step around it
  solver_failure, ///< any other CVODE failure (error-test or convergence failures, step too small)
};

std::string_view to_string(IntegrateStatus s);

/// Counters of the run (CVODE's CVodeGetNum*), for cost reports.
struct IntegrateStats {
  long steps = 0;              ///< internal steps
  long rhs_evals = 0;          ///< evaluations of f by CVODE
  long jacobian_evals = 0;     ///< evaluations of System::jacobian (BDF only)
  long error_test_failures = 0;
  long nonlinear_failures = 0; ///< convergence failures of the nonlinear solver
  double last_step = 0.0;      ///< size of the last internal step
};

struct IntegrateResult {
  IntegrateStatus status = IntegrateStatus::complete;
  /// Time the run got to: t_end when complete, the last sample when stopped, CVODE's internal
  /// time (the end of its last successful step) on a failure.
  double t_reached = 0.0;
  Vec u_final;               ///< state at t_reached (may be non-finite after a non_finite failure)
  double t_last_sample = 0.0;  ///< time of the last sample delivered to the observer
  int samples = 0;         ///< samples delivered (t0 included)
  /// "" when complete; else what went wrong (CVODE's own message for its errors).
  std::string message;
  IntegrateStats stats;
  /// How System::jacobian obtains ∂f/∂u (what BDF's Newton iterations use; Adams uses none).
  Derivative jacobian = Derivative::finite_difference;
  bool ok() const { return status == IntegrateStatus::complete; }
};

/// Receives every output sample (t, u(t)); returning false stops the run (status `stopped`).
using Observer = std::function<bool(double t, CVecRef u)>;

/// Integrates u' = f(u, params) from u(t0) = u0 to t_end; see the file comment.
IntegrateResult integrate(const System& sys, const Vec& u0, const Vec& params,
                          const IntegrateOptions& options, const Observer& observer = {});

/// Output times of a run: t0, t0 + dt, …, and t_end exactly (a last interval shorter than dt is
/// kept; one shorter than 1e-9·dt is merged into the previous one).
std::vector<double> output_times(const IntegrateOptions& options);

/// A sampled time history kept in memory (for tests and for the oscillation analysis).
struct Trajectory {
  std::vector<double> t;
  std::vector<Vec> u;
  /// An observer appending every sample here; never stops the run.
  Observer recorder();
  /// Component i of every sample.
  std::vector<double> component(int i) const;
};

}  // namespace cont
