#include "cfd/solver/level.hpp"

namespace cfd::solver {

Level::Level(const mesh::EdgeMesh& m, BoundaryMap map) : mesh(&m) {
  for (const mesh::BoundaryVertex& b : m.boundary_vertices()) vertex_kind.push_back(map.of(b.marker));
  n_neighbours.assign(m.n_nodes(), 0);
  for (const mesh::Edge& e : m.edges()) ++n_neighbours[e.n0], ++n_neighbours[e.n1];
  node_end = m.n_nodes();
  adj_begin.assign(m.n_nodes() + 1, 0);
  for (int i = 0; i < m.n_nodes(); ++i) adj_begin[i + 1] = adj_begin[i] + n_neighbours[i];
  adj_edge.resize(adj_begin.back());
  adj_node.resize(adj_begin.back());
  std::vector<int> fill(adj_begin.begin(), adj_begin.end() - 1);
  const auto edges = m.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const int a = edges[e].n0, b = edges[e].n1;
    adj_edge[fill[a]] = int(e), adj_node[fill[a]++] = b;
    adj_edge[fill[b]] = int(e), adj_node[fill[b]++] = a;
  }
}

}  // namespace cfd::solver
