// Structured O-grid around a section: rings of n_around points marched out from the surface with a
// geometrically growing step, so the cells next to the wall are thin and normal to it.
#pragma once

#include <vector>

#include "cfd/mesh/section.hpp"

namespace cfd::mesh {

struct OGridSettings {
  int n_normal = 24;            ///< cells from the surface to the outer ring
  double first_height = 2e-3;   ///< wall-normal height of the first cell [chords]
  double growth = 1.15;         ///< ratio of consecutive cell heights [-]
  int smoothing = 40;           ///< normal-smoothing sweeps on the outermost ring (fewer further in)
};

/// Ring j (0 = surface, n_normal = outer ring) point i is points[j * n_around + i]; every ring runs
/// counter-clockwise like the section and outward is to its right, so the quad (i, j), (i, j + 1),
/// (i + 1, j + 1), (i + 1, j) is counter-clockwise (positive area) in (x, z).
struct OGrid {
  int n_around = 0, n_normal = 0;
  std::vector<Vec2> points;
  const Vec2& at(int i, int j) const { return points[j * n_around + ((i % n_around + n_around) % n_around)]; }
  /// Signed area of quad (i, j) [chords^2].
  double cell_area(int i, int j) const;
};

/// Algebraic normal extrusion: each ring moves along the local normals of the previous ring,
/// smoothed more and more outward (so the concave and convex corners, like a sharp trailing edge,
/// spread out instead of crossing) and blended toward the direction away from a chord "spine" so
/// the outer rings become round. Ring spacing is smoothed along the ring too. Keeps the mirror
/// symmetry of a symmetric section exactly. Throws MeshError naming (i, j) if a cell inverts.
OGrid build_o_grid(const Section& section, const OGridSettings& settings);

}  // namespace cfd::mesh
