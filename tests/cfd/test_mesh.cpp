// Layered meshes and their median duals: a quasi-2D NACA 0012 slab (CI size) and a small AR 6
// rectangular wing with a tip cap. Meshes are built once per binary (Gmsh runs once per mesh).
// Run: build-cfd/tests/test_cfd -ts=cfd-mesh
#include <doctest/doctest.h>

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <tuple>

#include "cfd/mesh/layered_mesh.hpp"
#include "cfd/mesh/partition.hpp"
#include "cfd/mesh/quality.hpp"
#include "cfd/mesh/submesh.hpp"
#include "cfd/mesh/vtu.hpp"
#include "cfd/mesh/wing_mesh.hpp"

using namespace cfd::mesh;

namespace {

/// The CI quasi-2D mesh: NACA 0012, 192 x 24 O-grid, far field 25 chords.
const BuiltMesh& slab() {
  static const BuiltMesh m = [] {
    SlabSettings st;
    st.layer.o_grid = {.n_normal = 24, .first_height = 2e-3, .growth = 1.15};
    st.layer.far_field_radius = 25;
    return build_slab_mesh(naca4("0012", 192), st);
  }();
  return m;
}

/// A rectangular wing of aspect ratio 6 (chord 1 m, semi-span 3 m), 12 + 6 layers, coarse layer.
const BuiltMesh& wing() {
  static const BuiltMesh m = [] {
    WingMeshSettings st;
    st.layer.o_grid = {.n_normal = 16, .first_height = 4e-3, .growth = 1.2};
    st.layer.far_field_radius = 20;
    st.n_wing_layers = 12;
    st.n_beyond_layers = 6;
    return build_wing_mesh(naca4("0012", 96), Planform::rectangular(1.0, 3.0), st);
  }();
  return m;
}

double total_volume(const EdgeMesh& m) {
  double v = 0;
  for (int i = 0; i < m.n_nodes(); ++i) v += m.volume(i);
  return v;
}
double cells_volume(const EdgeMesh& m) {
  double v = 0;
  for (int c = 0; c < m.topology().n_cells(); ++c) v += cell_volume(m.topology(), m.coordinates(), c);
  return v;
}

/// Every node has a mirror image under z -> -z (to 1e-12 m).
bool mirror_symmetric(const EdgeMesh& m) {
  std::map<std::tuple<long, long, long>, int> where;
  auto key = [](const Vec3& p) { return std::make_tuple(std::lround(p.x() * 1e9), std::lround(p.y() * 1e9), std::lround(p.z() * 1e9)); };
  const auto x = m.coordinates();
  for (int v = 0; v < m.n_nodes(); ++v) where[key(x[v])] = v;
  for (int v = 0; v < m.n_nodes(); ++v) {
    const Vec3 q(x[v].x(), x[v].y(), -x[v].z());
    const auto it = where.find(key(q));
    if (it == where.end() || (x[it->second] - q).norm() > 1e-12) return false;
  }
  return true;
}

Vec3 boundary_sum(const EdgeMesh& m, Marker which, bool all = false) {
  Vec3 s = Vec3::Zero();
  for (std::size_t b = 0; b < m.boundary_vertices().size(); ++b)
    if (all || m.boundary_vertices()[b].marker == which) s += m.boundary_area(static_cast<int>(b));
  return s;
}

void check_dual(const EdgeMesh& m) {
  double vmin = 1e300;
  for (int v = 0; v < m.n_nodes(); ++v) vmin = std::min(vmin, m.volume(v));
  CHECK(vmin > 0);
  int worst_node = -1;
  const double closure = worst_closure(m.topology(), m.dual(), &worst_node);
  CAPTURE(worst_node);
  CHECK(closure < 1e-12);
  CHECK(total_volume(m) == doctest::Approx(cells_volume(m)).epsilon(1e-12));
  // The whole boundary is closed too.
  double scale = 0;
  for (std::size_t b = 0; b < m.boundary_vertices().size(); ++b) scale += m.boundary_area(static_cast<int>(b)).norm();
  CHECK(boundary_sum(m, Marker::wall, true).norm() < 1e-12 * scale);
  // Edges sorted by first node, each node's edges contiguous.
  const auto e = m.edges();
  bool sorted = true;
  for (std::size_t k = 1; k < e.size(); ++k) sorted &= e[k - 1] < e[k] && e[k].n0 < e[k].n1;
  CHECK(sorted);
  // Edges join nodes of one layer or of adjacent layers (what a rank owning a range of layers needs).
  const auto& layer = m.topology().node_layer;
  bool adjacent = true;
  for (const Edge& ed : e) adjacent &= layer[ed.n1] - layer[ed.n0] <= 1 && layer[ed.n1] >= layer[ed.n0];
  CHECK(adjacent);
  // Every dual face leans less than 90 deg from its edge: the directed area points from n0 to n1.
  const MeshQuality q = mesh_quality(m);
  CHECK(q.max_angle_deg < 85);
}

}  // namespace

TEST_SUITE("cfd-mesh") {

TEST_CASE("quasi-2D naca 0012 slab has a closed positive median dual") {
  const BuiltMesh& b = slab();
  const MeshStats& s = b.stats;
  MESSAGE(fmt::format("slab: {} nodes ({} per layer), {} edges, {} hexahedra, {} prisms, {} boundary faces; "
                      "layer {:.3f} s (O-grid + gmsh + RCM), stack {:.3f} s, dual {:.3f} s; layer bandwidth {} -> {} by RCM",
                      s.nodes, s.layer_nodes, s.edges, s.hexahedra, s.prisms, s.boundary_faces, s.seconds_layer,
                      s.seconds_stack, s.seconds_dual, s.layer_bandwidth_before, s.layer_bandwidth_after));
  CHECK(s.layers == 2);
  CHECK(s.hexahedra == 192 * 24);
  CHECK(s.nodes == 2 * s.layer_nodes);
  check_dual(b.mesh);
  // Slab: volume = thickness x (far-field polygon, about 48 sides from the far-field size 2 pi R / 48,
  // minus the section: 0.6809 t c² for the closed-trailing-edge NACA 0012, test_section.cpp).
  const double t = 0.05, polygon = 24 * 625 * std::sin(2 * std::numbers::pi / 48);
  CHECK(total_volume(b.mesh) == doctest::Approx(t * (polygon - 0.6809 * 0.12)).epsilon(1e-3));
  // Symmetry planes: both slab faces, with total area vectors equal and opposite.
  const Vec3 sym = boundary_sum(b.mesh, Marker::symmetry);
  CHECK(sym.norm() < 1e-9);
  Vec3 wall = boundary_sum(b.mesh, Marker::wall);
  CHECK(wall.norm() < 1e-12);  // closed section, straight extrusion
  // Boundary faces: both slab faces of every layer cell, one wall quad per section segment, and
  // one far-field quad per far-field segment.
  int n_wall = 0, n_far = 0, n_sym = 0;
  for (const BoundaryFace& f : b.mesh.topology().boundary_faces)
    (f.marker == Marker::wall ? n_wall : f.marker == Marker::far_field ? n_far : n_sym)++;
  CHECK(n_sym == 2 * (s.hexahedra + s.prisms));
  CHECK(n_wall == 192);
  CHECK(n_far >= 48);
}

TEST_CASE("symmetric section gives a mirror-symmetric mesh") {
  CHECK(mirror_symmetric(slab().mesh));
  CHECK(mirror_symmetric(wing().mesh));
}

TEST_CASE("rectangular wing of aspect ratio 6 has a closed dual and a real tip cap") {
  const BuiltMesh& b = wing();
  const MeshStats& s = b.stats;
  MESSAGE(fmt::format("wing AR 6: {} nodes ({} flow nodes per layer, {} layers), {} edges, {} hexahedra, {} prisms, "
                      "{} boundary faces; layer {:.3f} s, stack {:.3f} s, dual {:.3f} s; layer bandwidth {} -> {} by RCM, 3D {}",
                      s.nodes, s.layer_nodes, s.layers, s.edges, s.hexahedra, s.prisms, s.boundary_faces, s.seconds_layer,
                      s.seconds_stack, s.seconds_dual, s.layer_bandwidth_before, s.layer_bandwidth_after, s.bandwidth));
  const MeshTopology& t = b.mesh.topology();
  CHECK(s.layers == 19);
  CHECK(t.tip_layer == 12);
  CHECK(t.layer_y[12] == 3.0);
  CHECK(t.layer_y.back() == doctest::Approx(23.0));
  check_dual(b.mesh);
  // Wall = wing surface (parallel to y) + tip cap: its outward (into the wing) area is -y times the
  // section polygon's area; the root plane closes the wing on the symmetry side.
  double section_area = 0;
  for (int i = 0; i < b.layer.n_around; ++i) {
    const Vec2& p = b.layer.points[b.layer.surface[i]];
    const Vec2& q = b.layer.points[b.layer.surface[(i + 1) % b.layer.n_around]];
    section_area += 0.5 * (p.x() * q.y() - p.y() * q.x());
  }
  const Vec3 wall = boundary_sum(b.mesh, Marker::wall);
  CHECK(wall.y() == doctest::Approx(-section_area).epsilon(1e-10));
  CHECK(std::abs(wall.x()) < 1e-12);
  CHECK(std::abs(wall.z()) < 1e-12);
  // Layers hold contiguous node ranges; past the tip they also hold the section's inside.
  for (int k = 0; k < s.layers; ++k) {
    const int n = t.layer_begin[k + 1] - t.layer_begin[k];
    CHECK(n == (k < 12 ? b.layer.n_fluid : b.layer.size()));
  }
  // Every marker is present.
  CHECK(boundary_sum(b.mesh, Marker::far_field).norm() > 0);
  CHECK(boundary_sum(b.mesh, Marker::symmetry).y() < 0);
}

TEST_CASE("tapered swept twisted wing with dihedral meshes with a closed dual") {
  WingMeshSettings st;
  st.layer.o_grid = {.n_normal = 12, .first_height = 5e-3, .growth = 1.25};
  st.layer.far_field_radius = 20;
  st.n_wing_layers = 6;
  st.n_beyond_layers = 3;
  const Planform p({{.y = 0, .chord = 1.0, .twist_deg = 2, .sweep_deg = 20, .dihedral_deg = 3},
                    {.y = 1.5, .chord = 0.7, .twist_deg = 0, .sweep_deg = 25, .dihedral_deg = 5},
                    {.y = 3.0, .chord = 0.4, .twist_deg = -3, .sweep_deg = 30, .dihedral_deg = 5}});
  const BuiltMesh b = build_wing_mesh(naca4("2412", 64), p, st);
  check_dual(b.mesh);
  CHECK_FALSE(mirror_symmetric(b.mesh));
  // The far field is the same cylinder in every layer (radius 20 root chords about the root's
  // mid-chord line), whatever the taper, sweep, twist and dihedral.
  double worst = 0;
  const auto x = b.mesh.coordinates();
  for (int v = 0; v < b.mesh.n_nodes(); ++v)
    if (b.layer.kind[b.mesh.topology().node_local[v]] == NodeKind::far_field)
      worst = std::max(worst, std::abs(std::hypot(x[v].x() - 0.5, x[v].z()) - 20.0));
  CHECK(worst < 1e-5);
  // The tip section sits where the planform puts it: quarter chord swept back by the integral of tan(sweep).
  const SectionFrame f = p.frame(3.0);
  CHECK(f.chord == 0.4);
  CHECK(f.ref.x() > 0.25 + 3.0 * std::tan(20 * std::numbers::pi / 180));
}

TEST_CASE("metrics recomputed after a rigid motion are the rotated metrics") {
  const BuiltMesh& b = wing();
  EdgeMesh moved(b.mesh.shared_topology(), std::vector<Vec3>(b.mesh.coordinates().begin(), b.mesh.coordinates().end()));
  const Eigen::Matrix3d Q = (Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  const Vec3 shift(1.5, -2.0, 0.7);
  for (Vec3& p : moved.coordinates()) p = Q * p + shift;
  moved.update_metrics();
  double dv = 0, da = 0, db = 0, amax = 0;
  for (int v = 0; v < moved.n_nodes(); ++v) dv = std::max(dv, std::abs(moved.volume(v) - b.mesh.volume(v)) / b.mesh.volume(v));
  for (std::size_t e = 0; e < moved.edges().size(); ++e) {
    const Vec3& a0 = b.mesh.edge_area(static_cast<int>(e));
    amax = std::max(amax, a0.norm());
    da = std::max(da, (moved.edge_area(static_cast<int>(e)) - Q * a0).norm() / a0.norm());
  }
  for (std::size_t k = 0; k < moved.boundary_vertices().size(); ++k) {
    const Vec3& a0 = b.mesh.boundary_area(static_cast<int>(k));
    db = std::max(db, (moved.boundary_area(static_cast<int>(k)) - Q * a0).norm() / a0.norm());
  }
  MESSAGE(fmt::format("rigid motion: worst relative change of volume {:.2e}, edge area {:.2e}, boundary area {:.2e}", dv, da, db));
  CHECK(dv < 1e-9);  // coordinates up to 20 m, smallest cells ~1e-6 m^3: relative round-off of the translation
  CHECK(da < 1e-9);
  CHECK(db < 1e-9);
  CHECK(worst_closure(moved.topology(), moved.dual()) < 1e-12);
  CHECK(&moved.topology() == &b.mesh.topology());  // the connectivity is shared, not rebuilt
}

TEST_CASE("layers re-placed with new twist keep the connectivity and a valid dual") {
  const BuiltMesh& b = wing();
  auto frames = b.frames;
  for (auto& f : frames) f.twist = 5.0 * std::numbers::pi / 180 * std::min(f.y, 3.0) / 3.0;  // 0 at the root, 5 deg at the tip
  EdgeMesh twisted(b.mesh.shared_topology(), place_layers(b.layer, b.mesh.topology(), frames, b.reference));
  check_dual(twisted);
  // Each layer is rotated in its plane near the wing and blended to the fixed far field: the
  // layer areas, and so the volume, change only a little.
  CHECK(total_volume(twisted) == doctest::Approx(total_volume(b.mesh)).epsilon(1e-3));
  CHECK(&twisted.topology() == &b.mesh.topology());
}

TEST_CASE("reverse cuthill-mckee reduces the layer bandwidth") {
  for (const BuiltMesh* b : {&slab(), &wing()}) {
    CHECK(b->stats.layer_bandwidth_after < b->stats.layer_bandwidth_before);
    // Spanwise edges are one layer apart: the 3D bandwidth is the largest layer plus nothing more.
    int in_layer = 0;
    for (const Edge& e : b->mesh.edges())
      if (b->mesh.topology().node_layer[e.n0] == b->mesh.topology().node_layer[e.n1]) in_layer = std::max(in_layer, e.n1 - e.n0);
    MESSAGE(fmt::format("in-layer bandwidth {} (flow region {}), 3D {}", in_layer, b->stats.layer_bandwidth_after, b->stats.bandwidth));
    CHECK(in_layer < b->stats.layer_bandwidth_before / 4);  // past the tip the section's inside widens it a little
  }
}

TEST_CASE("an inverted cell is reported by cell and slab") {
  const BuiltMesh& b = slab();
  EdgeMesh m(b.mesh.shared_topology(), std::vector<Vec3>(b.mesh.coordinates().begin(), b.mesh.coordinates().end()));
  m.coordinates()[b.mesh.topology().layer_begin[1] + 7].y() = -0.5;  // a node of the top layer pushed below the bottom one
  try {
    m.update_metrics();
    FAIL("no error");
  } catch (const MeshError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("inverted cell") != std::string::npos);
    CHECK(msg.find("slab 0") != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
}

TEST_CASE("missing gmsh gives a one-line error") {
  SlabSettings st;
  st.layer.gmsh.command = "/nonexistent/bin/gmsh";
  try {
    build_slab_mesh(naca4("0012", 64), st);
    FAIL("no error");
  } catch (const MeshError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("gmsh command '/nonexistent/bin/gmsh' not found") != std::string::npos);
    CHECK(msg.find('\n') == std::string::npos);
  }
}

TEST_CASE("vtu files of the volume and the boundary are written") {
  const auto dir = std::filesystem::temp_directory_path() / "aerobif-test-vtu";
  std::filesystem::create_directories(dir);
  write_vtu(dir / "slab.vtu", slab().mesh);
  write_boundary_vtu(dir / "slab_boundary.vtu", slab().mesh);
  std::ifstream f(dir / "slab.vtu");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  CHECK(text.find(fmt::format("NumberOfCells=\"{}\"", slab().mesh.topology().n_cells())) != std::string::npos);
  CHECK(text.find("</VTKFile>") != std::string::npos);
  CHECK(std::filesystem::file_size(dir / "slab_boundary.vtu") > 1000);
  std::filesystem::remove_all(dir);
}

}  // TEST_SUITE

TEST_SUITE("cfd-mesh") {

TEST_CASE("gmsh work directory keeps the geo file and gmsh raises no warning") {
  const auto dir = std::filesystem::temp_directory_path() / "aerobif-test-gmsh-work";
  std::filesystem::remove_all(dir);
  SlabSettings st;
  st.layer.o_grid = {.n_normal = 8, .first_height = 1e-2, .growth = 1.2};
  st.layer.gmsh.work_dir = dir;
  const BuiltMesh b = build_slab_mesh(naca4("2412", 64), st);  // cambered: the full domain, not the mirrored half
  CHECK_FALSE(b.layer.symmetric);
  std::ifstream geo(dir / "mesh.geo"), log(dir / "gmsh.log");
  std::stringstream g, l;
  g << geo.rdbuf();
  l << log.rdbuf();
  CHECK(g.str().find("Mesh.MshFileVersion = 2.2;") != std::string::npos);
  CHECK(l.str().find("Warning") == std::string::npos);
  CHECK(l.str().find("Error") == std::string::npos);
  CHECK(std::filesystem::exists(dir / "mesh.msh"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("goland wing geometry with its 4 percent parabolic arc meshes") {
  // 6 ft chord, 20 ft semi-span, in metres.
  WingMeshSettings st;
  st.layer.o_grid = {.n_normal = 12, .first_height = 4e-3, .growth = 1.25};
  st.layer.far_field_radius = 20;
  st.n_wing_layers = 8;
  st.n_beyond_layers = 4;
  const BuiltMesh b = build_wing_mesh(parabolic_arc(0.04, 80), Planform::rectangular(1.8288, 6.096), st);
  check_dual(b.mesh);
  CHECK(mirror_symmetric(b.mesh));
  CHECK(b.mesh.topology().layer_y[b.mesh.topology().tip_layer] == 6.096);
}

}  // TEST_SUITE

TEST_SUITE("cfd-mesh") {

TEST_CASE("bad settings are one-line errors naming the setting") {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SlabSettings st;
  st.layer.far_field_radius = 0.5;  // inside the O-grid
  const std::string far = message([&] { build_slab_mesh(naca4("0012", 64), st); });
  CHECK(far.find("far field radius 0.5") != std::string::npos);
  CHECK(far.find('\n') == std::string::npos);
  CHECK(message([] { Planform({{.y = 0, .chord = 1}}); }).find("at least 2 stations") != std::string::npos);
  CHECK(message([] { Planform({{.y = 0, .chord = 1}, {.y = 1, .chord = -1}}); }).find("station 1 has chord -1") != std::string::npos);
  CHECK(message([] { Planform({{.y = 0.5, .chord = 1}, {.y = 1, .chord = 1}}); }).find("root must be at y = 0") != std::string::npos);
  CHECK(message([] { build_o_grid(naca4("0012", 64), {.n_normal = 10, .first_height = 1e-3, .growth = 0.9}); }).find("growth = 0.9") != std::string::npos);
  SlabSettings thin;
  thin.thickness = 0;
  CHECK(message([&] { build_slab_mesh(naca4("0012", 64), thin); }).find("thickness 0") != std::string::npos);
}

TEST_CASE("span layers cluster toward the tip and reach the end plane") {
  const SpanLayers s = span_layers(3.0, 12, 0.5, 6, 23.0);
  REQUIRE(s.y.size() == 19);
  CHECK(s.tip_layer == 12);
  CHECK(s.y[12] == 3.0);
  CHECK(s.y.back() == 23.0);
  CHECK(s.y[12] - s.y[11] < s.y[1] - s.y[0]);  // finer at the tip
  for (std::size_t k = 1; k < s.y.size(); ++k) CHECK(s.y[k] > s.y[k - 1]);
  // Past the tip the spacing grows geometrically from the last wing spacing.
  const double g = (s.y[14] - s.y[13]) / (s.y[13] - s.y[12]);
  CHECK(g > 1);
  CHECK((s.y[15] - s.y[14]) / (s.y[14] - s.y[13]) == doctest::Approx(g).epsilon(1e-9));
}

}  // TEST_SUITE

TEST_SUITE("cfd-mesh") {

TEST_CASE("layers split into contiguous rank ranges of nearly equal size") {
  const MeshTopology& t = wing().mesh.topology();
  for (int n = 1; n <= 4; ++n) {
    CAPTURE(n);
    const std::vector<int> first = partition_layers(t, n);
    REQUIRE(first.size() == std::size_t(n + 1));
    CHECK(first.front() == 0);
    CHECK(first.back() == 19);
    int largest = 0;
    for (int r = 0; r < n; ++r) {
      CHECK(first[r + 1] > first[r]);
      largest = std::max(largest, t.layer_begin[first[r + 1]] - t.layer_begin[first[r]]);
    }
    // Whole layers: no rank exceeds the even share by more than one (largest) layer.
    const int max_layer = t.layer_begin[19] - t.layer_begin[18];
    CHECK(largest <= t.n_nodes / n + max_layer);
  }
  CHECK_THROWS_AS(partition_layers(t, 20), MeshError);
}

TEST_CASE("a rank's layers built from the layout are the layers cut from the whole mesh") {
  // What lets an MPI rank build only its layers: every range [a, b) of a wing with layers past the
  // tip (so ranges that start, end or straddle the tip layer, the root and the far end) and of a
  // slab must come out exactly as extract_layers cuts it from the whole mesh: same numbering, cells,
  // boundary faces and markers, edges and coordinates (bit for bit: the dual metrics then are too).
  WingMeshSettings ws;
  ws.layer.o_grid = {.n_normal = 6, .first_height = 1e-2, .growth = 1.4};
  ws.layer.far_field_radius = 8;
  ws.n_wing_layers = 4;
  ws.n_beyond_layers = 3;
  SlabSettings ss;
  ss.layer.o_grid = {.n_normal = 6, .first_height = 1e-2, .growth = 1.4};
  ss.layer.far_field_radius = 8;
  ss.n_layers = 5;
  for (const bool slab : {false, true}) {
    const MeshLayout layout = slab ? slab_layout(naca4("0012", 48), ss)
                                   : wing_layout(naca4("0012", 48), Planform::rectangular(1.0, 2.0), ws);
    const BuiltMesh whole = build_mesh(layout);
    const MeshTopology& t = whole.mesh.topology();
    CHECK(layout_layer_begin(layout) == t.layer_begin);
    const int n = int(t.layer_begin.size()) - 1;
    for (int a = 0; a < n; ++a)
      for (int b = a + 2; b <= n; ++b) {
        // A range ending on the tip layer is never held (held_layers takes one more): the tip cap's
        // faces lie on it, but their cells above do not.
        if (t.tip_layer >= 0 && b - 1 == t.tip_layer && b < n) continue;
        CAPTURE(slab);
        CAPTURE(a);
        CAPTURE(b);
        const LayerRangeMesh cut = extract_layers(t, whole.mesh.coordinates(), a, b);
        const LayerRangeMesh built = build_layer_range(layout, a, b);
        const MeshTopology &c = *cut.topology, &d = *built.topology;
        CHECK(built.first_node == cut.first_node);
        CHECK(built.coordinates == cut.coordinates);
        CHECK(d.n_nodes == c.n_nodes);
        CHECK(d.layer_begin == c.layer_begin);
        CHECK(d.layer_y == c.layer_y);
        CHECK(d.tip_layer == c.tip_layer);
        CHECK(d.first_global_layer == c.first_global_layer);
        CHECK(d.node_layer == c.node_layer);
        CHECK(d.node_local == c.node_local);
        CHECK(d.hexahedra == c.hexahedra);
        CHECK(d.prisms == c.prisms);
        CHECK(d.cell_slab == c.cell_slab);
        CHECK(d.cell_2d == c.cell_2d);
        REQUIRE(d.boundary_faces.size() == c.boundary_faces.size());
        bool faces_equal = true;
        for (std::size_t f = 0; f < c.boundary_faces.size(); ++f)
          faces_equal &= d.boundary_faces[f].nodes == c.boundary_faces[f].nodes &&
                         d.boundary_faces[f].marker == c.boundary_faces[f].marker;
        CHECK(faces_equal);
        CHECK(d.edges.size() == c.edges.size());
        bool edges_equal = d.edges.size() == c.edges.size();
        for (std::size_t e = 0; edges_equal && e < c.edges.size(); ++e)
          edges_equal = d.edges[e].n0 == c.edges[e].n0 && d.edges[e].n1 == c.edges[e].n1;
        CHECK(edges_equal);
      }
  }
}

}  // TEST_SUITE

TEST_SUITE("cfd-mesh") {

TEST_CASE("median dual of a block of unit cubes is the shifted lattice") {
  // A 3 x 3 layer of unit squares stacked into 3 slabs: the dual of interior node is the unit cube
  // around it, each dual face a unit square along its edge; corners get 1/8, edges 1/4, faces 1/2.
  Layer L;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      L.points.emplace_back(i, j);
      L.kind.push_back(i == 0 || i == 3 || j == 0 || j == 3 ? NodeKind::far_field : NodeKind::triangles);
      L.blend.push_back(1.0);
    }
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) L.quads.push_back({4 * j + i, 4 * j + i + 1, 4 * j + i + 5, 4 * j + i + 4});
  L.n_fluid = 16;
  std::vector<SectionFrame> frames;
  for (int k = 0; k < 4; ++k) frames.push_back({.y = double(k), .chord = 1, .twist = 0, .ref = Vec2(0.25, 0), .x_ref = 0.25});
  LayeredMesh lm = stack_layers(L, frames, frames[0], -1, Marker::symmetry);
  const EdgeMesh m(lm.topology, lm.coordinates);
  const auto x = m.coordinates();
  for (int v = 0; v < m.n_nodes(); ++v) {
    int on_side = 0;
    for (int d = 0; d < 3; ++d) on_side += x[v][d] == 0 || x[v][d] == 3;
    CHECK(m.volume(v) == doctest::Approx(1.0 / (1 << on_side)).epsilon(1e-14));
  }
  for (std::size_t e = 0; e < m.edges().size(); ++e) {
    const Edge ed = m.edges()[e];
    const Vec3 d = x[ed.n1] - x[ed.n0];
    int on_side = 0;  // faces of the block the edge lies in
    for (int k = 0; k < 3; ++k)
      if (d[k] == 0) on_side += x[ed.n0][k] == 0 || x[ed.n0][k] == 3;
    CHECK((m.edge_area(static_cast<int>(e)) - d / (1 << on_side)).norm() < 1e-14);
  }
  CHECK(worst_closure(m.topology(), m.dual()) < 1e-15);
  CHECK(m.topology().boundary_faces.size() == 6u * 9u);
}

}  // TEST_SUITE

TEST_SUITE("cfd-mesh") {

TEST_CASE("a wing between two symmetry planes has no tip cap") {
  WingMeshSettings st;
  st.layer.o_grid = {.n_normal = 8, .first_height = 1e-2, .growth = 1.25};
  st.n_wing_layers = 3;
  st.tip_clustering = 0;
  st.n_beyond_layers = 0;
  st.end_marker = Marker::symmetry;
  const BuiltMesh b = build_wing_mesh(naca4("0012", 48), Planform::rectangular(1.0, 0.3), st);
  check_dual(b.mesh);
  CHECK(b.mesh.topology().tip_layer == -1);
  CHECK(b.mesh.n_nodes() == 4 * b.layer.n_fluid);
  CHECK(b.layer.interior_triangles.empty());
  CHECK(boundary_sum(b.mesh, Marker::wall).norm() < 1e-12);
  CHECK(boundary_sum(b.mesh, Marker::symmetry).norm() < 1e-9);  // the two planes cancel
}

}  // TEST_SUITE
