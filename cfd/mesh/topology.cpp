#include "cfd/mesh/topology.hpp"

#include <algorithm>
#include <cstdlib>

namespace cfd::mesh {
namespace {

const std::vector<std::vector<int>> hex_faces{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                              {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
const std::vector<std::vector<int>> prism_faces{{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};

/// Every edge of a closed, consistently oriented surface appears once in each direction.
std::vector<CellEdge> edges_of(const std::vector<std::vector<int>>& faces) {
  std::vector<CellEdge> out;
  auto face_with = [&](int p, int q) {
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::size_t k = 0; k < faces[f].size(); ++k)
        if (faces[f][k] == p && faces[f][(k + 1) % faces[f].size()] == q) return static_cast<int>(f);
    return -1;
  };
  for (const auto& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int p = f[k], q = f[(k + 1) % f.size()];
      if (p < q) out.push_back({p, q, face_with(p, q), face_with(q, p)});
    }
  return out;
}

const std::vector<CellEdge> hex_edges = edges_of(hex_faces);
const std::vector<CellEdge> prism_edges = edges_of(prism_faces);

}  // namespace

std::span<const std::vector<int>> cell_faces(CellType t) {
  return t == CellType::hexahedron ? std::span<const std::vector<int>>(hex_faces) : std::span<const std::vector<int>>(prism_faces);
}
std::span<const CellEdge> cell_edges(CellType t) {
  return t == CellType::hexahedron ? std::span<const CellEdge>(hex_edges) : std::span<const CellEdge>(prism_edges);
}

int MeshTopology::find_edge(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (int e = edge_begin[a]; e < edge_begin[a + 1]; ++e)
    if (edges[e].n1 == b) return e;
  return -1;
}

void MeshTopology::build_edges_and_vertices() {
  edges.clear();
  for (int c = 0; c < n_cells(); ++c) {
    const auto nodes = cell_nodes(c);
    for (const CellEdge& e : cell_edges(cell_type(c))) {
      const int a = nodes[e.a], b = nodes[e.b];
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  edge_begin.assign(n_nodes + 1, 0);
  for (const Edge& e : edges) ++edge_begin[e.n0 + 1];
  for (int v = 0; v < n_nodes; ++v) edge_begin[v + 1] += edge_begin[v];
  cell_edge.assign(hexahedra.size() * 12 + prisms.size() * 9, -1);
  for (int c = 0; c < n_cells(); ++c) {
    const auto nodes = cell_nodes(c);
    std::size_t k = cell_edge_index(c);
    for (const CellEdge& e : cell_edges(cell_type(c))) cell_edge[k++] = find_edge(nodes[e.a], nodes[e.b]);
  }

  boundary_vertices.clear();
  for (const BoundaryFace& f : boundary_faces)
    for (int k = 0; k < f.vertex_count(); ++k) boundary_vertices.push_back({f.nodes[k], f.marker});
  auto less = [](const BoundaryVertex& x, const BoundaryVertex& y) { return x.node != y.node ? x.node < y.node : x.marker < y.marker; };
  auto same = [](const BoundaryVertex& x, const BoundaryVertex& y) { return x.node == y.node && x.marker == y.marker; };
  std::sort(boundary_vertices.begin(), boundary_vertices.end(), less);
  boundary_vertices.erase(std::unique(boundary_vertices.begin(), boundary_vertices.end(), same), boundary_vertices.end());
  face_vertex.assign(boundary_faces.size(), {-1, -1, -1, -1});
  for (std::size_t f = 0; f < boundary_faces.size(); ++f)
    for (int k = 0; k < boundary_faces[f].vertex_count(); ++k) {
      const BoundaryVertex key{boundary_faces[f].nodes[k], boundary_faces[f].marker};
      face_vertex[f][k] = static_cast<int>(std::lower_bound(boundary_vertices.begin(), boundary_vertices.end(), key, less) - boundary_vertices.begin());
    }
}

int MeshTopology::bandwidth() const {
  int bw = 0;
  for (const Edge& e : edges) bw = std::max(bw, e.n1 - e.n0);
  return bw;
}

}  // namespace cfd::mesh
