#include "cfd/mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cfd::mesh {

MeshQuality mesh_quality(const EdgeMesh& m) {
  MeshQuality q;
  q.min_volume = q.max_volume = m.volume(0);
  for (int v = 0; v < m.n_nodes(); ++v) {
    q.min_volume = std::min(q.min_volume, m.volume(v));
    q.max_volume = std::max(q.max_volume, m.volume(v));
  }
  const auto x = m.coordinates();
  double sum = 0;
  const auto edges = m.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const double v0 = m.volume(edges[e].n0), v1 = m.volume(edges[e].n1);
    const double ratio = std::max(v0, v1) / std::min(v0, v1);
    if (ratio > q.max_volume_ratio) {
      q.max_volume_ratio = ratio;
      q.worst_ratio_edge = static_cast<int>(e);
    }
    const Vec3 d = x[edges[e].n1] - x[edges[e].n0];
    const Vec3& s = m.edge_area(static_cast<int>(e));
    const double c = std::clamp(d.dot(s) / (d.norm() * s.norm()), -1.0, 1.0);
    const double angle = std::acos(c) * 180 / std::numbers::pi;
    sum += angle;
    if (angle > q.max_angle_deg) {
      q.max_angle_deg = angle;
      q.worst_edge = static_cast<int>(e);
    }
  }
  q.mean_angle_deg = edges.empty() ? 0 : sum / edges.size();
  return q;
}

}  // namespace cfd::mesh
