// Points, special points and branches of periodic orbits (limit cycles).
#pragma once
#include <string>
#include <vector>

#include "cont/point.hpp"
#include "cont/po/collocation.hpp"
#include "cont/po/floquet.hpp"
#include "cont/po/timings.hpp"

namespace cont::po {

struct PeriodicPoint {
  Orbit orbit;             ///< the orbit itself (mesh, nodes, period T, parameter p)
  FloquetResult floquet;   ///< all n multipliers, the trivial one marked
  int n_unstable = 0;      ///< non-trivial multipliers with |μ| > 1 + floquet tolerance
  bool stable = true;
  /// false where the multipliers are not accurate enough to tell (stable and n_unstable then mean
  /// nothing; written as null).
  bool stability_known = true;
  double arclength = 0.0;
  int newton_iterations = 0;
  std::string label;       ///< "LPC1", "HB2" (the start), … when this row is a special point
  PointType type = PointType::EP;
};

struct PeriodicSpecialPoint {
  PointType type = PointType::EP;  ///< LPC, PD, NS, BP, EP
  std::string label;
  int ordinal = 0;
  std::size_t row = 0;
  PeriodicPoint point;
  Interval bracket;                ///< in the parameter
  Located located = Located::converged;
  Complex multiplier;              ///< the critical multiplier (LPC, PD, NS, BP)
  std::string note;
};

struct PeriodicBranch {
  int id = 0;
  std::string kind = "periodic";
  std::string from;                ///< the HB (or PD, restart) label it started from
  int free_param = 0;
  std::vector<PeriodicPoint> points;
  std::vector<PeriodicSpecialPoint> special;
  bool complete = true;
  std::string stop_reason;
  /// What the user must know about the branch: inaccurate multipliers, an end at max_points,
  /// sign changes of a test function that were jumps rather than zeros, …
  std::vector<std::string> warnings;
  PeriodicTimings timings;         ///< where the time went (benchmarks, logs)
};

}  // namespace cont::po
