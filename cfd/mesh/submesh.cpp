#include "cfd/mesh/submesh.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace cfd::mesh {

LayerRangeMesh extract_layers(const MeshTopology& t, std::span<const Vec3> x, int first_layer, int last_layer) {
  const int n_layers = int(t.layer_begin.size()) - 1;
  if (first_layer < 0 || last_layer > n_layers || first_layer >= last_layer)
    throw MeshError(fmt::format("cfd mesh: layer range [{}, {}) is not inside the mesh's {} layers", first_layer,
                                last_layer, n_layers));
  const int lo = t.layer_begin[first_layer], hi = t.layer_begin[last_layer];
  auto inside = [&](std::span<const int> nodes) {
    return std::all_of(nodes.begin(), nodes.end(), [&](int v) { return v < 0 || (v >= lo && v < hi); });
  };
  auto out = std::make_shared<MeshTopology>();
  MeshTopology& s = *out;
  s.n_nodes = hi - lo;
  const int nh = int(t.hexahedra.size());
  for (int c = 0; c < t.n_cells(); ++c) {
    if (!inside(t.cell_nodes(c))) continue;
    if (c < nh) {
      auto h = t.hexahedra[c];
      for (int& v : h) v -= lo;
      s.hexahedra.push_back(h);
    } else {
      auto p = t.prisms[c - nh];
      for (int& v : p) v -= lo;
      s.prisms.push_back(p);
    }
  }
  // cell_slab / cell_2d follow the same order: hexahedra first, then prisms.
  for (int pass = 0; pass < 2; ++pass)
    for (int c = pass == 0 ? 0 : nh; c < (pass == 0 ? nh : t.n_cells()); ++c)
      if (inside(t.cell_nodes(c))) {
        s.cell_slab.push_back(t.cell_slab[c] - first_layer);
        s.cell_2d.push_back(t.cell_2d[c]);
      }
  for (const BoundaryFace& f : t.boundary_faces)
    if (inside(f.nodes)) {
      BoundaryFace g = f;
      for (int& v : g.nodes)
        if (v >= 0) v -= lo;
      s.boundary_faces.push_back(g);
    }
  for (int k = first_layer; k <= last_layer; ++k) s.layer_begin.push_back(t.layer_begin[k] - lo);
  s.layer_y.assign(t.layer_y.begin() + first_layer, t.layer_y.begin() + last_layer);
  s.first_global_layer = t.first_global_layer + first_layer;
  s.tip_layer = t.tip_layer < 0 ? -1 : t.tip_layer - first_layer;  // may lie outside the range
  for (int v = lo; v < hi; ++v) {
    s.node_layer.push_back(t.node_layer[v] - first_layer);
    s.node_local.push_back(t.node_local[v]);
  }
  s.build_edges_and_vertices();
  return {out, std::vector<Vec3>(x.begin() + lo, x.begin() + hi), first_layer, last_layer, lo};
}

}  // namespace cfd::mesh
