#include "cfd/mesh/wing_mesh.hpp"

#include <fmt/core.h>

#include <chrono>

#include "cfd/mesh/layered_mesh.hpp"

namespace cfd::mesh {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

BuiltMesh finish(Layer layer, std::span<const SectionFrame> frames, const SectionFrame& reference, int tip_layer,
                 Marker end_marker, double seconds_layer) {
  auto t0 = Clock::now();
  LayeredMesh lm = stack_layers(layer, frames, reference, tip_layer, end_marker);
  const double seconds_stack = since(t0);
  t0 = Clock::now();
  EdgeMesh mesh(lm.topology, std::move(lm.coordinates));
  const double seconds_dual = since(t0);
  const MeshTopology& t = mesh.topology();
  MeshStats s{.nodes = t.n_nodes,
              .edges = static_cast<int>(t.edges.size()),
              .hexahedra = static_cast<int>(t.hexahedra.size()),
              .prisms = static_cast<int>(t.prisms.size()),
              .boundary_faces = static_cast<int>(t.boundary_faces.size()),
              .layers = static_cast<int>(frames.size()),
              .layer_nodes = layer.n_fluid,
              .layer_bandwidth_before = layer.bandwidth_before,
              .layer_bandwidth_after = layer.bandwidth_after,
              .layer_mean_span_before = layer.mean_span_before,
              .layer_mean_span_after = layer.mean_span_after,
              .bandwidth = t.bandwidth(),
              .seconds_layer = seconds_layer,
              .seconds_stack = seconds_stack,
              .seconds_dual = seconds_dual};
  return BuiltMesh{std::move(layer), std::vector<SectionFrame>(frames.begin(), frames.end()), reference, std::move(mesh), s};
}

}  // namespace

MeshLayout wing_layout(const Section& section, const Planform& planform, const WingMeshSettings& st) {
  const double c0 = planform.root_chord(), b = planform.semi_span();
  const double end = st.end_distance > 0 ? st.end_distance : st.layer.far_field_radius;
  const SpanLayers span = span_layers(b, st.n_wing_layers, st.tip_clustering, st.n_beyond_layers, b + end * c0);
  LayerSettings ls = st.layer;
  ls.interior = st.n_beyond_layers > 0;
  const auto t0 = Clock::now();
  MeshLayout out;
  out.layer = build_layer(section, ls);
  out.seconds_layer = since(t0);
  // The layer template is in root chords: scale it so the far field is R root chords everywhere.
  for (double y : span.y) out.frames.push_back(planform.frame(y));
  out.reference = planform.frame(0.0);
  out.reference.twist = 0.0;
  out.tip_layer = st.n_beyond_layers > 0 ? span.tip_layer : -1;
  out.end_marker = st.end_marker;
  return out;
}

MeshLayout slab_layout(const Section& section, const SlabSettings& st) {
  if (st.n_layers < 2) throw MeshError(fmt::format("cfd mesh: slab: n_layers = {} must be >= 2", st.n_layers));
  if (!(st.thickness > 0) || !(st.chord > 0))
    throw MeshError(fmt::format("cfd mesh: slab: chord {} and thickness {} must be > 0", st.chord, st.thickness));
  LayerSettings ls = st.layer;
  ls.interior = false;
  const auto t0 = Clock::now();
  MeshLayout out;
  out.layer = build_layer(section, ls);
  out.seconds_layer = since(t0);
  // Leading edge at the origin, no twist: the slab is the aerofoil problem as written.
  for (int k = 0; k < st.n_layers; ++k)
    out.frames.push_back(SectionFrame{.y = st.thickness * st.chord * k / (st.n_layers - 1), .chord = st.chord, .twist = 0,
                                      .ref = Vec2(0.25 * st.chord, 0), .x_ref = 0.25});
  out.reference = out.frames[0];
  out.end_marker = Marker::symmetry;
  return out;
}

BuiltMesh build_mesh(MeshLayout l) {
  return finish(std::move(l.layer), l.frames, l.reference, l.tip_layer, l.end_marker, l.seconds_layer);
}

std::vector<int> layout_layer_begin(const MeshLayout& l) {
  return layer_node_begin(l.layer, static_cast<int>(l.frames.size()), l.tip_layer);
}

LayerRangeMesh build_layer_range(const MeshLayout& l, int first_layer, int last_layer) {
  LayeredMesh lm = stack_layers(l.layer, l.frames, l.reference, l.tip_layer, l.end_marker, first_layer, last_layer);
  return {std::move(lm.topology), std::move(lm.coordinates), first_layer, last_layer, layout_layer_begin(l)[first_layer]};
}

BuiltMesh build_wing_mesh(const Section& section, const Planform& planform, const WingMeshSettings& st) {
  return build_mesh(wing_layout(section, planform, st));
}

BuiltMesh build_slab_mesh(const Section& section, const SlabSettings& st) {
  return build_mesh(slab_layout(section, st));
}

}  // namespace cfd::mesh
