#include "cfd/solver/level.hpp"

namespace cfd::solver {

Level::Level(const mesh::EdgeMesh& m, BoundaryMap map) : mesh(&m) {
  for (const mesh::BoundaryVertex& b : m.boundary_vertices()) vertex_kind.push_back(map.of(b.marker));
  layer_begin = m.topology().layer_begin;
  if (layer_begin.empty()) layer_begin = {0, m.n_nodes()};
  build_adjacency();
}

Level::Level(std::shared_ptr<const LevelGraph> g, std::vector<BoundaryKind> kinds, std::vector<int> layers)
    : graph(std::move(g)), vertex_kind(std::move(kinds)), layer_begin(std::move(layers)) {
  build_adjacency();
}

void Level::build_adjacency() {
  const int n = n_nodes();
  const auto edges = this->edges();
  n_neighbours.assign(n, 0);
  for (const mesh::Edge& e : edges) ++n_neighbours[e.n0], ++n_neighbours[e.n1];
  node_begin = 0;
  node_end = n;
  adj_begin.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) adj_begin[i + 1] = adj_begin[i] + n_neighbours[i];
  adj_edge.resize(adj_begin.back());
  adj_node.resize(adj_begin.back());
  std::vector<int> fill(adj_begin.begin(), adj_begin.end() - 1);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const int a = edges[e].n0, b = edges[e].n1;
    adj_edge[fill[a]] = int(e), adj_node[fill[a]++] = b;
    adj_edge[fill[b]] = int(e), adj_node[fill[b]++] = a;
  }
}

}  // namespace cfd::solver
