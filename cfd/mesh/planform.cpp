#include "cfd/mesh/planform.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cfd::mesh {
namespace {
constexpr double deg = std::numbers::pi / 180.0;
}

Vec2 SectionFrame::place(const Vec2& p) const {
  const double dx = (p.x() - x_ref) * chord, dz = p.y() * chord;
  const double c = std::cos(twist), s = std::sin(twist);
  // Nose-up twist: the leading edge (dx < 0) rises.
  return ref + Vec2(c * dx + s * dz, -s * dx + c * dz);
}

Planform::Planform(std::vector<PlanformStation> stations, double x_ref) : stations_(std::move(stations)), x_ref_(x_ref) {
  if (stations_.size() < 2) throw MeshError("cfd mesh: planform: needs at least 2 stations (root and tip)");
  if (stations_.front().y != 0)
    throw MeshError(fmt::format("cfd mesh: planform: first station at y = {} but the root must be at y = 0", stations_.front().y));
  for (std::size_t i = 0; i < stations_.size(); ++i) {
    if (!(stations_[i].chord > 0))
      throw MeshError(fmt::format("cfd mesh: planform: station {} has chord {} <= 0", i, stations_[i].chord));
    if (i > 0 && !(stations_[i].y > stations_[i - 1].y))
      throw MeshError(fmt::format("cfd mesh: planform: station {} at y = {} is not beyond station {}", i, stations_[i].y, i - 1));
    if (std::abs(stations_[i].sweep_deg) >= 80 || std::abs(stations_[i].dihedral_deg) >= 80)
      throw MeshError(fmt::format("cfd mesh: planform: station {}: |sweep| and |dihedral| must be below 80 deg", i));
  }
  // Reference line x(y) = int tan(sweep), z(y) = int tan(dihedral): Simpson on each interval
  // (the angles are linear in y, their tangents are not).
  x_offset_.assign(stations_.size(), 0.0);
  z_offset_.assign(stations_.size(), 0.0);
  for (std::size_t i = 1; i < stations_.size(); ++i) {
    const auto& a = stations_[i - 1];
    const auto& b = stations_[i];
    const int n = 64;
    double sx = 0, sz = 0;
    for (int k = 0; k <= n; ++k) {
      const double t = double(k) / n, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sx += w * std::tan(((1 - t) * a.sweep_deg + t * b.sweep_deg) * deg);
      sz += w * std::tan(((1 - t) * a.dihedral_deg + t * b.dihedral_deg) * deg);
    }
    const double h = (b.y - a.y) / (3.0 * n);
    x_offset_[i] = x_offset_[i - 1] + sx * h;
    z_offset_[i] = z_offset_[i - 1] + sz * h;
  }
}

PlanformStation Planform::interpolate(double y) const {
  if (y >= semi_span()) return stations_.back();
  std::size_t i = 1;
  while (stations_[i].y < y) ++i;
  const auto& a = stations_[i - 1];
  const auto& b = stations_[i];
  const double t = (y - a.y) / (b.y - a.y);
  auto lerp = [t](double u, double v) { return (1 - t) * u + t * v; };
  return {y, lerp(a.chord, b.chord), lerp(a.twist_deg, b.twist_deg), lerp(a.sweep_deg, b.sweep_deg),
          lerp(a.dihedral_deg, b.dihedral_deg)};
}

SectionFrame Planform::frame(double y) const {
  const double yc = std::clamp(y, 0.0, semi_span());
  const PlanformStation st = interpolate(yc);
  // Offsets of the reference line: integrate tan(angle) from the station below (Simpson, 16 panels).
  std::size_t i = 0;
  while (i + 1 < stations_.size() && stations_[i + 1].y <= yc) ++i;
  double x = x_offset_[i], z = z_offset_[i];
  if (i + 1 < stations_.size() && yc > stations_[i].y) {
    const int n = 16;
    double sx = 0, sz = 0;
    const double y0 = stations_[i].y;
    for (int k = 0; k <= n; ++k) {
      const PlanformStation p = interpolate(y0 + (yc - y0) * k / n);
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      sx += w * std::tan(p.sweep_deg * deg);
      sz += w * std::tan(p.dihedral_deg * deg);
    }
    x += sx * (yc - y0) / (3.0 * n);
    z += sz * (yc - y0) / (3.0 * n);
  }
  const double c0 = root_chord();
  // The reference line starts at the root's x_ref point: (x_ref c_root, 0).
  return SectionFrame{.y = y, .chord = st.chord, .twist = st.twist_deg * deg, .ref = Vec2(x_ref_ * c0 + x, z), .x_ref = x_ref_};
}

SpanLayers span_layers(double semi_span, int n_wing, double tip_clustering, int n_beyond, double y_end) {
  if (n_wing < 1) throw MeshError(fmt::format("cfd mesh: span layers: n_wing = {} must be >= 1", n_wing));
  if (tip_clustering < 0 || tip_clustering > 1)
    throw MeshError(fmt::format("cfd mesh: span layers: tip_clustering = {} not in [0, 1]", tip_clustering));
  SpanLayers out;
  for (int k = 0; k <= n_wing; ++k) {
    const double t = double(k) / n_wing;
    out.y.push_back(semi_span * ((1 - tip_clustering) * t + tip_clustering * std::sin(0.5 * std::numbers::pi * t)));
  }
  out.y.back() = semi_span;
  out.tip_layer = n_wing;
  if (n_beyond <= 0) return out;
  if (!(y_end > semi_span))
    throw MeshError(fmt::format("cfd mesh: span layers: end plane y = {} is not beyond the tip y = {}", y_end, semi_span));
  const double h0 = out.y[n_wing] - out.y[n_wing - 1], L = y_end - semi_span;
  // Growth ratio g with h0 (g + g^2 + ... + g^n) = L, by bisection (g = 1 if uniform spacing is enough).
  auto length = [&](double g) { double s = 0, h = h0; for (int k = 0; k < n_beyond; ++k) { h *= g; s += h; } return s; };
  double lo = 1.0, hi = 1.0;
  if (length(1.0) < L) {
    while (length(hi) < L) hi *= 2;
    for (int it = 0; it < 200; ++it) { const double mid = 0.5 * (lo + hi); (length(mid) < L ? lo : hi) = mid; }
  } else {
    lo = 0.0;  // the last wing spacing is already too large: shrink (g < 1)
    for (int it = 0; it < 200; ++it) { const double mid = 0.5 * (lo + hi); (length(mid) < L ? lo : hi) = mid; }
  }
  const double g = 0.5 * (lo + hi);
  double y = semi_span, h = h0;
  for (int k = 0; k < n_beyond; ++k) {
    h *= g;
    y += h;
    out.y.push_back(y);
  }
  out.y.back() = y_end;
  return out;
}

}  // namespace cfd::mesh
