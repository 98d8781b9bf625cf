// A two-parameter curve of fold or Hopf points and its codimension-2 points: what a sweep
// produces.
#pragma once
#include <string>
#include <vector>

#include "cont/codim2/curve_problem.hpp"

namespace cont {

struct CurvePoint {
  double pa = 0.0, pb = 0.0;  ///< the two free parameters
  Vec u;
  CurvePointData data;
  double arclength = 0.0;
  std::string label;          ///< codim-2 label when this row is a special point
};

struct CurveSpecialPoint {
  PointType type = PointType::EP;  ///< BT, CP, GH, ZH, HH, or EP (an end)
  std::string label;
  std::size_t row = 0;             ///< index in Curve::points
  CurvePoint point;
  Interval bracket;                ///< in arclength
  Located located = Located::converged;
  std::string note;
};

/// A test function that changed sign (or a count that changed) where its defining condition does
/// not hold: a pole or a jump of the test function, or two eigenvalues colliding off the axis.
/// Not a bifurcation; kept so that a reader sees why nothing was reported there.
struct CurveDiscontinuity {
  PointType tested = PointType::EP;  ///< the test that fired (GH, ZH, …)
  double pa = 0.0, pb = 0.0;
  double arclength = 0.0;
  std::string note;
};

struct Curve {
  int id = 0;
  PointType type = PointType::HB;  ///< HB or LP
  std::vector<std::string> from;   ///< labels of the one-parameter points that lie on it
  std::vector<CurvePoint> points;  ///< in arclength order
  std::vector<CurveSpecialPoint> special;
  std::vector<CurveDiscontinuity> discontinuities;  ///< sign changes that are not zeros
  bool complete = true;
  std::string stop_reason;
  bool closed = false;             ///< the curve returned to its start
};

}  // namespace cont
