// The ranks over MPI (Open MPI). Halo exchange: each rank sends its first (last) owned layers to
// the rank below (above) and receives that rank's into its halo layers; the layers are contiguous
// node ranges, so each message is one contiguous block of states.
#include <mpi.h>

#include <cstdlib>
#include <fmt/format.h>
#include <stdexcept>

#include "cfd/parallel/ranks.hpp"

namespace cfd::parallel {
namespace {

bool g_started = false;
int g_rank = 0, g_size = 1;

struct Finaliser {
  ~Finaliser() {
    int done = 0;
    if (g_started && MPI_Finalized(&done) == MPI_SUCCESS && !done) MPI_Finalize();
  }
} g_finaliser;

double reduce(double x, MPI_Op op) {
  if (g_size == 1) return x;
  double y = x;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, op, MPI_COMM_WORLD);
  return y;
}

class LayerHalo final : public solver::Halo {
 public:
  LayerHalo(std::span<const int> layer_begin, int own_first, int own_last, int send_below, int send_above)
      : layer_begin_(layer_begin.begin(), layer_begin.end()), own_first_(own_first), own_last_(own_last),
        send_below_(send_below), send_above_(send_above) {
    const int n_layers = int(layer_begin_.size()) - 1;
    below_ = own_first_;             // halo layers below, filled by rank - 1
    above_ = n_layers - own_last_;   // halo layers above, filled by rank + 1
    if ((below_ > 0) != (g_rank > 0) || (above_ > 0) != (g_rank < g_size - 1) || (send_below_ > 0) != (g_rank > 0) ||
        (send_above_ > 0) != (g_rank < g_size - 1))
      throw std::logic_error("cfd parallel: halo layers that do not match the neighbouring ranks");
    if (own_last_ - own_first_ < std::max(send_below_, send_above_))
      throw std::runtime_error(fmt::format("cfd parallel: rank {} owns {} layers, fewer than it must send ({}); "
                                           "use fewer ranks or more layers", g_rank, own_last_ - own_first_,
                                           std::max(send_below_, send_above_)));
  }

  void exchange(std::span<solver::Conserved> w) const override {
    MPI_Request req[4];
    int n = 0;
    auto block = [&](int l0, int l1) {
      return std::pair{reinterpret_cast<char*>(w.data() + layer_begin_[l0]),
                       int((layer_begin_[l1] - layer_begin_[l0]) * sizeof(solver::Conserved))};
    };
    if (below_ > 0) {
      auto [rp, rn] = block(0, below_);
      auto [sp, sn] = block(own_first_, own_first_ + send_below_);
      MPI_Irecv(rp, rn, MPI_BYTE, g_rank - 1, 1, MPI_COMM_WORLD, &req[n++]);
      MPI_Isend(sp, sn, MPI_BYTE, g_rank - 1, 0, MPI_COMM_WORLD, &req[n++]);
    }
    if (above_ > 0) {
      const int n_layers = int(layer_begin_.size()) - 1;
      auto [rp, rn] = block(own_last_, n_layers);
      auto [sp, sn] = block(own_last_ - send_above_, own_last_);
      MPI_Irecv(rp, rn, MPI_BYTE, g_rank + 1, 0, MPI_COMM_WORLD, &req[n++]);
      MPI_Isend(sp, sn, MPI_BYTE, g_rank + 1, 1, MPI_COMM_WORLD, &req[n++]);
    }
    MPI_Waitall(n, req, MPI_STATUSES_IGNORE);
  }
  double sum(double x) const override { return reduce(x, MPI_SUM); }
  double min(double x) const override { return reduce(x, MPI_MIN); }
  double max(double x) const override { return reduce(x, MPI_MAX); }
  std::unique_ptr<solver::Halo> for_level(std::span<const int> layer_begin) const override {
    if (layer_begin.size() != layer_begin_.size())
      throw std::logic_error("cfd parallel: a level with another number of layers");
    return std::make_unique<LayerHalo>(layer_begin, own_first_, own_last_, send_below_, send_above_);
  }

 private:
  std::vector<int> layer_begin_;
  int own_first_, own_last_, send_below_, send_above_, below_ = 0, above_ = 0;
};

}  // namespace

bool built_with_mpi() { return true; }

void start() {
  if (g_started || !launched_by_mpiexec()) return;
  MPI_Init(nullptr, nullptr);
  g_started = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
}

int rank() { return g_rank; }
int size() { return g_size; }

std::unique_ptr<solver::Halo> make_layer_halo(std::span<const int> layer_begin, int own_first, int own_last,
                                              int send_below, int send_above) {
  if (g_size == 1) return nullptr;
  return std::make_unique<LayerHalo>(layer_begin, own_first, own_last, send_below, send_above);
}

std::vector<std::byte> gather_to_root(std::span<const std::byte> mine) {
  if (g_size == 1) return {mine.begin(), mine.end()};
  const int n = int(mine.size());
  std::vector<int> counts(g_size), offsets(g_size, 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<std::byte> all;
  if (g_rank == 0) {
    for (int r = 1; r < g_size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    all.resize(std::size_t(offsets.back()) + counts.back());
  }
  MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
  return all;
}

double max_over_ranks(double x) { return reduce(x, MPI_MAX); }
double sum_over_ranks(double x) { return reduce(x, MPI_SUM); }

void abort_all(int code) {
  if (g_started && g_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

}  // namespace cfd::parallel
