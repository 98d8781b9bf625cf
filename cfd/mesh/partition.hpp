// Spanwise partition for MPI: each rank owns a contiguous range of layers, so its nodes are one
// contiguous id range and it talks to at most two neighbours (the layers on either side).
#pragma once

#include <span>
#include <vector>

#include "cfd/mesh/topology.hpp"

namespace cfd::mesh {

/// first[r] .. first[r + 1] - 1 are the layers of rank r (first.size() = n_ranks + 1), chosen so
/// the node counts are as even as whole layers allow (greedy cut nearest to r / n_ranks of the
/// nodes). MeshError if there are fewer layers than ranks.
std::vector<int> partition_layers(const MeshTopology& topology, int n_ranks);
/// The same from the first node of every layer (layer_begin) alone.
std::vector<int> partition_layers(std::span<const int> layer_begin, int n_ranks);

/// The layers rank r holds: its own [first[r], first[r + 1]) plus `depth` halo layers on each side
/// (fewer at the root and the far end). Where the range would end on the tip layer it takes one
/// more: the section's inside nodes on the tip layer have cells only above it (below is the tip
/// cap), so ending there would leave them without a control volume. Every rank computes every
/// rank's range with this rule, so neighbours agree on what they send each other.
struct LayerRange {
  int first, last;  ///< [first, last)
};
/// n_layers, tip_layer (-1: none): of the whole mesh.
LayerRange held_layers(int n_layers, int tip_layer, const std::vector<int>& first, int rank, int depth);

}  // namespace cfd::mesh
