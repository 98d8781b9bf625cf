// How `aerobif cfd` spreads one run over MPI ranks: the mesh's spanwise layers partitioned among
// the ranks, each rank building only its layers and the halo its neighbours share with it, and
// rank 0 gathering the owned nodes and span stations of all ranks for the output files.
#pragma once
#include <cstddef>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "cfd/mesh/partition.hpp"
#include "cfd/mesh/submesh.hpp"
#include "cfd/mesh/wing_mesh.hpp"
#include "cfd/parallel/ranks.hpp"
#include "cfd/solver/forces.hpp"
#include "cfd/solver/level.hpp"

namespace aerobif {

/// Rank 0 gets the owned nodes of every rank in global order (ranks own ascending layer ranges).
template <class T>
std::vector<T> gather_owned(const std::vector<T>& local, const cfd::solver::Level& level) {
  const auto* p = reinterpret_cast<const std::byte*>(local.data() + level.node_begin);
  const std::vector<std::byte> all = cfd::parallel::gather_to_root({p, std::size_t(level.node_end - level.node_begin) * sizeof(T)});
  std::vector<T> out(all.size() / sizeof(T));
  std::memcpy(out.data(), all.data(), all.size());
  return out;
}

/// The span stations of all ranks on rank 0 (each layer is owned by one rank).
void gather_span(cfd::solver::Forces& f);

/// A rank's part of the mesh: its layers plus `halo_depth` layers of each neighbour.
struct RankPart {
  static constexpr int halo_depth = 2;  // gradients and limiter of the nearest halo layer need the next one
  std::vector<int> first;               // partition: layers first[r] .. first[r + 1] - 1 on rank r
  std::optional<cfd::mesh::LayerRangeMesh> range;
  std::optional<cfd::mesh::EdgeMesh> mesh;     // the part's mesh (only with more than one rank)
  int send_below = 0, send_above = 0;   // owned layers copied into the neighbours' halos
};

/// A mesh error seen on some ranks only (each builds other layers; rank 0 also the whole mesh):
/// all ranks stop together, each naming what it saw (rank 0's line is the one printed).
void throw_if_any_rank_failed(const std::string& path, const std::string& error);

/// The partition and this rank's part of the mesh (nothing to cut on one rank), built from the
/// layout alone: a rank stacks only the layers it holds, so no rank but 0 (which writes the whole
/// mesh's files) ever holds the whole mesh. Every rank checks every rank, so all refuse alike and
/// none is left waiting for another.
RankPart split_for_ranks(const std::string& path, const cfd::mesh::MeshLayout& layout, int rank, int n_ranks);

}  // namespace aerobif
