#include "cfd/mesh/layer.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cfd/mesh/rcm.hpp"

namespace cfd::mesh {
namespace {

/// Index of the point of c[first..last] at distance < tol from p, or -1.
int match(const std::vector<Vec2>& c, int first, int last, const Vec2& p, double tol) {
  for (int i = first; i <= last; ++i)
    if ((c[i] - p).squaredNorm() < tol * tol) return i;
  return -1;
}

}  // namespace

Layer build_layer(const Section& section, const LayerSettings& st) {
  const OGrid og = build_o_grid(section, st.o_grid);
  const int n = og.n_around, N = og.n_normal;
  const bool half = section.symmetric;
  GmshDomain dom;
  dom.ring.assign(og.points.begin() + std::size_t(N) * n, og.points.end());
  if (st.interior) dom.interior = section.points;
  dom.radius = st.far_field_radius;
  dom.far_size = st.far_size;
  dom.half = half;
  const GmshTriangles tri = gmsh_triangulate(dom, st.gmsh);

  Layer L;
  L.n_around = n;
  L.n_normal = N;
  L.far_field_radius = st.far_field_radius;
  L.symmetric = half;
  // O-grid nodes first: node j n + i.
  L.points = og.points;
  L.kind.assign(L.points.size(), NodeKind::o_grid);
  for (int i = 0; i < n; ++i) L.kind[i] = NodeKind::surface;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < n; ++i) {
      L.quads.push_back({j * n + i, (j + 1) * n + i, (j + 1) * n + (i + 1) % n, j * n + (i + 1) % n});
      L.quad_ij.push_back({i, j});
    }
  // Gmsh nodes: ring points map onto the O-grid's outer ring or the surface; the rest are new.
  const double tol = 1e-9;
  const int m_last = half ? n / 2 : n - 1;
  std::vector<int> fluid_id(tri.nodes.size(), -1), inside_id(tri.nodes.size(), -1);
  std::vector<int> mirror_of;  // for the half mesh: node -> its mirror image
  auto add_node = [&](const Vec2& p, NodeKind k) {
    L.points.push_back(p);
    L.kind.push_back(k);
    return static_cast<int>(L.points.size()) - 1;
  };
  const Vec2 center = dom.center;
  const double R = st.far_field_radius;
  auto is_far = [&](const Vec2& p) { return std::abs((p - center).norm() - R) < 1e-6 * R; };
  for (const auto& t : tri.fluid)
    for (int v : t) {
      if (fluid_id[v] >= 0) continue;
      const int i = match(dom.ring, 0, m_last, tri.nodes[v], tol);
      fluid_id[v] = i >= 0 ? N * n + i : add_node(tri.nodes[v], is_far(tri.nodes[v]) ? NodeKind::far_field : NodeKind::triangles);
    }
  const int n_fluid_half = static_cast<int>(L.points.size());
  for (const auto& t : tri.fluid) L.triangles.push_back({fluid_id[t[0]], fluid_id[t[1]], fluid_id[t[2]]});
  // Check every ring point is used: Gmsh must not have dropped or moved one.
  {
    std::vector<char> used(n, 0);
    for (const auto& t : L.triangles)
      for (int v : t)
        if (v >= N * n && v < (N + 1) * n) used[v - N * n] = 1;
    for (int i = 0; i <= m_last; ++i)
      if (!used[i]) throw MeshError(fmt::format("cfd mesh: gmsh output has no node at O-grid outer ring point {} ({:.6g}, {:.6g})", i, dom.ring[i].x(), dom.ring[i].y()));
  }
  for (const auto& t : tri.interior)
    for (int v : t) {
      if (inside_id[v] >= 0) continue;
      const int i = match(section.points, 0, m_last, tri.nodes[v], tol);
      inside_id[v] = i >= 0 ? i : -2;
    }
  // Interior-only nodes are numbered after all flow nodes (mirrored ones included), so collect now.
  std::vector<int> interior_gmsh;
  for (std::size_t v = 0; v < tri.nodes.size(); ++v)
    if (inside_id[v] == -2) interior_gmsh.push_back(static_cast<int>(v));

  if (half) {
    // Mirror the flow triangles: on-axis nodes (z = 0) are shared, O-grid ring i maps to n - i.
    const int count = static_cast<int>(L.points.size());
    mirror_of.assign(count, -1);
    for (int v = 0; v < count; ++v) {
      if (v < (N + 1) * n) {
        const int j = v / n, i = v % n;
        mirror_of[v] = j * n + (n - i) % n;
      }
    }
    for (int v = (N + 1) * n; v < n_fluid_half; ++v) {
      if (std::abs(L.points[v].y()) < 1e-10) {
        L.points[v].y() = 0.0;
        mirror_of[v] = v;
      } else {
        mirror_of[v] = add_node(Vec2(L.points[v].x(), -L.points[v].y()), L.kind[v]);
      }
    }
    const std::size_t nt = L.triangles.size();
    for (std::size_t k = 0; k < nt; ++k) {
      const auto t = L.triangles[k];
      L.triangles.push_back({mirror_of[t[0]], mirror_of[t[2]], mirror_of[t[1]]});
    }
  }
  L.n_fluid = static_cast<int>(L.points.size());
  if (!tri.interior.empty()) {
    std::vector<int> mirror_inside(tri.nodes.size(), -1);
    for (int v : interior_gmsh) {
      Vec2 p = tri.nodes[v];
      const bool axis = half && std::abs(p.y()) < 1e-10;
      if (axis) p.y() = 0.0;
      inside_id[v] = add_node(p, NodeKind::interior);
      if (half) mirror_inside[v] = axis ? inside_id[v] : -1;
    }
    if (half)
      for (int v : interior_gmsh)
        if (mirror_inside[v] < 0) mirror_inside[v] = add_node(Vec2(tri.nodes[v].x(), -tri.nodes[v].y()), NodeKind::interior);
    auto id = [&](int v) { return inside_id[v]; };
    auto mirror = [&](int v) {  // gmsh node -> node id of its mirror image
      if (inside_id[v] < n) return (n - inside_id[v]) % n;  // a surface point
      return mirror_inside[v];
    };
    for (const auto& t : tri.interior) L.interior_triangles.push_back({id(t[0]), id(t[1]), id(t[2])});
    if (half)
      for (const auto& t : tri.interior) L.interior_triangles.push_back({mirror(t[0]), mirror(t[2]), mirror(t[1])});
  }
  L.surface.resize(n);
  for (int i = 0; i < n; ++i) L.surface[i] = i;

  // Planform blend: 1 inside the O-grid outer ring, smoothly to 0 at the far field, so tapered
  // and twisted wings keep a fixed cylindrical far field.
  L.blend.assign(L.points.size(), 1.0);
  for (int v = (N + 1) * n; v < L.n_fluid; ++v) {
    const Vec2& p = L.points[v];
    double d_ring = std::numeric_limits<double>::max();
    for (int i = 0; i < n; ++i) d_ring = std::min(d_ring, (p - og.at(i, N)).norm());
    const double d_far = std::max(0.0, R - (p - center).norm());
    const double w = d_far / (d_far + d_ring);
    L.blend[v] = L.kind[v] == NodeKind::far_field ? 0.0 : w * w * (3 - 2 * w);
  }

  // Reverse Cuthill–McKee on the flow region with the surface ring as the root level: the levels
  // are the O-grid rings, then the triangle fronts, and after the reversal the surface comes last,
  // next to the section's inside, which is numbered after it outward-in from the surface (plain
  // Cuthill–McKee), so the layers past the tip stay as narrow as the others.
  std::vector<std::array<int, 2>> fe, ae;
  for (const auto& q : L.quads)
    for (int k = 0; k < 4; ++k) fe.push_back({q[k], q[(k + 1) % 4]});
  for (const auto& t : L.triangles)
    for (int k = 0; k < 3; ++k) fe.push_back({t[k], t[(k + 1) % 3]});
  const Graph gf = Graph::from_edges(L.n_fluid, fe);
  const std::vector<int> order_f = cuthill_mckee_order(gf, L.surface);
  std::vector<int> perm(L.size());
  for (int k = 0; k < L.n_fluid; ++k) perm[order_f[L.n_fluid - 1 - k]] = k;
  L.bandwidth_before = bandwidth(gf);
  L.bandwidth_after = bandwidth(gf, std::vector<int>(perm.begin(), perm.begin() + L.n_fluid));
  {
    double before = 0, after = 0;
    for (int v = 0; v < L.n_fluid; ++v)
      for (int k = gf.offset[v]; k < gf.offset[v + 1]; ++k) {
        before += std::abs(v - gf.adj[k]);
        after += std::abs(perm[v] - perm[gf.adj[k]]);
      }
    L.mean_span_before = before / gf.adj.size();
    L.mean_span_after = after / gf.adj.size();
  }
  if (L.size() > L.n_fluid) {
    for (const auto& t : L.interior_triangles)
      for (int k = 0; k < 3; ++k) ae.push_back({t[k], t[(k + 1) % 3]});
    const std::vector<int> order_i = cuthill_mckee_order(Graph::from_edges(L.size(), ae), L.surface);
    int next = L.n_fluid;
    for (int v : order_i)
      if (v >= L.n_fluid) perm[v] = next++;
  }
  auto permute = [&](auto& vec) {
    auto copy = vec;
    for (int v = 0; v < L.size(); ++v) vec[perm[v]] = copy[v];
  };
  permute(L.points);
  permute(L.blend);
  permute(L.kind);
  for (auto& q : L.quads) for (int& v : q) v = perm[v];
  for (auto& t : L.triangles) for (int& v : t) v = perm[v];
  for (auto& t : L.interior_triangles) for (int& v : t) v = perm[v];
  for (int& v : L.surface) v = perm[v];
  return L;
}

}  // namespace cfd::mesh
