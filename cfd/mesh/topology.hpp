// The volume mesh's connectivity: hexahedra and prisms between consecutive layers, boundary faces
// with markers, edges, and the per-layer node ranges. Built once; never changes afterwards (the
// deforming mesh of the coupled runs moves the coordinates only).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cfd/mesh/types.hpp"

namespace cfd::mesh {

/// An edge of the mesh, n0 < n1; the dual face between the two control volumes is directed n0 -> n1.
struct Edge {
  int n0, n1;
  auto operator<=>(const Edge&) const = default;
};

/// A boundary face: a quad (nodes[3] >= 0) or a triangle (nodes[3] = -1), ordered so the right-hand
/// normal points out of the domain.
struct BoundaryFace {
  std::array<int, 4> nodes;
  Marker marker;
  int vertex_count() const { return nodes[3] < 0 ? 3 : 4; }
};

/// A boundary vertex: one per (node, marker) pair; it carries that node's share of the boundary faces.
struct BoundaryVertex {
  int node;
  Marker marker;
};

/// Local numbering of the two cell types (VTK's for the hexahedron: 0-3 the base, normal into the
/// cell; 4-7 above 0-3). Our prism base 0-1-2 also has its normal into the cell, which is the
/// reverse of VTK_WEDGE's (the VTU writer swaps).
enum class CellType : std::uint8_t { hexahedron, prism };

struct MeshTopology {
  int n_nodes = 0;
  std::vector<std::array<int, 8>> hexahedra;  ///< the O-grid's cells
  std::vector<std::array<int, 6>> prisms;     ///< the triangle region's cells (and the section inside past the tip)
  std::vector<int> cell_slab;                 ///< slab (between layers s and s + 1) of cell c (hexahedra first)
  std::vector<int> cell_2d;                   ///< the layer cell it was extruded from (quad index, or triangle index)
  std::vector<Edge> edges;                    ///< sorted by (n0, n1)
  std::vector<int> edge_begin;                ///< edges of first node v: [edge_begin[v], edge_begin[v + 1])
  std::vector<int> cell_edge;                 ///< global edge of each local edge (cell_edges order) of each cell, see cell_edge_index
  std::vector<BoundaryFace> boundary_faces;
  std::vector<BoundaryVertex> boundary_vertices;  ///< sorted by (node, marker)
  std::vector<std::array<int, 4>> face_vertex;    ///< boundary vertex of each node of boundary face f
  std::vector<int> layer_begin;  ///< nodes of layer k: [layer_begin[k], layer_begin[k + 1]) (contiguous per layer, for MPI)
  std::vector<double> layer_y;   ///< span position of layer k [m]
  int tip_layer = -1;            ///< layer at the tip (-1: no tip, a quasi-2D slab)
  int first_global_layer = 0;    ///< layer k here is layer first_global_layer + k of the whole mesh (an MPI rank's part)
  std::vector<int> node_layer;   ///< layer of node v
  std::vector<int> node_local;   ///< id of node v in the layer template

  int n_cells() const { return static_cast<int>(hexahedra.size() + prisms.size()); }
  CellType cell_type(int c) const { return c < int(hexahedra.size()) ? CellType::hexahedron : CellType::prism; }
  /// Nodes of cell c (hexahedra first, then prisms).
  std::span<const int> cell_nodes(int c) const {
    return c < int(hexahedra.size()) ? std::span<const int>(hexahedra[c]) : std::span<const int>(prisms[c - hexahedra.size()]);
  }
  /// Position in cell_edge of local edge 0 of cell c (12 per hexahedron, 9 per prism).
  std::size_t cell_edge_index(int c) const {
    const std::size_t nh = hexahedra.size();
    return c < int(nh) ? std::size_t(c) * 12 : nh * 12 + std::size_t(c - nh) * 9;
  }
  /// Index of edge {a, b} (either order); -1 if not an edge.
  int find_edge(int a, int b) const;
  /// Fills edges, edge_begin, cell_edge from the cells and boundary_vertices, face_vertex from the boundary faces.
  void build_edges_and_vertices();
  /// max |n1 - n0| over the edges.
  int bandwidth() const;
};

/// Faces of each cell type in local numbering, right-hand normal outward.
std::span<const std::vector<int>> cell_faces(CellType t);
/// Edges of each cell type: local (a, b) with the face holding a -> b and the face holding b -> a.
struct CellEdge {
  int a, b, face_ab, face_ba;
};
std::span<const CellEdge> cell_edges(CellType t);

}  // namespace cfd::mesh
