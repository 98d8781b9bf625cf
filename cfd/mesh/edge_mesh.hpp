// The mesh the solver sees: immutable connectivity shared by pointer, coordinates that may move,
// and the median-dual metrics recomputed from them (SU2's CGeometry, EDU2D's edge_type).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "cfd/mesh/median_dual.hpp"
#include "cfd/mesh/topology.hpp"

namespace cfd::mesh {

class EdgeMesh {
 public:
  /// Computes the metrics; MeshError if a cell is inverted or a control volume is not positive.
  EdgeMesh(std::shared_ptr<const MeshTopology> topology, std::vector<Vec3> coordinates);

  const MeshTopology& topology() const { return *topology_; }
  std::shared_ptr<const MeshTopology> shared_topology() const { return topology_; }
  int n_nodes() const { return topology_->n_nodes; }
  std::span<const Edge> edges() const { return topology_->edges; }
  std::span<const BoundaryVertex> boundary_vertices() const { return topology_->boundary_vertices; }

  std::span<const Vec3> coordinates() const { return x_; }
  /// Moves the nodes (the deforming mesh); the metrics are stale until update_metrics().
  std::span<Vec3> coordinates() { return x_; }
  /// Recomputes volumes and dual-face areas from the current coordinates, topology untouched.
  void update_metrics() { dual_ = median_dual(*topology_, x_); }

  const DualMetrics& dual() const { return dual_; }
  const Vec3& edge_area(int e) const { return dual_.edge_area[e]; }  ///< directed n0 -> n1 [m^2]
  double volume(int v) const { return dual_.volume[v]; }             ///< [m^3]
  const Vec3& boundary_area(int b) const { return dual_.boundary_area[b]; }  ///< outward [m^2]

 private:
  std::shared_ptr<const MeshTopology> topology_;
  std::vector<Vec3> x_;
  DualMetrics dual_;
};

}  // namespace cfd::mesh
