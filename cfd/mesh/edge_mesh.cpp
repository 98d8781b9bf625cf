#include "cfd/mesh/edge_mesh.hpp"

namespace cfd::mesh {

EdgeMesh::EdgeMesh(std::shared_ptr<const MeshTopology> topology, std::vector<Vec3> coordinates)
    : topology_(std::move(topology)), x_(std::move(coordinates)) {
  update_metrics();
}

}  // namespace cfd::mesh
