// Median-dual control volumes, cell by cell: the dual face of edge (a, b) inside a cell is the
// quadrilateral (edge mid-point, centroid of one face holding the edge, cell centroid, centroid of
// the other face); a node's volume is its share of each cell, cut by those quadrilaterals.
// Recomputed from new coordinates whenever the mesh moves; the topology is reused.
#pragma once

#include <span>
#include <vector>

#include "cfd/mesh/topology.hpp"

namespace cfd::mesh {

struct DualMetrics {
  std::vector<Vec3> edge_area;      ///< dual-face area vector of edge e, directed n0 -> n1 [m^2]
  std::vector<double> volume;       ///< control volume of node v [m^3]
  std::vector<Vec3> boundary_area;  ///< outward area of boundary vertex b (its share of the boundary faces) [m^2]
};

/// The metrics for coordinates x (size topology.n_nodes). Cell and face centroids are vertex means;
/// a face of a cell is triangulated as the fan (face centroid, vertex, next vertex), so the
/// volumes add up exactly to the cell volumes even where faces are not planar.
/// Throws MeshError naming the cell (slab, layer cell) if a cell has volume <= 0, and naming the
/// node if a control volume is <= 0.
DualMetrics median_dual(const MeshTopology& topology, std::span<const Vec3> x);

/// Volume of cell c, from the same face fans (for the checks and the tests).
double cell_volume(const MeshTopology& topology, std::span<const Vec3> x, int c);

/// Worst closure of the control volumes: max over nodes of |sum of its outward dual-face and
/// boundary area vectors| / (sum of their magnitudes); zero up to round-off for a valid dual.
double worst_closure(const MeshTopology& topology, const DualMetrics& m, int* worst_node = nullptr);

}  // namespace cfd::mesh
