// Spanwise partition for MPI: each rank owns a contiguous range of layers, so its nodes are one
// contiguous id range and it talks to at most two neighbours (the layers on either side).
#pragma once

#include <vector>

#include "cfd/mesh/topology.hpp"

namespace cfd::mesh {

/// first[r] .. first[r + 1] - 1 are the layers of rank r (first.size() = n_ranks + 1), chosen so
/// the node counts are as even as whole layers allow (greedy cut nearest to r / n_ranks of the
/// nodes). MeshError if there are fewer layers than ranks.
std::vector<int> partition_layers(const MeshTopology& topology, int n_ranks);

}  // namespace cfd::mesh
