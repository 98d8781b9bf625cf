// Wing planform: chord, twist, sweep and dihedral piecewise-linear between span stations, and the
// spanwise layer positions of the mesh (root to tip, then out to the far-span end plane).
#pragma once

#include <vector>

#include "cfd/mesh/types.hpp"

namespace cfd::mesh {

/// One span station; between stations every quantity is linear in y.
struct PlanformStation {
  double y = 0;             ///< span position from the root (symmetry plane) [m]
  double chord = 1;         ///< [m]
  double twist_deg = 0;     ///< nose-up rotation about the reference line [deg]
  double sweep_deg = 0;     ///< sweep of the reference line, positive aft [deg]
  double dihedral_deg = 0;  ///< dihedral of the reference line, positive up [deg]
};

/// Section placement at one span position: 2D unit-chord (x, z) -> 3D (x, y, z).
struct SectionFrame {
  double y = 0, chord = 1, twist = 0;  ///< [m], [m], [rad]
  Vec2 ref{0, 0};                      ///< the reference-line point (x, z) [m]
  double x_ref = 0.25;                 ///< chord fraction of the reference line
  /// The unit-chord point p placed in this frame, as (x, z) [m].
  Vec2 place(const Vec2& p) const;
};

class Planform {
 public:
  /// Stations with increasing y, the first at y = 0 (root); the last one is the tip. x_ref is the
  /// chord fraction of the reference line (twist axis, sweep and dihedral line), quarter chord by default.
  explicit Planform(std::vector<PlanformStation> stations, double x_ref = 0.25);
  /// Rectangular untwisted wing of the given chord and semi-span.
  static Planform rectangular(double chord, double semi_span) {
    return Planform({{.y = 0, .chord = chord}, {.y = semi_span, .chord = chord}});
  }

  double semi_span() const { return stations_.back().y; }
  double root_chord() const { return stations_.front().chord; }
  /// Frame at span position y; beyond the tip the tip frame is held (the section is continued
  /// past the tip at the tip's shape only to keep the layers topologically identical).
  SectionFrame frame(double y) const;

 private:
  std::vector<PlanformStation> stations_;
  double x_ref_;
  std::vector<double> x_offset_, z_offset_;  ///< reference line at the stations, integrated from the angles
  PlanformStation interpolate(double y) const;
};

/// Spanwise layer positions of a 3D wing mesh.
struct SpanLayers {
  std::vector<double> y;  ///< layer positions, y[0] = 0 (root), increasing [m]
  int tip_layer = 0;      ///< y[tip_layer] = semi-span; layers after it are past the tip
};

/// n_wing intervals on the wing with clustering toward the tip, y = b [(1 - a) t + a sin(pi t / 2)]
/// (a = tip_clustering in [0, 1]; the sine clusters because its slope vanishes at t = 1), then
/// n_beyond intervals past the tip growing geometrically from the last wing spacing to y_end.
SpanLayers span_layers(double semi_span, int n_wing, double tip_clustering, int n_beyond, double y_end);

}  // namespace cfd::mesh
