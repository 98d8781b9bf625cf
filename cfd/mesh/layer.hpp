// One spanwise layer in unit chord: the structured O-grid quads around the section, the Gmsh
// triangles out to the far-field circle and, when the wing has a tip, triangles filling the section.
// Every layer of a wing mesh is a copy of this one placed by the planform.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cfd/mesh/gmsh_mesher.hpp"
#include "cfd/mesh/o_grid.hpp"
#include "cfd/mesh/section.hpp"

namespace cfd::mesh {

struct LayerSettings {
  OGridSettings o_grid;
  double far_field_radius = 25.0;  ///< far-field circle radius [chords], centred at mid-chord
  double far_size = 0;             ///< triangle size at the far field [chords] (0: 2 pi R / 48)
  bool interior = false;           ///< also mesh the section's inside (a 3D wing needs it past the tip)
  GmshRun gmsh;
};

enum class NodeKind : std::uint8_t {
  surface,    ///< on the section curve (O-grid ring 0)
  o_grid,     ///< O-grid rings 1 .. n_normal
  triangles,  ///< inside the triangle region
  far_field,  ///< on the far-field circle
  interior,   ///< inside the section (used only past the tip)
};

/// The layer template. Nodes [0, n_fluid) are the flow region's; nodes [n_fluid, size) are inside
/// the section. Both parts are renumbered by reverse Cuthill–McKee, separately, so that dropping
/// the inside (wing layers) keeps the numbering of the rest.
struct Layer {
  std::vector<Vec2> points;  ///< unit chord (x, z)
  std::vector<double> blend; ///< weight of the planform placement: 1 on the O-grid and inside, falling to 0 on the far field
  std::vector<NodeKind> kind;
  std::vector<std::array<int, 4>> quads;      ///< O-grid, counter-clockwise in (x, z)
  std::vector<std::array<int, 2>> quad_ij;    ///< (i around, j out) of each quad, for messages
  std::vector<std::array<int, 3>> triangles;  ///< flow region outside the O-grid, counter-clockwise
  std::vector<std::array<int, 3>> interior_triangles;  ///< inside the section, counter-clockwise
  std::vector<int> surface;  ///< node of section point i (counter-clockwise from the trailing edge)
  int n_fluid = 0, n_around = 0, n_normal = 0;
  double far_field_radius = 0;
  bool symmetric = false;                  ///< mirror-symmetric under z -> -z (node by node)
  int bandwidth_before = 0, bandwidth_after = 0;  ///< of the flow-region graph, before and after RCM
  double mean_span_before = 0, mean_span_after = 0;  ///< mean |i - j| over its edges, before and after
  int size() const { return static_cast<int>(points.size()); }
};

/// O-grid, then Gmsh once (upper half and mirrored for a symmetric section), then RCM.
Layer build_layer(const Section& section, const LayerSettings& settings);

}  // namespace cfd::mesh
