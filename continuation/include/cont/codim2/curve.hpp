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

struct Curve {
  int id = 0;
  PointType type = PointType::HB;  ///< HB or LP
  std::vector<std::string> from;   ///< labels of the one-parameter points that lie on it
  std::vector<CurvePoint> points;  ///< in arclength order
  std::vector<CurveSpecialPoint> special;
  bool complete = true;
  std::string stop_reason;
  bool closed = false;             ///< the curve returned to its start
};

}  // namespace cont
