#include "cfd/mesh/rcm.hpp"

#include <algorithm>
#include <cstdlib>

namespace cfd::mesh {

Graph Graph::from_edges(int n, const std::vector<std::array<int, 2>>& edges) {
  std::vector<std::vector<int>> nb(n);
  for (const auto& e : edges) {
    if (e[0] == e[1]) continue;
    nb[e[0]].push_back(e[1]);
    nb[e[1]].push_back(e[0]);
  }
  Graph g;
  g.offset.assign(n + 1, 0);
  for (int v = 0; v < n; ++v) {
    std::sort(nb[v].begin(), nb[v].end());
    nb[v].erase(std::unique(nb[v].begin(), nb[v].end()), nb[v].end());
    g.offset[v + 1] = g.offset[v] + static_cast<int>(nb[v].size());
  }
  g.adj.reserve(g.offset[n]);
  for (auto& l : nb) g.adj.insert(g.adj.end(), l.begin(), l.end());
  return g;
}

namespace {

/// Breadth-first level structure from root over the not-yet-numbered nodes: the nodes in visiting
/// order and the depth; last = a minimum-degree node of the deepest level.
int bfs(const Graph& g, int root, const std::vector<char>& done, std::vector<int>& level,
        std::vector<int>& order, int& last) {
  auto degree = [&](int v) { return g.offset[v + 1] - g.offset[v]; };
  order.assign(1, root);
  level[root] = 0;
  for (std::size_t h = 0; h < order.size(); ++h) {
    const int v = order[h];
    for (int k = g.offset[v]; k < g.offset[v + 1]; ++k) {
      const int w = g.adj[k];
      if (!done[w] && level[w] < 0) {
        level[w] = level[v] + 1;
        order.push_back(w);
      }
    }
  }
  const int depth = level[order.back()];
  last = order.back();
  for (int v : order)
    if (level[v] == depth && degree(v) < degree(last)) last = v;
  for (int v : order) level[v] = -1;
  return depth;
}

}  // namespace

std::vector<int> reverse_cuthill_mckee(const Graph& g) {
  const int n = g.size();
  auto degree = [&](int v) { return g.offset[v + 1] - g.offset[v]; };
  std::vector<char> done(n, 0);
  std::vector<int> level(n, -1), order, cm;
  cm.reserve(n);
  for (int seed = 0; seed < n; ++seed) {
    if (done[seed]) continue;
    // Pseudo-peripheral root (George–Liu): move to the far end while the depth grows.
    int root = seed, last = seed;
    int depth = bfs(g, root, done, level, order, last);
    for (int it = 0; it < 16; ++it) {
      int next_last = last;
      const int d = bfs(g, last, done, level, order, next_last);
      if (d <= depth) break;
      root = last;
      depth = d;
      last = next_last;
    }
    // Cuthill–McKee from root: neighbours in increasing degree.
    const std::size_t start = cm.size();
    cm.push_back(root);
    done[root] = 1;
    std::vector<int> nb;
    for (std::size_t h = start; h < cm.size(); ++h) {
      const int v = cm[h];
      nb.clear();
      for (int k = g.offset[v]; k < g.offset[v + 1]; ++k)
        if (!done[g.adj[k]]) nb.push_back(g.adj[k]);
      std::sort(nb.begin(), nb.end(), [&](int a, int b) { return degree(a) != degree(b) ? degree(a) < degree(b) : a < b; });
      for (int w : nb) {
        done[w] = 1;
        cm.push_back(w);
      }
    }
  }
  std::vector<int> new_id(n);
  for (int k = 0; k < n; ++k) new_id[cm[n - 1 - k]] = k;
  return new_id;
}

std::vector<int> cuthill_mckee_order(const Graph& g, const std::vector<int>& roots) {
  const int n = g.size();
  auto degree = [&](int v) { return g.offset[v + 1] - g.offset[v]; };
  std::vector<char> done(n, 0);
  std::vector<int> order, nb;
  order.reserve(n);
  auto visit_from = [&](std::size_t start) {
    for (std::size_t h = start; h < order.size(); ++h) {
      const int v = order[h];
      nb.clear();
      for (int k = g.offset[v]; k < g.offset[v + 1]; ++k)
        if (!done[g.adj[k]]) nb.push_back(g.adj[k]);
      std::sort(nb.begin(), nb.end(), [&](int a, int b) { return degree(a) != degree(b) ? degree(a) < degree(b) : a < b; });
      for (int w : nb) {
        done[w] = 1;
        order.push_back(w);
      }
    }
  };
  for (int r : roots)
    if (!done[r]) {
      done[r] = 1;
      order.push_back(r);
    }
  visit_from(0);
  for (int seed = 0; seed < n; ++seed)
    if (!done[seed]) {
      done[seed] = 1;
      const std::size_t start = order.size();
      order.push_back(seed);
      visit_from(start);
    }
  return order;
}

int bandwidth(const Graph& g, const std::vector<int>& new_id) {
  int bw = 0;
  for (int v = 0; v < g.size(); ++v)
    for (int k = g.offset[v]; k < g.offset[v + 1]; ++k) {
      const int w = g.adj[k];
      bw = std::max(bw, new_id.empty() ? std::abs(v - w) : std::abs(new_id[v] - new_id[w]));
    }
  return bw;
}

}  // namespace cfd::mesh
