// cont::settle: equilibrium / periodic / transient verdict on a sampled history (settle.hpp).
#include "cont/integrate/settle.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cont {

std::string_view to_string(SettleKind k) {
  switch (k) {
    case SettleKind::equilibrium: return "equilibrium";
    case SettleKind::periodic: return "periodic";
    case SettleKind::transient: return "transient";
  }
  return "?";
}

std::string_view to_string(Trend t) {
  switch (t) {
    case Trend::none: return "none";
    case Trend::growing: return "growing";
    case Trend::decaying: return "decaying";
    case Trend::irregular: return "irregular";
  }
  return "?";
}

namespace {

using Span = std::span<const double>;

/// Cubic through the four samples around [t_i, t_{i+1}] (fewer at the ends of a short record),
/// solved for p(s) = level by bisection; x_i < level ≤ x_{i+1}.
double crossing_time(Span t, Span x, std::size_t i, double level) {
  const std::size_t n = t.size();
  if (n < 4) {
    return t[i] + (level - x[i]) * (t[i + 1] - t[i]) / (x[i + 1] - x[i]);
  }
  std::size_t a = i >= 1 ? i - 1 : 0;
  if (a + 3 >= n) a = n - 4;
  const double* tt = &t[a];
  const double* xx = &x[a];
  auto p = [&](double s) {
    double sum = 0.0;
    for (int j = 0; j < 4; ++j) {
      double l = xx[j];
      for (int k = 0; k < 4; ++k)
        if (k != j) l *= (s - tt[k]) / (tt[j] - tt[k]);
      sum += l;
    }
    return sum - level;
  };
  double lo = t[i], hi = t[i + 1];
  double flo = x[i] - level;
  for (int it = 0; it < 100 && hi - lo > 1e-15 * std::max(1.0, std::abs(hi)); ++it) {
    const double mid = 0.5 * (lo + hi);
    const double fm = p(mid);
    if ((fm < 0) == (flo < 0)) {
      lo = mid;
      flo = fm;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

/// Extreme value at sample i refined by the quartic through samples i−2 … i+2 (error O(dt⁵) for
/// smooth signals; the parabola through i−1, i, i+1 near the ends of the record): the stationary
/// point of the interpolant between samples i−1 and i+1, found by Newton from the parabola's vertex.
double vertex(Span t, Span x, std::size_t i) {
  if (i == 0 || i + 1 >= t.size()) return x[i];
  const double ta = t[i - 1], tb = t[i], tc = t[i + 1];
  const double fab = (x[i] - x[i - 1]) / (tb - ta);
  const double fbc = (x[i + 1] - x[i]) / (tc - tb);
  const double fabc = (fbc - fab) / (tc - ta);
  if (fabc == 0.0) return x[i];
  double s = 0.5 * (ta + tb) - fab / (2.0 * fabc);
  if (!(s >= ta && s <= tc)) return x[i];
  const double parabola = x[i - 1] + fab * (s - ta) + fabc * (s - ta) * (s - tb);
  if (i < 2 || i + 2 >= t.size()) return parabola;
  // Quartic in the local variable σ = (t − t_i)/h: monomial coefficients from the 5×5 system.
  const double h = 0.5 * (tc - ta);
  Eigen::Matrix<double, 5, 5> V;
  Eigen::Matrix<double, 5, 1> rhs;
  for (int r = 0; r < 5; ++r) {
    const double sg = (t[i - 2 + r] - tb) / h;
    double pw = 1.0;
    for (int c = 0; c < 5; ++c, pw *= sg) V(r, c) = pw;
    rhs[r] = x[i - 2 + r];
  }
  const Eigen::Matrix<double, 5, 1> a = V.partialPivLu().solve(rhs);
  double sg = (s - tb) / h;
  const double lo = (ta - tb) / h, hi = (tc - tb) / h;
  for (int it = 0; it < 20; ++it) {
    const double d1 = a[1] + sg * (2 * a[2] + sg * (3 * a[3] + sg * 4 * a[4]));
    const double d2 = 2 * a[2] + sg * (6 * a[3] + sg * 12 * a[4]);
    if (d2 == 0.0) return parabola;
    const double step = d1 / d2;
    sg -= step;
    if (!(sg >= lo && sg <= hi)) return parabola;
    if (std::abs(step) < 1e-14) break;
  }
  return a[0] + sg * (a[1] + sg * (a[2] + sg * (a[3] + sg * a[4])));
}

/// Index range [lo, hi) of the samples with ta ≤ t ≤ tb.
std::pair<std::size_t, std::size_t> index_range(Span t, double ta, double tb) {
  const auto lo = std::lower_bound(t.begin(), t.end(), ta) - t.begin();
  const auto hi = std::upper_bound(t.begin(), t.end(), tb) - t.begin();
  return {static_cast<std::size_t>(lo), static_cast<std::size_t>(hi)};
}

struct Extremes {
  double min, max;
};

/// Refined extremes of the samples in [ta, tb].
Extremes extremes(Span t, Span x, double ta, double tb) {
  auto [lo, hi] = index_range(t, ta, tb);
  if (lo >= hi) {  // window between two samples
    lo = lo > 0 ? lo - 1 : 0;
    hi = std::min(t.size(), lo + 2);
  }
  std::size_t imax = lo, imin = lo;
  for (std::size_t k = lo; k < hi; ++k) {
    if (x[k] > x[imax]) imax = k;
    if (x[k] < x[imin]) imin = k;
  }
  return {std::min(x[imin], vertex(t, x, imin)), std::max(x[imax], vertex(t, x, imax))};
}

/// Linear interpolation of x at time s (t_0 ≤ s ≤ t_{n−1}).
double value_at(Span t, Span x, double s) {
  auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin());
  if (k == 0) return x[0];
  if (k >= t.size()) return x[t.size() - 1];
  const double w = (s - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - w) * x[k - 1] + w * x[k];
}

/// Time average of x over [ta, tb] (trapezoid rule, end pieces interpolated).
double mean_over(Span t, Span x, double ta, double tb) {
  if (!(tb > ta)) return value_at(t, x, ta);
  const auto [lo, hi] = index_range(t, ta, tb);
  double area = 0.0, tp = ta, xp = value_at(t, x, ta);
  for (std::size_t k = lo; k < hi; ++k) {
    area += 0.5 * (xp + x[k]) * (t[k] - tp);
    tp = t[k];
    xp = x[k];
  }
  area += 0.5 * (xp + value_at(t, x, tb)) * (tb - tp);
  return area / (tb - ta);
}

/// Upward crossings of `level`, counted only after the signal has been below level − h.
std::vector<double> crossings(Span t, Span x, double level, double h) {
  std::vector<double> c;
  bool armed = false;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    if (x[i] < level - h || (h == 0.0 && x[i] < level)) armed = true;
    if (armed && x[i] < level && x[i + 1] >= level) {
      c.push_back(crossing_time(t, x, i, level));
      armed = false;
    }
  }
  return c;
}

double spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  double mean = 0.0;
  for (double a : v) mean += a;
  mean /= static_cast<double>(v.size());
  return mean == 0.0 ? (*hi == *lo ? 0.0 : INFINITY) : (*hi - *lo) / std::abs(mean);
}

}  // namespace

Settled settle(Span t, Span x, const SettleOptions& opt) {
  if (t.size() != x.size()) throw std::invalid_argument("settle: t and x differ in length");
  const std::size_t n = t.size();
  Settled s;
  if (n < 8) {
    s.trend = Trend::irregular;
    return s;
  }
  const double t_first = t.front(), t_last = t.back(), span = t_last - t_first;
  double t_tail = t_last - opt.tail_fraction * span;
  if (index_range(t, t_tail, t_last).second - index_range(t, t_tail, t_last).first < 4) t_tail = t[n - 4];
  const Extremes tail = extremes(t, x, t_tail, t_last);
  const double tail_range = tail.max - tail.min;
  const double tail_mean = mean_over(t, x, t_tail, t_last);
  const auto [all_lo, all_hi] = std::minmax_element(x.begin(), x.end());
  const double reference = std::max(std::abs(tail_mean), *all_hi - *all_lo);
  if (!std::isfinite(tail_range)) {
    s.trend = Trend::irregular;
    return s;
  }
  if (tail_range <= std::max(opt.equilibrium_tolerance * reference, opt.absolute_tolerance)) {
    s.kind = SettleKind::equilibrium;
    s.min = tail.min;
    s.max = tail.max;
    s.mean = tail_mean;
    s.t_from = t_tail;
    s.t_to = t_last;
    return s;
  }

  const double h = opt.hysteresis * 0.5 * tail_range;
  std::vector<double> c = crossings(t, x, tail_mean, h);
  if (c.size() >= 2) {  // the level: mean over the last whole cycle (least biased by a trend)
    const std::size_t K = c.size() - 1;
    c = crossings(t, x, mean_over(t, x, c[K - 1], c[K]), h);
  }
  const int K = static_cast<int>(c.size()) - 1;

  struct Cycles {
    int g = 0, count = 0;
    std::vector<double> periods, amplitudes;  // newest first
    double min = INFINITY, max = -INFINITY;
    double from = 0, to = 0;
  };
  auto measure = [&](int g) {
    Cycles cy;
    cy.g = g;
    cy.count = std::min(opt.cycles, K / g);
    for (int j = 0; j < cy.count; ++j) {
      const double tb = c[K - j * g], ta = c[K - (j + 1) * g];
      const Extremes e = extremes(t, x, ta, tb);
      cy.periods.push_back(tb - ta);
      cy.amplitudes.push_back(e.max - e.min);
      cy.min = std::min(cy.min, e.min);
      cy.max = std::max(cy.max, e.max);
    }
    cy.to = c[K];
    cy.from = c[K - cy.count * g];
    return cy;
  };
  auto fill = [&](const Cycles& cy) {
    s.period = (cy.to - cy.from) / cy.count;
    s.min = cy.min;
    s.max = cy.max;
    s.mean = mean_over(t, x, cy.from, cy.to);
    s.cycles = cy.count;
    s.crossings_per_period = cy.g;
    s.period_change = spread(cy.periods);
    s.amplitude_change = spread(cy.amplitudes);
    s.t_from = cy.from;
    s.t_to = cy.to;
  };

  if (K < opt.min_cycles) {  // not enough cycles: which way is it going?
    const double t_prev = std::max(t_first, t_tail - (t_last - t_tail));
    const Extremes before = extremes(t, x, t_prev, t_tail);
    s.trend = tail_range > before.max - before.min ? Trend::growing : Trend::decaying;
    s.min = tail.min;
    s.max = tail.max;
    s.mean = tail_mean;
    s.t_from = t_tail;
    s.t_to = t_last;
    if (K >= 1) s.period = (c[K] - c[0]) / K;
    return s;
  }
  const Cycles simple = measure(1);
  for (int g = 1; g <= opt.max_crossings_per_period; ++g) {
    if (K / g < opt.min_cycles) break;
    const Cycles cy = g == 1 ? simple : measure(g);
    if (spread(cy.periods) <= opt.cycle_tolerance && spread(cy.amplitudes) <= opt.cycle_tolerance) {
      s.kind = SettleKind::periodic;
      fill(cy);
      return s;
    }
  }
  fill(simple);
  const double newest = simple.amplitudes.front(), oldest = simple.amplitudes.back();
  if (newest > oldest * (1 + opt.cycle_tolerance)) s.trend = Trend::growing;
  else if (newest < oldest * (1 - opt.cycle_tolerance)) s.trend = Trend::decaying;
  else s.trend = Trend::irregular;
  return s;
}

Settled combine(const std::vector<Settled>& parts) {
  Settled out;
  out.kind = SettleKind::equilibrium;
  bool any_growing = false, any_irregular = false, any_decaying = false, all_periodic = true;
  int n_periodic = 0;
  for (const Settled& p : parts) {
    if (p.kind == SettleKind::equilibrium) continue;
    if (p.kind == SettleKind::periodic) {
      ++n_periodic;
      if (!(out.period >= p.period)) out.period = p.period;
      out.cycles = out.cycles == 0 ? p.cycles : std::min(out.cycles, p.cycles);
      if (!(out.period_change >= p.period_change)) out.period_change = p.period_change;
      if (!(out.amplitude_change >= p.amplitude_change)) out.amplitude_change = p.amplitude_change;
      continue;
    }
    all_periodic = false;
    any_growing |= p.trend == Trend::growing;
    any_irregular |= p.trend == Trend::irregular;
    any_decaying |= p.trend == Trend::decaying;
  }
  if (!all_periodic) {
    out = Settled{};
    out.kind = SettleKind::transient;
    out.trend = any_growing ? Trend::growing
                : any_irregular ? Trend::irregular
                : any_decaying ? Trend::decaying
                               : Trend::irregular;
  } else if (n_periodic > 0) {
    out.kind = SettleKind::periodic;
  }
  return out;
}

}  // namespace cont
