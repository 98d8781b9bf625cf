#include "cfd/mesh/layered_mesh.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <climits>

namespace cfd::mesh {

std::vector<Vec3> place_layers(const Layer& L, const MeshTopology& t, std::span<const SectionFrame> frames,
                               const SectionFrame& reference) {
  const int n_layers = static_cast<int>(t.layer_begin.size()) - 1;
  if (static_cast<int>(frames.size()) != n_layers)
    throw MeshError(fmt::format("cfd mesh: place layers: {} frames for {} layers", frames.size(), n_layers));
  std::vector<Vec3> x(t.n_nodes);
  for (int k = 0; k < n_layers; ++k)
    for (int v = t.layer_begin[k]; v < t.layer_begin[k + 1]; ++v) {
      const int l = v - t.layer_begin[k];
      const double w = L.blend[l];
      const Vec2 p = w * frames[k].place(L.points[l]) + (1 - w) * reference.place(L.points[l]);
      x[v] = Vec3(p.x(), frames[k].y, p.y());
    }
  return x;
}

std::vector<int> layer_node_begin(const Layer& L, int n_layers, int tip_layer) {
  std::vector<int> begin(n_layers + 1, 0);
  const bool inside_past_tip = tip_layer >= 0 && tip_layer < n_layers - 1;
  for (int k = 0; k < n_layers; ++k) begin[k + 1] = begin[k] + (inside_past_tip && k >= tip_layer ? L.size() : L.n_fluid);
  return begin;
}

LayeredMesh stack_layers(const Layer& L, std::span<const SectionFrame> frames, const SectionFrame& reference,
                         int tip_layer, Marker end_marker, int first_layer, int last_layer) {
  const int n_global = static_cast<int>(frames.size());
  if (last_layer < 0) last_layer = n_global;
  if (n_global < 2) throw MeshError(fmt::format("cfd mesh: {} layers: at least 2 are needed", n_global));
  if (first_layer < 0 || last_layer > n_global || last_layer - first_layer < 2)
    throw MeshError(fmt::format("cfd mesh: layer range [{}, {}) of {} layers: at least 2 layers inside are needed",
                                first_layer, last_layer, n_global));
  if (tip_layer >= 0 && L.interior_triangles.empty() && tip_layer < n_global - 1)
    throw MeshError("cfd mesh: the wing has layers past the tip but the layer template has no section inside (LayerSettings::interior)");
  for (int k = 1; k < n_global; ++k)
    if (!(frames[k].y > frames[k - 1].y))
      throw MeshError(fmt::format("cfd mesh: layer {} at y = {} is not beyond layer {} at y = {}", k, frames[k].y, k - 1, frames[k - 1].y));
  // Layers [first_layer, last_layer) of the whole stack, numbered from 0: k below is local, k +
  // first_layer global.
  const int lo = first_layer, n_layers = last_layer - first_layer;
  auto t = std::make_shared<MeshTopology>();
  auto has_inside = [&](int k) { return tip_layer >= 0 && tip_layer < n_global - 1 && k + lo >= tip_layer; };
  const std::vector<int> global_begin = layer_node_begin(L, n_global, tip_layer);
  for (int k = 0; k <= n_layers; ++k) t->layer_begin.push_back(global_begin[k + lo] - global_begin[lo]);
  t->n_nodes = t->layer_begin[n_layers];
  t->tip_layer = tip_layer < 0 ? -1 : tip_layer - lo;  // may lie outside the range
  t->first_global_layer = lo;
  t->node_layer.resize(t->n_nodes);
  t->node_local.resize(t->n_nodes);
  for (int k = 0; k < n_layers; ++k) {
    t->layer_y.push_back(frames[k + lo].y);
    for (int v = t->layer_begin[k]; v < t->layer_begin[k + 1]; ++v) {
      t->node_layer[v] = k;
      t->node_local[v] = v - t->layer_begin[k];
    }
  }
  std::vector<Vec3> x = place_layers(L, *t, frames.subspan(lo, n_layers), reference);
  // Cells: the layer's counter-clockwise polygons in (x, z) have their right-hand normal along -y,
  // so the base (at layer s) is taken in reverse order to point into the cell, toward layer s + 1.
  for (int s = 0; s + 1 < n_layers; ++s) {
    const int b0 = t->layer_begin[s], b1 = t->layer_begin[s + 1];
    for (std::size_t q = 0; q < L.quads.size(); ++q) {
      const auto& c = L.quads[q];
      t->hexahedra.push_back({b0 + c[0], b0 + c[3], b0 + c[2], b0 + c[1], b1 + c[0], b1 + c[3], b1 + c[2], b1 + c[1]});
    }
  }
  for (int s = 0; s + 1 < n_layers; ++s)
    for (std::size_t q = 0; q < L.quads.size(); ++q) {
      t->cell_slab.push_back(s);
      t->cell_2d.push_back(static_cast<int>(q));
    }
  for (int s = 0; s + 1 < n_layers; ++s) {
    const int b0 = t->layer_begin[s], b1 = t->layer_begin[s + 1];
    auto add = [&](const std::array<int, 3>& c, int id) {
      t->prisms.push_back({b0 + c[0], b0 + c[2], b0 + c[1], b1 + c[0], b1 + c[2], b1 + c[1]});
      t->cell_slab.push_back(s);
      t->cell_2d.push_back(id);
    };
    for (std::size_t q = 0; q < L.triangles.size(); ++q) add(L.triangles[q], static_cast<int>(q));
    if (has_inside(s))
      for (std::size_t q = 0; q < L.interior_triangles.size(); ++q)
        add(L.interior_triangles[q], static_cast<int>(L.triangles.size() + q));
  }
  // Boundary faces: the cell faces that only one cell has.
  struct FaceRef {
    std::array<int, 4> key;
    int cell, face;
  };
  std::vector<FaceRef> all;
  for (int c = 0; c < t->n_cells(); ++c) {
    const auto nodes = t->cell_nodes(c);
    const auto faces = cell_faces(t->cell_type(c));
    for (std::size_t f = 0; f < faces.size(); ++f) {
      std::array<int, 4> key{INT_MAX, INT_MAX, INT_MAX, INT_MAX};
      for (std::size_t k = 0; k < faces[f].size(); ++k) key[k] = nodes[faces[f][k]];
      std::sort(key.begin(), key.end());
      all.push_back({key, c, static_cast<int>(f)});
    }
  }
  std::sort(all.begin(), all.end(), [](const FaceRef& a, const FaceRef& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i + 1;
    while (j < all.size() && all[j].key == all[i].key) ++j;
    if (j - i > 2) throw MeshError(fmt::format("cfd mesh: face of nodes {} {} {} is shared by {} cells", all[i].key[0], all[i].key[1], all[i].key[2], j - i));
    if (j - i == 1) {
      const FaceRef& r = all[i];
      const auto nodes = t->cell_nodes(r.cell);
      const auto& fv = cell_faces(t->cell_type(r.cell))[r.face];
      BoundaryFace bf{{-1, -1, -1, -1}, Marker::wall};
      for (std::size_t k = 0; k < fv.size(); ++k) bf.nodes[k] = nodes[fv[k]];
      const int k0 = t->node_layer[bf.nodes[0]];
      bool one_layer = true;
      for (int k = 0; k < bf.vertex_count(); ++k) one_layer &= t->node_layer[bf.nodes[k]] == k0;
      if (one_layer) {
        // The tip cap: the bottoms of the prisms over the section's inside, on the tip layer.
        const bool cap = k0 + lo == tip_layer && t->cell_2d[r.cell] >= static_cast<int>(L.triangles.size()) &&
                         t->cell_type(r.cell) == CellType::prism;
        if (k0 + lo == 0) bf.marker = Marker::symmetry;
        else if (k0 + lo == n_global - 1) bf.marker = end_marker;
        else if (cap) bf.marker = Marker::wall;
        else if (k0 == 0 || k0 == n_layers - 1) { i = j; continue; }  // a cut of the range: inside the whole mesh
        else throw MeshError(fmt::format("cfd mesh: unexpected boundary face inside the span at layer {} (cell {})", k0 + lo, r.cell));
      } else {
        bool surface = true, far = true;
        for (int k = 0; k < bf.vertex_count(); ++k) {
          const NodeKind kind = L.kind[t->node_local[bf.nodes[k]]];
          surface &= kind == NodeKind::surface;
          far &= kind == NodeKind::far_field;
        }
        if (surface) bf.marker = Marker::wall;
        else if (far) bf.marker = Marker::far_field;
        else throw MeshError(fmt::format("cfd mesh: boundary face of cell {} (slab {}) is neither on the wall nor on the far field", r.cell, t->cell_slab[r.cell]));
      }
      t->boundary_faces.push_back(bf);
    }
    i = j;
  }
  t->build_edges_and_vertices();
  return {std::move(t), std::move(x)};
}

}  // namespace cfd::mesh
