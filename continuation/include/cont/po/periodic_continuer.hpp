// Pseudo-arclength continuation of a branch of periodic orbits, from a Hopf point or from a
// saved orbit, with Floquet stability, adaptive mesh and the special points of cycles:
// fold LPC (a multiplier at +1 with dp/ds = 0), period doubling PD (−1), torus NS (a complex pair
// on the unit circle), branch point BP (+1 without a fold).
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "cont/po/periodic_branch.hpp"
#include "cont/po/periodic_problem.hpp"

namespace cont::po {

struct PeriodicSettings {
  int ntst = 40;            ///< mesh intervals [NTST]
  int ncol = 4;             ///< Gauss points per interval [NCOL]
  double ds = 0.01;         ///< first step [DS] (in the (u, T, p) arclength norm)
  double ds_min = 1e-8;     ///< [DSMIN]
  double ds_max = 0.5;      ///< [DSMAX]
  int max_points = 200;     ///< [NMX]
  double p_min = -std::numeric_limits<double>::infinity();  ///< [RL0]
  double p_max = std::numeric_limits<double>::infinity();   ///< [RL1]
  CorrectorSettings corrector;   ///< Newton tolerance, iterations, linear-algebra route (condensed / sparse_lu)
  int adapt_every = 3;      ///< re-mesh every this many steps [IAD]; 0 = never
  /// A non-trivial multiplier is unstable when |μ| > 1 + floquet_tolerance.
  double floquet_tolerance = 1e-6;
  /// Special points: the bracket in arclength shrinks to locate_tolerance·max(1, |y|∞).
  double locate_tolerance = 1e-10;
  int max_locate_iterations = 50;
  /// Stop when the period exceeds this multiple of the starting period (homoclinic approach).
  double period_limit_factor = 25.0;
  /// The multipliers are not trusted where the trivial one (exactly 1) is off by more than this:
  /// the error is relative to the unit circle's radius, the scale of every test on the multipliers;
  /// there stability is unknown and PD / NS / BP are not detected (the fold test does not use them).
  double multiplier_error_limit = 1e-3;
  /// Homoclinic approach: the period has grown by at least this factor over the branch's shortest
  /// one (a cycle near a saddle loop spends most of its period near the saddle) …
  double homoclinic_period_factor = 2.0;
  /// … and p converges (geometrically, while T grows) to within this fraction of the parameter
  /// interval the branch covers: the rest of the branch is below what a plot of it resolves.
  double homoclinic_p_resolution = 1e-4;
  /// A located special point must have its test function within this fraction of the test
  /// function's size at the step's ends (a smooth zero located to locate_tolerance is far below
  /// it; a jump of the test function, e.g. a multiplier changing identity, is not).
  double located_residual_fraction = 1e-3;
  double min_tangent_cosine = 0.5;
  bool detect = true;       ///< LPC / PD / NS / BP detection [ISP]
  std::vector<double> at;   ///< user points (UZ) at these parameter values [UZR]
};

/// Where a periodic branch starts: an orbit (possibly constant, at a Hopf point), its tangent,
/// and the phase reference for the first step.
struct PeriodicStart {
  Orbit orbit;
  Orbit tangent;
  Orbit reference;
  std::string from;
  std::string start_label;  ///< label given to row 0 (the HB it starts from)
  PointType start_type = PointType::HB;
  /// From a Hopf point: the side of p (+1 / −1) where l1 puts the small cycles (0 = unknown). A
  /// first step whose orbit is not there has jumped over a fold of cycles and is shortened.
  int cycle_side = 0;
  double p_uncertainty = 0.0;  ///< how well the Hopf point's p is known (its bracket width)
};

/// The constant orbit at a Hopf point (u_H, p_H) with period 2π/ω and the tangent
/// Re(q e^{2πit}) (normalised) into the family of small cycles (AUTO's start from an HB label).
PeriodicStart start_from_hopf(const PeriodicProblem& prob, const Vec& u, double p, double omega,
                              const CVec& q, const PeriodicSettings& s, const std::string& label);

class PeriodicContinuer {
 public:
  PeriodicContinuer(const PeriodicProblem& prob, const PeriodicSettings& s, Labeler& labels,
                    PeriodicStart start, int branch_id);
  bool advance();
  void stop(const std::string& reason, bool complete);
  const PeriodicBranch& branch() const { return branch_; }
  PeriodicBranch take_branch() && { return std::move(branch_); }

 private:
  struct Candidate {
    Orbit orbit, tangent;
    FloquetResult floquet;
    int iterations = 0;
    double s = 0.0;
  };
  std::optional<Candidate> point_on_step(const Orbit& o0, const Orbit& t0, const Orbit& ref,
                                         double step) const;
  PeriodicPoint make_point(const Candidate& c) const;
  void handle_events(const Candidate& c0, const Candidate& c1, const Orbit& ref, bool& leaves);
  void add_special(PointType type, const Candidate& at, Interval bracket, bool converged,
                   Complex mu, const std::string& note);
  void add_end(const std::string& note);
  /// Whether a point's multipliers are accurate enough to judge stability and crossings.
  bool trusted(const FloquetResult& f) const;
  /// The first step from a Hopf point lies where l1 puts the small cycles (true if unknown).
  bool first_step_on_predicted_side(const Candidate& c) const;
  /// Multipliers predicted to cross the unit circle both ways over the next step (`ratio` = its
  /// length over the last one), which leaves their count unchanged: from the multipliers at the
  /// step's start and at the point before it.
  bool opposite_crossings(const FloquetResult& before, const FloquetResult& f0, double ratio) const;
  /// The period grows while p converges: returns the estimated limit of p, or nothing.
  std::optional<double> homoclinic_limit() const;
  /// The branch's end: its EP, its stop reason and its warnings.
  void finish(const std::string& reason, bool complete);
  void note_untrusted(const Candidate& c);

  const PeriodicProblem& prob_;
  PeriodicSettings s_;
  Labeler& labels_;
  PeriodicBranch branch_;
  Candidate cur_;
  Orbit reference_;
  double ds_;
  double arclength_ = 0.0;
  double period_limit_;
  int steps_ = 0;
  int first_step_tries_ = 0;
  double max_amplitude_ = 0.0;  ///< largest orbit amplitude seen on the branch
  bool shorter_step_ = false;    ///< set by handle_events: the step hides what changed; halve it
  std::vector<Vec> signatures_;  ///< signature() of every accepted point (row order)
  /// Row k of the old step k -> k + 1 that `sig` lies on, moving the same way; −1 if none.
  int earlier_segment_through(const Vec& sig) const;
  Mat half_shift_;               ///< u(t) − u(t + ½) of the current orbit (see half_shift)
  double max_half_shift_ = 0.0;  ///< its largest max-norm seen on the branch
  bool finished_ = false;
  FloquetResult previous_floquet_;  ///< multipliers of the accepted point before cur_
  double previous_step_ = 0.0;      ///< the step that led from it to cur_
  int cycle_side_ = 0;
  double hopf_p_ = 0.0, hopf_p_uncertainty_ = 0.0;
  bool first_step_warned_ = false;
  /// Points whose multipliers are not trusted: count, parameter span, largest trivial error.
  int untrusted_ = 0;
  double untrusted_lo_ = 0.0, untrusted_hi_ = 0.0, untrusted_error_ = 0.0;
  int skipped_crossings_ = 0;  ///< steps whose count change was not located (untrusted ends)
};

}  // namespace cont::po
