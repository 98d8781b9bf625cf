// Building a mesh from a section and a planform: the layer template once (Gmsh runs once), then
// the stack of layers, the topology and the median dual.
//   auto built = cfd::mesh::build_wing_mesh(cfd::mesh::naca4("0012", 128),
//                                           cfd::mesh::Planform::rectangular(1.0, 3.0), {});
//   cfd::mesh::write_vtu("wing.vtu", built.mesh);
#pragma once

#include "cfd/mesh/edge_mesh.hpp"
#include "cfd/mesh/layer.hpp"
#include "cfd/mesh/planform.hpp"
#include "cfd/mesh/submesh.hpp"

namespace cfd::mesh {

struct WingMeshSettings {
  LayerSettings layer;            ///< far_field_radius in root chords; interior is switched on when needed
  int n_wing_layers = 12;         ///< spanwise cells on the wing
  double tip_clustering = 0.5;    ///< 0 uniform, 1 sine clustering toward the tip
  int n_beyond_layers = 6;        ///< spanwise cells from the tip to the end plane
  double end_distance = 0;        ///< tip to end plane [root chords] (0: the far-field radius)
  Marker end_marker = Marker::far_field;
};

/// Quasi-2D: a slab of n_layers - 1 cells between two symmetry planes, for aerofoil cases.
struct SlabSettings {
  LayerSettings layer;
  double chord = 1.0;       ///< [m]
  double thickness = 0.05;  ///< slab thickness [chords]
  int n_layers = 2;         ///< layers (nodes across the slab)
};

/// What a build measured.
struct MeshStats {
  int nodes = 0, edges = 0, hexahedra = 0, prisms = 0, boundary_faces = 0, layers = 0;
  int layer_nodes = 0;               ///< flow nodes per layer (inside nodes excluded)
  int layer_bandwidth_before = 0;    ///< layer graph bandwidth, natural numbering (O-grid, then Gmsh's)
  int layer_bandwidth_after = 0;     ///< after reverse Cuthill–McKee
  double layer_mean_span_before = 0, layer_mean_span_after = 0;  ///< mean |i - j| over the layer's edges
  int bandwidth = 0;                 ///< max |n1 - n0| over the 3D edges (spanwise edges: one layer apart)
  double seconds_layer = 0;          ///< O-grid + Gmsh + renumbering
  double seconds_stack = 0;          ///< 3D cells, faces, edges
  double seconds_dual = 0;           ///< median dual and checks
};

struct BuiltMesh {
  Layer layer;     ///< the template, kept for re-placing layers when the wing deforms (place_layers)
  std::vector<SectionFrame> frames;  ///< placement of each layer
  SectionFrame reference;            ///< placement of the far field (blend weight 0)
  EdgeMesh mesh;
  MeshStats stats;
};

BuiltMesh build_wing_mesh(const Section& section, const Planform& planform, const WingMeshSettings& settings);
BuiltMesh build_slab_mesh(const Section& section, const SlabSettings& settings);

/// What a mesh is stacked from, before stacking: the layer template (Gmsh has run for it), the
/// frame of every layer, the tip and the end plane's marker. An MPI rank builds only its layers
/// from it (build_layer_range), so no rank has to hold the whole mesh.
struct MeshLayout {
  Layer layer;
  std::vector<SectionFrame> frames;
  SectionFrame reference;
  int tip_layer = -1;
  Marker end_marker = Marker::far_field;
  double seconds_layer = 0;
};
MeshLayout wing_layout(const Section& section, const Planform& planform, const WingMeshSettings& settings);
MeshLayout slab_layout(const Section& section, const SlabSettings& settings);
BuiltMesh build_mesh(MeshLayout layout);
/// The first node of every layer of the whole mesh (its topology's layer_begin), without building it.
std::vector<int> layout_layer_begin(const MeshLayout& layout);
/// Layers [first_layer, last_layer) of the whole mesh of the layout, equal to extract_layers of
/// build_mesh(layout) (same numbering, cells, faces and coordinates) without building the whole.
LayerRangeMesh build_layer_range(const MeshLayout& layout, int first_layer, int last_layer);

}  // namespace cfd::mesh
