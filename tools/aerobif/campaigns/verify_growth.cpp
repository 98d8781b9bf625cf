#include "aerobif/campaigns/verify_growth.hpp"

#include <algorithm>
#include <cmath>

namespace aerobif::verify {

Growth growth_rate(const RunOutput& r, int k, double u_eq_k, bool oscillatory, double lo, double hi,
                   const std::string& name) {
  Growth g;
  g.signal = name;
  g.window_lo = lo;
  g.window_hi = hi;
  const auto& x = r.x[static_cast<std::size_t>(k)];
  const auto& t = r.t;
  std::vector<std::pair<double, double>> pts;
  if (oscillatory) {
    g.method = "peaks";
    for (std::size_t j = 1; j + 1 < x.size(); ++j) {
      const double y0 = x[j - 1] - u_eq_k, y1 = x[j] - u_eq_k, y2 = x[j + 1] - u_eq_k;
      if (!(y1 > y0 && y1 >= y2 && y1 > 0)) continue;
      // Vertex of the parabola through the three samples.
      const double t0 = t[j - 1], t1 = t[j], t2 = t[j + 1];
      const double d1 = (y1 - y0) / (t1 - t0), d2 = (y2 - y1) / (t2 - t1);
      const double a = (d2 - d1) / (t2 - t0);
      double tp = t1, yp = y1;
      if (a < 0) {
        const double b = d1 - a * (t0 + t1);
        tp = -b / (2 * a);
        // The interpolant in Newton form: y(t) = y0 + d1 (t − t0) + a (t − t0)(t − t1).
        yp = y0 + d1 * (tp - t0) + a * (tp - t0) * (tp - t1);
      }
      if (yp < lo || yp > hi) {
        if (!pts.empty()) break;  // the end of the linear window
        if (yp > hi) break;       // already nonlinear before any peak was taken
        continue;
      }
      pts.emplace_back(tp, yp);
    }
  } else {
    g.method = "log-linear";
    const std::size_t stride = std::max<std::size_t>(1, x.size() / 4000);
    for (std::size_t j = stride; j < x.size(); j += stride) {
      const double y = std::abs(x[j] - u_eq_k);
      if (y < lo || y > hi) {
        if (!pts.empty()) break;
        continue;
      }
      pts.emplace_back(t[j], y);
    }
  }
  g.peaks = pts;
  if (pts.size() < 2) return g;
  double st = 0, sy = 0, stt = 0, sty = 0;
  const double m = static_cast<double>(pts.size());
  for (const auto& [tt, y] : pts) {
    const double ly = std::log(y);
    st += tt;
    sy += ly;
    stt += tt * tt;
    sty += tt * ly;
  }
  const double den = m * stt - st * st;
  if (den <= 0) return g;
  g.rate = (m * sty - st * sy) / den;
  double rmin = INFINITY, rmax = -INFINITY;
  for (std::size_t j = 1; j < pts.size(); ++j) {
    const double rr = std::log(pts[j].second / pts[j - 1].second) / (pts[j].first - pts[j - 1].first);
    rmin = std::min(rmin, rr);
    rmax = std::max(rmax, rr);
  }
  g.spread = rmax - rmin;
  g.ok = std::isfinite(g.rate);
  return g;
}

}  // namespace aerobif::verify
