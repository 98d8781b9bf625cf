#include "cfd/mesh/o_grid.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace cfd::mesh {

double OGrid::cell_area(int i, int j) const {
  const Vec2 &a = at(i, j), &b = at(i, j + 1), &c = at(i + 1, j + 1), &d = at(i + 1, j);
  // Half the cross product of the diagonals: exact for any quadrilateral.
  const Vec2 p = c - a, q = d - b;
  return 0.5 * (p.x() * q.y() - p.y() * q.x());
}

OGrid build_o_grid(const Section& section, const OGridSettings& st) {
  const int n = section.size();
  if (st.n_normal < 1) throw MeshError(fmt::format("cfd mesh: o-grid: n_normal = {} must be >= 1", st.n_normal));
  if (!(st.first_height > 0)) throw MeshError(fmt::format("cfd mesh: o-grid: first_height = {} must be > 0", st.first_height));
  if (!(st.growth >= 1.0)) throw MeshError(fmt::format("cfd mesh: o-grid: growth = {} must be >= 1", st.growth));
  OGrid g{n, st.n_normal, {}};
  g.points.resize(std::size_t(n) * (st.n_normal + 1));
  std::copy(section.points.begin(), section.points.end(), g.points.begin());
  double total = 0, h = st.first_height;
  for (int j = 0; j < st.n_normal; ++j, h *= st.growth) total += h;

  std::vector<Vec2> normal(n), tmp(n), next(n);
  double h_j = st.first_height, marched = 0;
  for (int j = 0; j < st.n_normal; ++j, h_j *= st.growth) {
    const Vec2* ring = &g.points[std::size_t(j) * n];
    // Vertex normals: sum of the outward normals of the two adjacent segments, each weighted by the
    // other segment's length (exact normal for points on a circle with uneven spacing).
    for (int i = 0; i < n; ++i) {
      const Vec2 tp = ring[(i + 1) % n] - ring[i], tm = ring[i] - ring[(i + n - 1) % n];
      const Vec2 np(tp.y(), -tp.x()), nm(tm.y(), -tm.x());  // outward for a counter-clockwise ring
      normal[i] = (np / std::max(tp.squaredNorm(), 1e-300) + nm / std::max(tm.squaredNorm(), 1e-300)).normalized();
    }
    const double frac = marched / total;  // 0 at the wall, toward 1 at the outer ring
    // Direction away from the chord spine x in [0.25, 0.75]: round outer rings. The normals of a
    // convex set never cross, so a grid reaching a chord or more out (where concave surfaces would
    // fold the local normals) marches along them alone from one chord on.
    const double beta = std::max(0.5 * frac * frac, std::min(1.0, marched));
    for (int i = 0; i < n; ++i) {
      const Vec2& p = ring[i];
      const Vec2 foot(std::clamp(p.x(), 0.25, 0.75), 0.0);
      Vec2 r = p - foot;
      if (r.norm() < 1e-12) r = normal[i];
      normal[i] = ((1 - beta) * normal[i] + beta * r.normalized()).normalized();
    }
    // Normal smoothing (Jacobi, so symmetric rings stay symmetric): none at the wall, growing outward.
    const int sweeps = static_cast<int>(std::lround(st.smoothing * std::sqrt(frac)));
    for (int s = 0; s < sweeps; ++s) {
      for (int i = 0; i < n; ++i) tmp[i] = (0.5 * normal[i] + 0.25 * (normal[(i + 1) % n] + normal[(i + n - 1) % n])).normalized();
      std::swap(normal, tmp);
    }
    for (int i = 0; i < n; ++i) next[i] = ring[i] + h_j * normal[i];
    // Smooth the ring along itself (points slide toward the mid-point of their neighbours) outside
    // the first few rings; keeps the spacing even where the fan of a convex corner opens.
    const double relax = 0.2 * frac;
    if (relax > 0) {
      for (int s = 0; s < 2; ++s) {
        for (int i = 0; i < n; ++i) {
          const Vec2 mid = 0.5 * (next[(i + 1) % n] + next[(i + n - 1) % n]);
          const Vec2 d = mid - next[i];
          tmp[i] = next[i] + relax * (d - d.dot(normal[i]) * normal[i]);  // tangential part only
        }
        std::swap(next, tmp);
      }
    }
    if (section.symmetric) {  // round-off would otherwise break the mirror symmetry by an ulp or so
      const int m = n / 2;
      next[0].y() = 0.0;
      next[m].y() = 0.0;
      for (int i = 1; i < m; ++i) next[n - i] = Vec2(next[i].x(), -next[i].y());
    }
    std::copy(next.begin(), next.end(), g.points.begin() + std::size_t(j + 1) * n);
    marched += h_j;
    for (int i = 0; i < n; ++i) {
      const double a = g.cell_area(i, j);
      if (!(a > 0))
        throw MeshError(fmt::format("cfd mesh: o-grid around {}: cell (i = {}, j = {}) inverted (area {:.3g}): "
                                    "lower growth or first_height, or raise smoothing", section.name, i, j, a));
    }
  }
  return g;
}

}  // namespace cfd::mesh
