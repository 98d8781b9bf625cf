// Pseudo-arclength continuation of one equilibrium branch, with stability and special points.
//
// The caller owns the loop (BifurcationKit's iterator): `while (run.advance()) {...}`; the branch
// so far stays valid if the caller stops early. Keller's pseudo-arclength method: predictor along
// the unit tangent, Newton corrector on the plane normal to it, adaptive step (grow after easy
// convergence, halve on failure down to ds_min, then stop cleanly).
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cont/eigen_tracking.hpp"
#include "cont/equilibrium_problem.hpp"
#include "cont/point.hpp"
#include "cont/spectrum.hpp"
#include "cont/locate.hpp"

namespace cont {

/// A corrected start: the point and the tangent to follow.
struct BranchStart {
  Vec y;      ///< (u, p_free)
  Vec t;      ///< unit tangent, oriented in the direction to follow
  std::string from = "start";
  /// The start is itself a labelled point (BP, restart label): recorded as the first row, and no
  /// event is sought on the first step, which begins at a singular point.
  std::string start_label;
  PointType start_type = PointType::EP;
};

/// Corrects `u_guess` at p = params[free] by Newton and orients the tangent towards +p, or
/// towards −p when s.ds < 0 (a run down from the top of the range).
/// Throws StartError when Newton fails or ∂f/∂u is singular there.
BranchStart start_from_guess(const EquilibriumProblem& prob, const Vec& u_guess,
                             const Settings& s);

class EquilibriumContinuer {
 public:
  /// Called for every special point once it is located (before it is stored): compute l1,
  /// switching directions, etc.
  using SpecialHook = std::function<void(SpecialPoint&)>;

  EquilibriumContinuer(const EquilibriumProblem& prob, const Settings& s, Labeler& labels,
                       BranchStart start, int branch_id, SpecialHook hook = {});

  /// One accepted step (with any special points located in it). False when the branch ended.
  bool advance();
  bool finished() const { return finished_; }
  const Branch& branch() const { return branch_; }
  Branch take_branch() && { return std::move(branch_); }
  double step_size() const { return ds_; }
  /// Ends the branch here (EP at the last point), e.g. on a user interrupt.
  void stop(const std::string& reason, bool complete);

 private:
  struct Tests {
    double lp = 0.0;   ///< dp/ds
    int bp_sign = 1;   ///< sign of det [f_y; tᵀ]
    int n_unstable = 0;
  };
  /// What the Hopf test found in a step.
  enum class HopfVerdict { none, located, split };
  Point make_point(const Vec& y, const Vec& t, int iterations, bool with_vectors,
                   Spectrum* spectrum_out = nullptr) const;
  Tests tests_at(const Vec& y, const Vec& t, const Spectrum& spec) const;
  /// Locates the special points between the last point and the candidate; false if the step
  /// must be retried with a smaller step (ambiguous crossing).
  bool handle_events(const StepPoint& p0, const Tests& t0, const Spectrum& spec0,
                     const StepPoint& p1, const Tests& t1, const Spectrum& spec1,
                     const EigenMatch& match, bool& leaves_bounds);
  /// True when a tracked real part is predicted to come near the axis and back inside the step:
  /// by the quadratic through the previous point, the current one and the candidate, or, for an
  /// eigenvalue within its own motion of the axis, by the Hermite cubic from its derivatives.
  bool hides_double_crossing(const StepPoint& p0, const StepPoint& p1, const Spectrum& spec1,
                             const EigenMatch& match) const;
  /// A located zero of a test function that does not vanish there (a jump, a pole) is no point.
  bool satisfies_condition(double tau, double tau0, double tau1, double floor) const;
  /// Locates the zero of a crossing pair's mean real part in the step; nullopt when there is no
  /// zero there or the pair is not a Hopf pair at it (a neutral saddle).
  struct HopfFound {
    LocateResult where;
    Complex lambda;
  };
  std::optional<HopfFound> locate_hopf(const StepPoint& p0, const StepPoint& p1,
                                       const PairCrossing& c, double threshold);
  void add_special(PointType type, const StepPoint& at, const Interval& bracket, bool converged,
                   const std::string& note, std::optional<Complex> hopf_lambda = std::nullopt);
  void add_end(const std::string& note);
  /// After an accepted step of length `ds_used`: why the branch has stalled (it then ends,
  /// incomplete), or "". See Settings::stall_window and Settings::min_step_patience.
  std::string stall_reason(double ds_used);

  const EquilibriumProblem& prob_;
  Settings s_;
  Labeler& labels_;
  SpecialHook hook_;
  Branch branch_;
  Vec y_, t_;
  Tests tests_;
  Spectrum spec_;
  /// The previous point's eigenvalues, ordered like spec_.values (matched along the last step),
  /// and that step's arclength: the third point of the interior-extremum guard.
  CVec prev_values_;
  double prev_step_ = 0.0;
  int guard_halvings_ = 0;   ///< halvings by the guard in the current step
  double ds_;
  double arclength_ = 0.0;
  bool skip_events_ = false;
  bool finished_ = false;
  /// Every accepted point's parameter, |u|₂ and arclength, for the stall test.
  struct Progress {
    double p, u_norm, s;
  };
  std::vector<Progress> progress_;
  int steps_at_min_ = 0;  ///< consecutive accepted steps within 2·ds_min
};

}  // namespace cont
