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
/// gets end_marker.
LayeredMesh stack_layers(const Layer& layer, std::span<const SectionFrame> frames, const SectionFrame& reference,
                         int tip_layer, Marker end_marker);

/// Coordinates of every node for new layer frames (same count as the topology's layers): how a
/// rigidly moving or twisting wing re-places its layers without touching the connectivity.
std::vector<Vec3> place_layers(const Layer& layer, const MeshTopology& topology, std::span<const SectionFrame> frames,
                               const SectionFrame& reference);

}  // namespace cfd::mesh
