// The part of a layered mesh that one MPI rank holds: a contiguous range of layers (its own plus
// the halo layers on either side), cut out with every cell between two of them and every boundary
// face on them. Nodes keep their global order (shifted by the first node), cells and boundary
// faces their relative order, so the dual metrics of the nodes whose cells are all inside are
// bit-identical to those of the whole mesh, and so is every sum the solver makes over them.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "cfd/mesh/edge_mesh.hpp"

namespace cfd::mesh {

struct LayerRangeMesh {
  std::shared_ptr<const MeshTopology> topology;  ///< layers [first_layer, last_layer) renumbered from 0
  std::vector<Vec3> coordinates;
  int first_layer = 0, last_layer = 0;  ///< global layer range held
  int first_node = 0;                   ///< global id of local node 0
};

/// Layers [first_layer, last_layer) of the mesh (MeshError if the range is empty or out of bounds).
LayerRangeMesh extract_layers(const MeshTopology& topology, std::span<const Vec3> coordinates, int first_layer,
                              int last_layer);

}  // namespace cfd::mesh
