// XML VTK unstructured grids (.vtu, ASCII) for ParaView: the volume mesh (hexahedra and wedges,
// node id, layer, control volume) and its boundary faces (quads and triangles, marker).
#pragma once

#include <filesystem>

#include "cfd/mesh/edge_mesh.hpp"
#include "cfd/mesh/layer.hpp"

namespace cfd::mesh {

/// Volume cells; point data "node_id", "layer", "dual_volume"; cell data "slab".
void write_vtu(const std::filesystem::path& file, const EdgeMesh& mesh);
/// Boundary faces; cell data "marker" (0 wall, 1 far_field, 2 symmetry, as in Marker).
void write_boundary_vtu(const std::filesystem::path& file, const EdgeMesh& mesh);

/// The layer template in unit chord (z = 0 plane holds (x, z) as (x, y)): quads and triangles,
/// cell data "region" (0 O-grid, 1 triangles, 2 section inside), point data "kind" (NodeKind).
void write_layer_vtu(const std::filesystem::path& file, const Layer& layer);

}  // namespace cfd::mesh
