#include "cfd/mesh/partition.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cfd::mesh {

std::vector<int> partition_layers(const MeshTopology& t, int n_ranks) {
  const int n_layers = static_cast<int>(t.layer_begin.size()) - 1;
  if (n_ranks < 1 || n_ranks > n_layers)
    throw MeshError(fmt::format("cfd mesh: partition: {} ranks for {} layers (each rank needs a layer)", n_ranks, n_layers));
  std::vector<int> first(n_ranks + 1, 0);
  first[n_ranks] = n_layers;
  const double total = t.n_nodes;
  for (int r = 1; r < n_ranks; ++r) {
    const double target = total * r / n_ranks;
    // Smallest cut k with layer_begin[k] >= target, or the one before if that is nearer; at least
    // one layer for this rank and for each rank still to come.
    int k = first[r - 1] + 1;
    while (k < n_layers - (n_ranks - r) && t.layer_begin[k] < target) ++k;
    if (k - 1 > first[r - 1] && std::abs(t.layer_begin[k - 1] - target) <= std::abs(t.layer_begin[k] - target)) --k;
    first[r] = k;
  }
  return first;
}

LayerRange held_layers(const MeshTopology& t, const std::vector<int>& first, int rank, int depth) {
  const int n_layers = static_cast<int>(t.layer_begin.size()) - 1;
  LayerRange r{std::max(0, first[rank] - depth), std::min(n_layers, first[rank + 1] + depth)};
  if (t.tip_layer >= 0 && r.last - 1 == t.tip_layer && r.last < n_layers) ++r.last;
  return r;
}

}  // namespace cfd::mesh
