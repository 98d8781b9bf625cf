// Vocabulary of the mesh layer: points, boundary markers, errors.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace cfd::mesh {

using Vec2 = Eigen::Vector2d;  ///< a point of a layer: (x, z) in chords, x downstream, z up
using Vec3 = Eigen::Vector3d;  ///< a point of the volume mesh: (x, y, z) [m], y spanwise from the root

/// What a boundary face is: the solver picks the boundary condition from this.
enum class Marker : std::uint8_t {
  wall,       ///< the wing surface and its tip cap (slip wall for Euler)
  far_field,  ///< the cylinder around the wing and, in 3D, the far-span end plane
  symmetry,   ///< the root plane y = 0 and, in quasi-2D, both slab faces
};
inline const char* marker_name(Marker m) {
  switch (m) {
    case Marker::wall: return "wall";
    case Marker::far_field: return "far_field";
    case Marker::symmetry: return "symmetry";
  }
  return "?";
}

/// Every failure of the mesh layer: one line naming the file, setting or cell, and the cause.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cfd::mesh
