#include "cfd/mesh/median_dual.hpp"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <array>

namespace cfd::mesh {
namespace {

/// 6 x volume of tetrahedron (o, p, q, r), positive when p, q, r turn counter-clockwise seen from outside.
inline double tet6(const Vec3& o, const Vec3& p, const Vec3& q, const Vec3& r) { return (p - o).dot((q - o).cross(r - o)); }

std::string describe_cell(const MeshTopology& t, int c) {
  const bool hex = t.cell_type(c) == CellType::hexahedron;
  return fmt::format("{} {} (slab {} between layers {} and {}, layer {} {})", hex ? "hexahedron" : "prism", c,
                     t.cell_slab[c], t.cell_slab[c], t.cell_slab[c] + 1, hex ? "quad" : "triangle", t.cell_2d[c]);
}

}  // namespace

double cell_volume(const MeshTopology& t, std::span<const Vec3> x, int c) {
  const auto nodes = t.cell_nodes(c);
  std::array<Vec3, 8> xl;
  for (std::size_t k = 0; k < nodes.size(); ++k) xl[k] = x[nodes[k]] - x[nodes[0]];
  Vec3 C = Vec3::Zero();
  for (std::size_t k = 0; k < nodes.size(); ++k) C += xl[k];
  C /= double(nodes.size());
  double v6 = 0;
  for (const auto& f : cell_faces(t.cell_type(c))) {
    Vec3 cf = Vec3::Zero();
    for (int k : f) cf += xl[k];
    cf /= double(f.size());
    for (std::size_t k = 0; k < f.size(); ++k) v6 += tet6(C, cf, xl[f[k]], xl[f[(k + 1) % f.size()]]);
  }
  return v6 / 6.0;
}

DualMetrics median_dual(const MeshTopology& t, std::span<const Vec3> x) {
  if (static_cast<int>(x.size()) != t.n_nodes)
    throw MeshError(fmt::format("cfd mesh: median dual: {} coordinates for {} nodes", x.size(), t.n_nodes));
  DualMetrics m;
  m.edge_area.assign(t.edges.size(), Vec3::Zero());
  m.volume.assign(t.n_nodes, 0.0);
  m.boundary_area.assign(t.boundary_vertices.size(), Vec3::Zero());
  std::array<Vec3, 6> fc;  // face centroids
  std::array<double, 8> sub;
  std::array<Vec3, 8> xl;  // cell nodes, relative to its first node
  for (int c = 0; c < t.n_cells(); ++c) {
    const CellType type = t.cell_type(c);
    const auto nodes = t.cell_nodes(c);
    const auto faces = cell_faces(type);
    // Coordinates relative to the cell's first node: the round-off of the metrics then scales with
    // the cell size, not with the distance from the origin (thin wall cells 20 chords out).
    const Vec3 origin = x[nodes[0]];
    for (std::size_t k = 0; k < nodes.size(); ++k) xl[k] = x[nodes[k]] - origin;
    Vec3 C = Vec3::Zero();
    for (std::size_t k = 0; k < nodes.size(); ++k) C += xl[k];
    C /= double(nodes.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      fc[f] = Vec3::Zero();
      for (int k : faces[f]) fc[f] += xl[k];
      fc[f] /= double(faces[f].size());
    }
    // Node sub-volumes: with the cell centroid as apex, the dual faces (which contain it) add
    // nothing, and each face contributes the two triangles of its quarter (node, next mid-point,
    // face centroid, previous mid-point).
    std::fill(sub.begin(), sub.end(), 0.0);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& fv = faces[f];
      const std::size_t nf = fv.size();
      for (std::size_t k = 0; k < nf; ++k) {
        const Vec3& xa = xl[fv[k]];
        const Vec3 mn = 0.5 * (xa + xl[fv[(k + 1) % nf]]), mp = 0.5 * (xa + xl[fv[(k + nf - 1) % nf]]);
        sub[fv[k]] += tet6(C, xa, mn, fc[f]) + tet6(C, xa, fc[f], mp);
      }
    }
    double vol6 = 0;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      m.volume[nodes[k]] += sub[k] / 6.0;
      vol6 += sub[k];
    }
    if (!(vol6 > 0))
      throw MeshError(fmt::format("cfd mesh: inverted cell: {} has volume {:.3g}", describe_cell(t, c), vol6 / 6.0));
    // Dual-face area of each cell edge a -> b: half the cross product of the quad's diagonals.
    std::size_t ke = t.cell_edge_index(c);
    for (const CellEdge& e : cell_edges(type)) {
      const int a = nodes[e.a], b = nodes[e.b];
      const Vec3 mid = 0.5 * (xl[e.a] + xl[e.b]);
      const Vec3 s = 0.5 * (C - mid).cross(fc[e.face_ab] - fc[e.face_ba]);
      const int ge = t.cell_edge[ke++];
      m.edge_area[ge] += a < b ? s : Vec3(-s);
    }
  }
  for (std::size_t f = 0; f < t.boundary_faces.size(); ++f) {
    const BoundaryFace& bf = t.boundary_faces[f];
    const int nf = bf.vertex_count();
    std::array<Vec3, 4> fl;
    for (int k = 0; k < nf; ++k) fl[k] = x[bf.nodes[k]] - x[bf.nodes[0]];
    Vec3 cf = Vec3::Zero();
    for (int k = 0; k < nf; ++k) cf += fl[k];
    cf /= double(nf);
    for (int k = 0; k < nf; ++k) {
      const Vec3& xa = fl[k];
      const Vec3 mn = 0.5 * (xa + fl[(k + 1) % nf]), mp = 0.5 * (xa + fl[(k + nf - 1) % nf]);
      m.boundary_area[t.face_vertex[f][k]] += 0.5 * (cf - xa).cross(mp - mn);
    }
  }
  for (int v = 0; v < t.n_nodes; ++v)
    if (!(m.volume[v] > 0))
      throw MeshError(fmt::format("cfd mesh: control volume of node {} (layer {}, layer node {}) is {:.3g} <= 0",
                                  v, t.node_layer[v], t.node_local[v], m.volume[v]));
  return m;
}

double worst_closure(const MeshTopology& t, const DualMetrics& m, int* worst_node) {
  std::vector<Vec3> sum(t.n_nodes, Vec3::Zero());
  std::vector<double> scale(t.n_nodes, 0.0);
  for (std::size_t e = 0; e < t.edges.size(); ++e) {
    sum[t.edges[e].n0] += m.edge_area[e];
    sum[t.edges[e].n1] -= m.edge_area[e];
    scale[t.edges[e].n0] += m.edge_area[e].norm();
    scale[t.edges[e].n1] += m.edge_area[e].norm();
  }
  for (std::size_t b = 0; b < t.boundary_vertices.size(); ++b) {
    sum[t.boundary_vertices[b].node] += m.boundary_area[b];
    scale[t.boundary_vertices[b].node] += m.boundary_area[b].norm();
  }
  double worst = 0;
  for (int v = 0; v < t.n_nodes; ++v) {
    const double r = sum[v].norm() / scale[v];
    if (r > worst) {
      worst = r;
      if (worst_node) *worst_node = v;
    }
  }
  return worst;
}

}  // namespace cfd::mesh
