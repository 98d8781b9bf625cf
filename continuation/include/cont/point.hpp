// Points, special points and branches: what a continuation run produces.
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cont/types.hpp"

namespace cont {

/// Special point types, AUTO's short names (TY).
enum class PointType { EP, UZ, LP, HB, BP, LPC, PD, NS, BT, CP, GH, ZH, HH };
std::string_view to_string(PointType type);

/// How well a special point was located (BifurcationKit's `status`).
enum class Located { converged, guess };
std::string_view to_string(Located located);

/// Interval of a continuation parameter (or of arclength) that brackets a located point.
struct Interval {
  double lo = std::nan("");
  double hi = std::nan("");
};

/// A converged point of an equilibrium branch, with its stability.
struct Point {
  Vec u;                  ///< state
  double p = 0.0;         ///< free parameter
  double arclength = 0.0; ///< pseudo-arclength from the branch start (in the (u, p) norm)
  Vec tangent;            ///< unit tangent in (u, p), oriented along the run
  CVec eigenvalues;       ///< spectrum of ∂f/∂u, sorted by decreasing real part
  int n_unstable = 0;     ///< eigenvalues with Re λ > stability tolerance
  bool stable = true;     ///< n_unstable == 0
  int newton_iterations = 0;
  std::string label;      ///< "HB1" etc. when this row is a special point, else empty
  PointType type = PointType::EP;  ///< meaningful only when label is not empty
};

/// A located special point (AUTO: a labelled solution).
struct SpecialPoint {
  PointType type = PointType::EP;
  std::string label;           ///< run-wide, never renumbered: "HB1", "LP2", "EP3"
  int ordinal = 0;             ///< the 1 in "HB1"
  std::size_t row = 0;         ///< index of this point in Branch::points
  Point point;                 ///< the located point, full spectrum included
  Interval bracket;            ///< last bracket of the free parameter in the location
  Located located = Located::converged;
  double omega = std::nan("");           ///< HB: angular frequency of the critical pair
  double first_lyapunov = std::nan("");  ///< HB: l1 (Kuznetsov); < 0 supercritical
  std::string criticality;               ///< HB: "supercritical", "subcritical", "degenerate"
  CMat critical_vectors;  ///< HB: q (Aq = iωq, |q| = 1); LP: null vector of ∂f/∂u; BP: null space of [f_u f_p]
  Vec switch_tangent;     ///< BP: tangent of the emanating branch in (u, p)
  std::string note;       ///< free text: why the run ended here, location caveats, etc.
};

/// Wall-clock seconds spent in each part of a branch computation (for benchmarks and logs).
struct Timings {
  double corrector = 0.0;  ///< predictor–corrector Newton steps, tangents included
  double spectrum = 0.0;   ///< eigenvalues at every point
  double tests = 0.0;      ///< test functions (BP determinant sign)
  double locate = 0.0;     ///< location of special points (and l1, branch-switching data)
};

/// An equilibrium branch: its table of points, in arclength order, and its special points.
struct Branch {
  int id = 0;
  std::string kind = "equilibrium";
  std::string from = "start";      ///< "start" or the label the branch started from
  int free_param = 0;
  std::vector<Point> points;
  std::vector<SpecialPoint> special;
  bool complete = true;            ///< false: the run stopped early (see stop_reason)
  std::string stop_reason;
  /// What the run noticed and did not report as a point (a test function that jumped without
  /// vanishing, a crossing it could not resolve), one sentence each.
  std::vector<std::string> warnings;
  Timings timings;

  std::vector<const SpecialPoint*> special_points(PointType type) const;
};

/// Per-type label counters shared by every branch of a run ("HB1", "HB2", …).
class Labeler {
 public:
  std::pair<std::string, int> next(PointType type);
  /// Continue numbering after labels already used (restarts).
  void reserve(PointType type, int ordinal);

 private:
  std::map<PointType, int> count_;
};

}  // namespace cont
