#include "cfd/mesh/partition.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cfd::mesh {

std::vector<int> partition_layers(const MeshTopology& t, int n_ranks) { return partition_layers(t.layer_begin, n_ranks); }

std::vector<int> partition_layers(std::span<const int> layer_begin, int n_ranks) {
  const int n_layers = static_cast<int>(layer_begin.size()) - 1;
  if (n_ranks < 1 || n_ranks > n_layers)
    throw MeshError(fmt::format("cfd mesh: partition: {} ranks for {} layers (each rank needs a layer)", n_ranks, n_layers));
  std::vector<int> first(n_ranks + 1, 0);
  first[n_ranks] = n_layers;
  const double total = layer_begin[n_layers];
  for (int r = 1; r < n_ranks; ++r) {
    const double target = total * r / n_ranks;
    // Smallest cut k with layer_begin[k] >= target, or the one before if that is nearer; at least
    // one layer for this rank and for each rank still to come.
    int k = first[r - 1] + 1;
    while (k < n_layers - (n_ranks - r) && layer_begin[k] < target) ++k;
    if (k - 1 > first[r - 1] && std::abs(layer_begin[k - 1] - target) <= std::abs(layer_begin[k] - target)) --k;
    first[r] = k;
  }
  return first;
}

LayerRange held_layers(int n_layers, int tip_layer, const std::vector<int>& first, int rank, int depth) {
  LayerRange r{std::max(0, first[rank] - depth), std::min(n_layers, first[rank + 1] + depth)};
  if (tip_layer >= 0 && r.last - 1 == tip_layer && r.last < n_layers) ++r.last;
  return r;
}

}  // namespace cfd::mesh
