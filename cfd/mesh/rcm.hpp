// Reverse Cuthill–McKee renumbering: neighbours get close numbers, so the edge loops of the solver
// touch memory nearly in order (SU2 and EDU2D do the same).
#pragma once

#include <array>
#include <vector>

namespace cfd::mesh {

/// Adjacency of an undirected graph in compressed rows.
struct Graph {
  std::vector<int> offset;     ///< neighbours of v are adj[offset[v] .. offset[v + 1])
  std::vector<int> adj;
  int size() const { return static_cast<int>(offset.size()) - 1; }
  /// From a list of edges (duplicates and both directions allowed).
  static Graph from_edges(int n, const std::vector<std::array<int, 2>>& edges);
};

/// The permutation new_id[old_id] of reverse Cuthill–McKee, started in each connected component
/// from a pseudo-peripheral node (George–Liu), neighbours visited by increasing degree.
std::vector<int> reverse_cuthill_mckee(const Graph& g);

/// Cuthill–McKee visiting order from the given roots (all of them first, in the given order; a
/// whole ring as roots makes the levels follow the rings), neighbours by increasing degree. Nodes
/// the roots do not reach follow, each component from its lowest id.
std::vector<int> cuthill_mckee_order(const Graph& g, const std::vector<int>& roots);

/// max |new_id[a] - new_id[b]| over the edges (identity numbering if new_id is empty).
int bandwidth(const Graph& g, const std::vector<int>& new_id = {});

}  // namespace cfd::mesh
