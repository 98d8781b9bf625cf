// Stacking copies of a layer template along the span into hexahedra and prisms, with the
// boundary markers. The section's inside is part of the flow only past the tip; there its
// triangles at the tip layer become the wall of the tip cap.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "cfd/mesh/layer.hpp"
#include "cfd/mesh/planform.hpp"
#include "cfd/mesh/topology.hpp"

namespace cfd::mesh {

struct LayeredMesh {
  std::shared_ptr<const MeshTopology> topology;
  std::vector<Vec3> coordinates;
};

/// Layer k is the template placed by frames[k] at y = frames[k].y; nodes with layer blend w go to
/// w * frames[k].place(p) + (1 - w) * reference.place(p), so the far field is the same cylinder in
/// every layer. Layers before tip_layer hold the flow nodes only; tip_layer and after also the
/// section's inside (tip_layer = -1: no tip). The root layer is a symmetry plane, the last layer
/// gets end_marker. first_layer, last_layer: build only the layers [first_layer, last_layer) of
/// that stack (an MPI rank's part, at least 2 layers), numbered from 0 in the order of the whole
/// mesh, with the boundary faces the whole mesh has there (not the cuts): the same mesh as
/// extract_layers of the whole one, without building the whole one.
LayeredMesh stack_layers(const Layer& layer, std::span<const SectionFrame> frames, const SectionFrame& reference,
                         int tip_layer, Marker end_marker, int first_layer = 0, int last_layer = -1);

/// The first node of every layer of the whole stack (layer_begin, n_layers + 1 entries): layers
/// from tip_layer on also hold the section's inside when there are layers past the tip.
std::vector<int> layer_node_begin(const Layer& layer, int n_layers, int tip_layer);

/// Coordinates of every node for new layer frames (same count as the topology's layers): how a
/// rigidly moving or twisting wing re-places its layers without touching the connectivity.
std::vector<Vec3> place_layers(const Layer& layer, const MeshTopology& topology, std::span<const SectionFrame> frames,
                               const SectionFrame& reference);

}  // namespace cfd::mesh
