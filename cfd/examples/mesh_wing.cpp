// Builds the two reference meshes of the mesh layer, prints their counts and timings, and writes
// them for ParaView.
//   build/cfd/examples/cfd_mesh_example OUT_DIR            NACA 0012 slab + AR 6 rectangular wing
//   build/cfd/examples/cfd_mesh_example OUT_DIR fine       the same, 4x the nodes per layer
//   paraview OUT_DIR/wing.vtu OUT_DIR/wing_boundary.vtu   (colour the boundary by "marker")
#include <fmt/core.h>

#include <filesystem>
#include <string_view>

#include "cfd/mesh/quality.hpp"
#include "cfd/mesh/vtu.hpp"
#include "cfd/mesh/wing_mesh.hpp"

using namespace cfd::mesh;

namespace {
void report(const char* name, const BuiltMesh& b) {
  const MeshStats& s = b.stats;
  fmt::print("{}: {} nodes ({} flow nodes per layer, {} layers), {} edges, {} hexahedra, {} prisms, {} boundary faces\n"
             "  build {:.3f} s = layer {:.3f} s (O-grid, gmsh, RCM) + stack {:.3f} s + dual {:.3f} s\n"
             "  layer bandwidth {} -> {} (reverse Cuthill-McKee), mean edge span {:.1f} -> {:.1f}; 3D bandwidth {} (spanwise edges, one layer apart)\n",
             name, s.nodes, s.layer_nodes, s.layers, s.edges, s.hexahedra, s.prisms, s.boundary_faces,
             s.seconds_layer + s.seconds_stack + s.seconds_dual, s.seconds_layer, s.seconds_stack, s.seconds_dual,
             s.layer_bandwidth_before, s.layer_bandwidth_after, s.layer_mean_span_before, s.layer_mean_span_after, s.bandwidth);
  const MeshQuality q = mesh_quality(b.mesh);
  fmt::print("  control volumes {:.3g} .. {:.3g} m^3, neighbour ratio <= {:.3g}; edge / dual-face angle mean {:.2f} deg, max {:.1f} deg\n",
             q.min_volume, q.max_volume, q.max_volume_ratio, q.mean_angle_deg, q.max_angle_deg);
  const MeshTopology& t = b.mesh.topology();
  auto where = [&](int v) {
    const Vec3& p = b.mesh.coordinates()[v];
    return fmt::format("node {} (layer {}, kind {}, at {:.4g} {:.4g} {:.4g})", v, t.node_layer[v],
                       static_cast<int>(b.layer.kind[t.node_local[v]]), p.x(), p.y(), p.z());
  };
  fmt::print("  worst ratio between {} and {}\n  worst angle between {} and {}\n", where(t.edges[q.worst_ratio_edge].n0),
             where(t.edges[q.worst_ratio_edge].n1), where(t.edges[q.worst_edge].n0), where(t.edges[q.worst_edge].n1));
}
}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "cfd-mesh-example";
  const bool fine = argc > 2 && std::string_view(argv[2]) == "fine";
  const int r = fine ? 2 : 1;  // refinement factor around and normal to the section
  std::filesystem::create_directories(out);
  try {
    SlabSettings slab;
    slab.layer.o_grid = {.n_normal = 24 * r, .first_height = 2e-3 / r, .growth = fine ? 1.072 : 1.15};
    slab.layer.far_size = 2 * 3.14159 * 25 / (48 * r);
    const BuiltMesh s = build_slab_mesh(naca4("0012", 192 * r), slab);
    report("NACA 0012 quasi-2D slab", s);
    write_layer_vtu(out / "naca0012_layer.vtu", s.layer);
    write_vtu(out / "naca0012_slab.vtu", s.mesh);
    write_boundary_vtu(out / "naca0012_slab_boundary.vtu", s.mesh);

    WingMeshSettings wing;
    wing.layer.o_grid = {.n_normal = 16 * r, .first_height = 4e-3 / r, .growth = fine ? 1.095 : 1.2};
    wing.layer.far_field_radius = 20;
    wing.n_wing_layers = 12 * r;
    wing.n_beyond_layers = 6 * r;
    const BuiltMesh w = build_wing_mesh(naca4("0012", 96 * r), Planform::rectangular(1.0, 3.0), wing);
    report("AR 6 rectangular wing, NACA 0012", w);
    write_layer_vtu(out / "wing_layer.vtu", w.layer);
    write_vtu(out / "wing.vtu", w.mesh);
    write_boundary_vtu(out / "wing_boundary.vtu", w.mesh);
    fmt::print("written to {}\n", out.string());
  } catch (const MeshError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  }
}
