#include "aerobif/campaigns/cfd_ranks.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <type_traits>

#include "aerobif/input/input_error.hpp"

namespace aerobif {
namespace {
namespace cm = cfd::mesh;
namespace cs = cfd::solver;
namespace cp = cfd::parallel;
}  // namespace

void gather_span(cs::Forces& f) {
  static_assert(std::is_trivially_copyable_v<cs::SpanStation>);
  const auto* p = reinterpret_cast<const std::byte*>(f.span.data());
  const std::vector<std::byte> all = cp::gather_to_root({p, f.span.size() * sizeof(cs::SpanStation)});
  f.span.resize(all.size() / sizeof(cs::SpanStation));
  std::memcpy(f.span.data(), all.data(), all.size());
}

void throw_if_any_rank_failed(const std::string& path, const std::string& error) {
  if (cp::max_over_ranks(error.empty() ? 0.0 : 1.0) > 0)
    throw InputError(path, "cfd.mesh", error.empty() ? "the mesh failed on another rank" : error);
}

RankPart split_for_ranks(const std::string& path, const cm::MeshLayout& layout, int rank, int n_ranks) {
  const std::vector<int> layer_begin = cm::layout_layer_begin(layout);
  const int n_layers = int(layer_begin.size()) - 1;
  RankPart part;
  part.first = {0, n_layers};
  if (n_ranks == 1) return part;
  // Gmsh ran on every rank: the layer templates must be the same.
  double h = 0;
  for (const cm::Vec2& p : layout.layer.points) h += p.x() + 2 * p.y();
  h += layout.layer.points.size();
  if (cp::max_over_ranks(h) != -cp::max_over_ranks(-h))
    throw InputError(path, "cfd.mesh", "the ranks built different meshes (Gmsh not deterministic here?)");
  try {
    part.first = cm::partition_layers(layer_begin, n_ranks);
  } catch (const cm::MeshError& e) {
    throw InputError(path, "cfd.mesh", fmt::format("{} on {} ranks", e.what(), n_ranks));
  }
  std::vector<cm::LayerRange> held(n_ranks);
  for (int r = 0; r < n_ranks; ++r) held[r] = cm::held_layers(n_layers, layout.tip_layer, part.first, r, RankPart::halo_depth);
  for (int r = 0; r < n_ranks; ++r) {
    const int owned = part.first[r + 1] - part.first[r];
    const int need = std::max({RankPart::halo_depth, r > 0 ? held[r - 1].last - part.first[r] : 0,
                               r + 1 < n_ranks ? part.first[r + 1] - held[r + 1].first : 0});
    if (owned < need)
      throw InputError(path, "cfd.mesh",
                       fmt::format("{} layers on {} ranks: rank {} gets {} layer(s), its neighbours' halos need at "
                                   "least {} (use fewer ranks or more layers)",
                                   n_layers, n_ranks, r, owned, need));
  }
  std::string error;
  try {
    part.range.emplace(cm::build_layer_range(layout, held[rank].first, held[rank].last));
    part.mesh.emplace(part.range->topology, part.range->coordinates);
  } catch (const cm::MeshError& e) {
    error = e.what();
  }
  throw_if_any_rank_failed(path, error);
  // What the neighbours hold of this rank's layers.
  part.send_below = rank > 0 ? held[rank - 1].last - part.first[rank] : 0;
  part.send_above = rank + 1 < n_ranks ? part.first[rank + 1] - held[rank + 1].first : 0;
  return part;
}

}  // namespace aerobif
