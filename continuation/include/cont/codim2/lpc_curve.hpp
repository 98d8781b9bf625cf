// Two-parameter continuation of folds of cycles (LPC curves), from an LPC of a periodic branch.
// With the Hopf curve, an LPC curve bounds the region where a stable and an unstable LCO
// coexist: the hysteresis region of subcritical flutter. The curve ends at the parameter
// bounds, where the cycle shrinks onto an equilibrium (a generalised Hopf point, where the
// LPC curve is born), where its period grows without bound, or at max_points.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <utility>

#include "cont/point.hpp"
#include "cont/po/collocation.hpp"
#include "cont/system.hpp"

namespace cont {

struct LpcCurvePoint {
  double pa = 0.0, pb = 0.0;
  double period = 0.0;
  Vec min, max;          ///< extreme values of each state over the cycle
  po::Orbit orbit;       ///< kept for labelled points only (empty U otherwise)
  double arclength = 0.0;
  std::string label;
};

struct LpcCurve {
  int id = 0;
  std::vector<std::string> from;
  std::vector<LpcCurvePoint> points;  ///< arclength order
  struct End {
    std::string label;
    std::size_t row = 0;
    std::string note;
  };
  std::vector<End> ends;  ///< the EP labels at both ends
  bool complete = true;
  std::string stop_reason;
};

struct LpcCurveSettings {
  double ds = 0.02;
  double ds_min = 1e-7;
  double ds_max = 0.2;
  int max_points = 200;
  double pa_min = -1e300, pa_max = 1e300, pb_min = -1e300, pb_max = 1e300;
  double tolerance = 1e-9;
  int max_newton_iterations = 10;
  double min_tangent_cosine = 0.8;
  /// The cycle counts as shrunk onto an equilibrium when its amplitude (max over states of
  /// max − min) falls below this times max(1, |u|∞).
  double min_amplitude = 1e-4;
  double period_limit_factor = 25.0;
  /// (pa, pb) of known generalised Hopf points. Approaching one, the cycle shrinks and the
  /// collocation system degenerates before its amplitude is small enough to be recognised: a step
  /// failure within gh_distance·max(1, |p|) of such a point (in each parameter) is the regular end
  /// there, not an early stop.
  std::vector<std::pair<double, double>> generalised_hopf_points;
  double gh_distance = 1e-3;
};

struct LpcCurveObserver {
  std::function<void(const LpcCurve&)> on_point;
  std::function<bool()> interrupted;
};

/// Follows the LPC curve through the fold of cycles `lpc` (an orbit at the LPC, p = p_a; the
/// second parameter at params[pb]) in both directions.
LpcCurve follow_lpc_curve(std::shared_ptr<const System> sys, const Vec& params, int pa, int pb,
                          const po::Orbit& lpc, const LpcCurveSettings& s, Labeler& labels,
                          const LpcCurveObserver& observer = {});

}  // namespace cont
