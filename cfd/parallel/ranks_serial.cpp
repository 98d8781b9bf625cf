// One rank: the build without MPI.
#include <cstdlib>

#include "cfd/parallel/ranks.hpp"

namespace cfd::parallel {

bool built_with_mpi() { return false; }
void start() {}
int rank() { return 0; }
int size() { return 1; }
std::unique_ptr<solver::Halo> make_layer_halo(std::span<const int>, int, int, int, int) { return nullptr; }
std::vector<std::byte> gather_to_root(std::span<const std::byte> mine) { return {mine.begin(), mine.end()}; }
double max_over_ranks(double x) { return x; }
double sum_over_ranks(double x) { return x; }
void abort_all(int code) { std::exit(code); }

}  // namespace cfd::parallel
