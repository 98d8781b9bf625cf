#include "cfd/solver/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cfd::solver {

Forces compute_forces(const Level& level, std::span<const Conserved> w, const FreeStream& inf, const ForceReference& ref) {
  const auto& m = *level.mesh;
  const auto& t = m.topology();
  const auto x = m.coordinates();
  const auto bv = m.boundary_vertices();
  const double ca = std::cos(inf.alpha()), sa = std::sin(inf.alpha());
  const mesh::Vec3 drag_dir(ca, 0, sa), lift_dir(-sa, 0, ca);
  const int n_layers = int(t.layer_begin.size()) - 1;

  struct Acc {
    mesh::Vec3 f{0, 0, 0};
    double my = 0, xmin = std::numeric_limits<double>::max(), xmax = -std::numeric_limits<double>::max();
    bool wall = false;
  };
  std::vector<Acc> layer(std::max(1, n_layers));
  Forces out;
  double my = 0;
  for (std::size_t v = 0; v < bv.size(); ++v) {
    if (bv[v].marker != mesh::Marker::wall) continue;
    const int i = bv[v].node;
    if (i < level.node_begin || i >= level.node_end) continue;  // a halo node: its owner counts it
    // p - p_inf: a closed body feels no net force from a uniform pressure, and the open quasi-2D
    // slab then needs no correction in x and z either.
    const mesh::Vec3 f = (pressure(w[i]) - inf.p()) * m.boundary_area(int(v));
    const mesh::Vec3 r = x[i] - ref.moment_center;
    const double mi = r.z() * f.x() - r.x() * f.z();  // y component of r x f
    out.force += f;
    my += mi;
    Acc& a = layer[n_layers > 0 ? t.node_layer[i] : 0];
    a.f += f;
    a.my += mi;
    a.wall = true;
    a.xmin = std::min(a.xmin, x[i].x());
    a.xmax = std::max(a.xmax, x[i].x());
  }
  for (int k = 0; k < 3; ++k) out.force[k] = level.sum(out.force[k]);
  my = level.sum(my);
  const double q = inf.dynamic_pressure();
  out.CL = out.force.dot(lift_dir) / (q * ref.area);
  out.CD = out.force.dot(drag_dir) / (q * ref.area);
  out.CM = my / (q * ref.area * ref.chord);
  for (int k = 0; k < n_layers; ++k) {
    if (!layer[k].wall) continue;
    const double y = t.layer_y[k];
    const double lo = k > 0 ? 0.5 * (t.layer_y[k - 1] + y) : y;
    const double hi = k + 1 < n_layers ? 0.5 * (y + t.layer_y[k + 1]) : y;
    // The tip layer's strip ends at the tip.
    const double width = (k == t.tip_layer) ? y - lo : hi - lo;
    SpanStation s{.layer = t.first_global_layer + k, .y = y, .width = width, .chord = layer[k].xmax - layer[k].xmin};
    const double norm = q * s.chord * s.width;
    if (norm > 0) {
      s.cl = layer[k].f.dot(lift_dir) / norm;
      s.cd = layer[k].f.dot(drag_dir) / norm;
      s.cm = layer[k].my / (norm * s.chord);
    }
    out.span.push_back(s);
  }
  return out;
}

}  // namespace cfd::solver
