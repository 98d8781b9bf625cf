// Memory bandwidth of this machine (STREAM-like copy and triad on arrays far larger than the
// caches, one thread), the bound against which the CFD residual's ns per node is read: a
// second-order edge loop streams roughly 1-2 kB per node, so 35 GB/s bounds it near 40 ns/node.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <vector>

int main() {
  const std::size_t n = std::size_t(1) << 25;  // 3 x 256 MiB of doubles
  std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 0.0);
  auto best = [&](auto&& kernel, double bytes) {
    double t_best = 1e30;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      kernel();
      t_best = std::min(t_best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return bytes / t_best / 1e9;
  };
  const double copy = best([&] { std::copy(a.begin(), a.end(), c.begin()); }, 2.0 * 8 * n);
  const double triad = best(
      [&] {
        for (std::size_t i = 0; i < n; ++i) c[i] = a[i] + 3.0 * b[i];
      },
      3.0 * 8 * n);
  fmt::print("memory bandwidth, 1 thread, {} MiB per array: copy {:.1f} GB/s, triad {:.1f} GB/s (check {:.1f})\n",
             n * 8 >> 20, copy, triad, c[n / 2]);
}
