// Pressure forces and moments on the walls (slip walls: pressure only), by the nodal pressure
// times each wall vertex's share of the boundary area (the dual's trapezoidal rule).
#pragma once

#include <span>
#include <vector>

#include "cfd/solver/gas.hpp"
#include "cfd/solver/level.hpp"

namespace cfd::solver {

struct ForceReference {
  double area = 1.0;            ///< reference area S [m^2] (quasi-2D: chord x slab thickness)
  double chord = 1.0;           ///< reference chord c for CM [m]
  mesh::Vec3 moment_center{0.25, 0, 0};  ///< moment reference point [m] (quarter chord)
};

/// One layer's share: sectional coefficients on the local chord and the layer's strip width.
struct SpanStation {
  int layer = 0;
  double y = 0;      ///< span position [m]
  double width = 0;  ///< strip width [m]: half-way to the neighbouring layers
  double chord = 0;  ///< local chord (x extent of the layer's wall nodes) [m]
  double cl = 0, cd = 0, cm = 0;  ///< on q_inf chord width (cm also on chord: about moment_center's x)
};

struct Forces {
  double CL = 0, CD = 0, CM = 0;  ///< lift (normal to u_inf in x-z), drag (along u_inf), pitching moment (nose up +, about +y)
  mesh::Vec3 force{0, 0, 0};      ///< (p - p_inf) integrated, non-dimensional [rho_inf a_inf^2 m^2]
  std::vector<SpanStation> span;  ///< per layer that has owned wall nodes, root to tip (an MPI rank: its layers only)
};

/// Over the level's owned nodes, the totals summed over all ranks (collective with MPI).
Forces compute_forces(const Level& level, std::span<const Conserved> w, const FreeStream& inf, const ForceReference& ref);

/// Pressure coefficient (p - p_inf) / q_inf.
inline double pressure_coefficient(const Conserved& w, const FreeStream& inf) {
  return (pressure(w) - inf.p()) / inf.dynamic_pressure();
}

}  // namespace cfd::solver
