// Mesh quality as an edge-based scheme sees it: how far each dual face turns away from its edge
// (non-orthogonality spoils the flux's accuracy) and how fast control volumes change size.
#pragma once

#include "cfd/mesh/edge_mesh.hpp"

namespace cfd::mesh {

struct MeshQuality {
  double min_volume = 0, max_volume = 0;  ///< control volumes [m^3]
  double max_volume_ratio = 0;            ///< max over edges of the larger over the smaller end's volume
  double max_angle_deg = 0;               ///< max angle between an edge and its dual-face area vector [deg]
  double mean_angle_deg = 0;              ///< the same, averaged over the edges [deg]
  int worst_edge = -1;                    ///< edge of max_angle_deg
  int worst_ratio_edge = -1;              ///< edge of max_volume_ratio
};

MeshQuality mesh_quality(const EdgeMesh& mesh);

}  // namespace cfd::mesh
