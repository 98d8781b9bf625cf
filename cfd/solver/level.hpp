// One grid level as the flow solver sees it: the mesh (connectivity + moving coordinates + dual
// metrics) and the boundary condition of every boundary vertex. A multigrid coarse level is
// another Level over an agglomerated mesh; an MPI rank's level covers its own node range.
#pragma once

#include <cstdint>
#include <vector>

#include "cfd/mesh/edge_mesh.hpp"
#include "cfd/solver/halo.hpp"

namespace cfd::solver {

/// Boundary condition applied on a boundary vertex.
enum class BoundaryKind : std::uint8_t {
  slip_wall,  ///< inviscid wall: pressure flux only (u.n = 0 imposed weakly)
  far_field,  ///< characteristic far field (Riemann invariants, free stream outside)
  symmetry,   ///< symmetry plane: pressure flux, and the normal momentum removed after each update
};

/// Which boundary condition each mesh marker gets (the tests map walls to far field to check
/// free-stream preservation).
struct BoundaryMap {
  BoundaryKind wall = BoundaryKind::slip_wall;
  BoundaryKind far_field = BoundaryKind::far_field;
  BoundaryKind symmetry = BoundaryKind::symmetry;
  BoundaryKind of(mesh::Marker m) const {
    return m == mesh::Marker::wall ? wall : m == mesh::Marker::far_field ? far_field : symmetry;
  }
};

struct Level {
  /// The mesh must outlive the level; its coordinates may move (then call mesh.update_metrics()).
  Level(const mesh::EdgeMesh& mesh, BoundaryMap map = {});

  const mesh::EdgeMesh* mesh;
  std::vector<BoundaryKind> vertex_kind;  ///< per boundary vertex (mesh.boundary_vertices() order)
  std::vector<int> n_neighbours;          ///< edges per node (implicit residual smoothing)
  /// Node-to-edge adjacency (CSR): the edges of node i are adj_edge[adj_begin[i] .. adj_begin[i + 1]),
  /// with the other node in adj_node (the LU-SGS sweeps visit a node's neighbours in node order).
  std::vector<int> adj_begin, adj_edge, adj_node;
  int node_begin = 0, node_end = 0;       ///< the nodes this level owns and updates (an MPI rank's layers)
  /// The other ranks (nullptr: one rank, the whole mesh). With MPI the mesh is the rank's layers
  /// plus two halo layers on each side that hold copies of the neighbours' nodes, so every owned
  /// node's residual (gradients and limiter included) is computed exactly as on one rank.
  const Halo* halo = nullptr;

  /// Fills the halo nodes of w from their owners (no-op on one rank).
  void exchange(std::span<Conserved> w) const {
    if (halo) halo->exchange(w);
  }
  double sum(double x) const { return halo ? halo->sum(x) : x; }
  double min(double x) const { return halo ? halo->min(x) : x; }
  double max(double x) const { return halo ? halo->max(x) : x; }

  int n_nodes() const { return mesh->n_nodes(); }
};

}  // namespace cfd::solver
