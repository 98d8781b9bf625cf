#include "aerobif/campaigns/verify_branch_values.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "aerobif/input/input_error.hpp"

namespace aerobif::verify {
namespace {
using nlohmann::json;
constexpr int kOrbitSamplesPerInterval = 32;  ///< sampling of the collocation orbit for its extremes

/// Extremes of every name at a periodic-branch point of diagram.json (states, then monitors).
void extremes_of(const json& pt, const Context& c, cont::Vec& lo, cont::Vec& hi) {
  lo.resize(c.names.size());
  hi.resize(c.names.size());
  const cont::Vec mn = vec_of(pt.at("min")), mx = vec_of(pt.at("max"));
  for (int i = 0; i < c.names.n; ++i) {
    lo[i] = i < mn.size() ? mn[i] : kNaN;
    hi[i] = i < mx.size() ? mx[i] : kNaN;
  }
  for (int k = 0; k < c.names.n_mon; ++k) {
    const std::string& m = c.names.all[static_cast<std::size_t>(c.names.n + k)];
    const json mons = pt.value("monitors", json::object());
    lo[c.names.n + k] = mons.contains(m) ? num_of(mons[m].value("min", json())) : kNaN;
    hi[c.names.n + k] = mons.contains(m) ? num_of(mons[m].value("max", json())) : kNaN;
  }
}

/// Lagrange weights at p over points idx of ps.
std::vector<double> lagrange(const std::vector<double>& ps, const std::vector<int>& idx, double p) {
  std::vector<double> w(idx.size(), 1.0);
  for (std::size_t a = 0; a < idx.size(); ++a)
    for (std::size_t b = 0; b < idx.size(); ++b)
      if (a != b) w[a] *= (p - ps[static_cast<std::size_t>(idx[b])]) / (ps[static_cast<std::size_t>(idx[a])] - ps[static_cast<std::size_t>(idx[b])]);
  return w;
}

/// The widest stencil around the bracket [i, i+1] over which p is strictly monotone (no fold):
/// cubic i−1..i+2, else quadratic, else linear.
std::vector<int> stencil(const std::vector<double>& ps, int i) {
  const int K = static_cast<int>(ps.size());
  auto monotone = [&](int a, int b) {
    if (a < 0 || b >= K) return false;
    const double s = ps[static_cast<std::size_t>(a + 1)] - ps[static_cast<std::size_t>(a)];
    for (int k = a; k < b; ++k) {
      const double d = ps[static_cast<std::size_t>(k + 1)] - ps[static_cast<std::size_t>(k)];
      if (d == 0.0 || (d > 0) != (s > 0)) return false;
    }
    return true;
  };
  std::vector<int> idx;
  if (monotone(i - 1, i + 2)) idx = {i - 1, i, i + 1, i + 2};
  else if (monotone(i - 1, i + 1)) idx = {i - 1, i, i + 1};
  else if (monotone(i, i + 2)) idx = {i, i + 1, i + 2};
  else idx = {i, i + 1};
  return idx;
}

}  // namespace

double slowest_multiplier(const json& point) {
  if (!point.contains("multipliers_abs") || !point["multipliers_abs"].is_array()) return kNaN;
  std::vector<double> m;
  for (const json& x : point["multipliers_abs"])
    if (x.is_number()) m.push_back(x.get<double>());
  if (m.size() < 2) return kNaN;
  const auto trivial = std::min_element(m.begin(), m.end(), [](double a, double b) { return std::abs(a - 1) < std::abs(b - 1); });
  m.erase(trivial);
  return *std::max_element(m.begin(), m.end());
}

std::string stability_word(const BranchValues& v) {
  return !v.stability_known ? "unknown-stability" : v.stable ? "stable" : "unstable";
}
json stability_json(const BranchValues& v) { return v.stability_known ? json(v.stable) : json(nullptr); }

SampledOrbit sample_orbit(const cont::po::Orbit& o, const Context& c) {
  const cont::po::CollocationScheme cs(o.m);
  cont::Vec t;
  const cont::Mat S = cont::po::sample(o, cs, kOrbitSamplesPerInterval, &t);
  SampledOrbit out;
  out.samples.resize(c.names.size(), S.cols());
  out.samples.topRows(c.names.n) = S;
  cont::Vec mon;
  for (int k = 0; k < S.cols() && c.names.n_mon > 0; ++k) {
    c.model.monitors(S.col(k), c.params, mon);
    out.samples.col(k).tail(c.names.n_mon) = mon;
  }
  out.min = out.samples.rowwise().minCoeff();
  out.max = out.samples.rowwise().maxCoeff();
  out.t = t * o.T;
  // Mean over the period by the Gauss rule of the collocation.
  const cont::Mat G = cont::po::at_gauss_points(o, cs);
  out.mean = cont::Vec::Zero(o.n());
  for (int j = 0; j < o.intervals(); ++j)
    for (int i = 0; i < o.m; ++i) out.mean += o.h(j) * cs.w[i] * G.col(j * o.m + i);
  return out;
}

cont::po::Orbit orbit_of(const json& sp, int n, const std::string& where) {
  if (!sp.contains("orbit"))
    throw InputError(where, sp.value("label", "?"), "the run stored no orbit for this label (rerun the diagram with this version)");
  const json& o = sp["orbit"];
  cont::po::Orbit orbit;
  orbit.mesh = vec_of(o.at("mesh"));
  orbit.m = o.at("ncol").get<int>();
  orbit.T = o.at("period").get<double>();
  orbit.p = sp.at("p").get<double>();
  const json& nodes = o.at("nodes");
  orbit.U.resize(n, static_cast<int>(nodes.size()));
  for (std::size_t c = 0; c < nodes.size(); ++c) {
    if (static_cast<int>(nodes[c].size()) != n)
      throw InputError(where, sp.value("label", "?"), fmt::format("the saved orbit has {} states, the model {}", nodes[c].size(), n));
    orbit.U.col(static_cast<int>(c)) = vec_of(nodes[c]);
  }
  if (orbit.nodes() != orbit.intervals() * orbit.m + 1 || !orbit.U.allFinite())
    throw InputError(where, sp.value("label", "?"), "the saved orbit is inconsistent (mesh and nodes)");
  return orbit;
}

/// Intervals [k, k+1] of the points' p that contain p.
std::vector<int> brackets_of(const std::vector<double>& ps, double p) {
  std::vector<int> out;
  for (std::size_t k = 0; k + 1 < ps.size(); ++k) {
    const double a = ps[k], b = ps[k + 1];
    if (a == b) continue;
    if ((p - a) * (p - b) <= 0.0) out.push_back(static_cast<int>(k));
  }
  return out;
}

std::vector<double> p_list(const json& br) {
  std::vector<double> ps;
  for (const json& pt : br.at("points")) ps.push_back(num_of(pt.at("p")));
  return ps;
}

/// A point's `stable` entry: empty where it is null (the diagram could not tell) or missing.
std::optional<bool> stability_of(const json& pt) {
  const auto it = pt.find("stable");
  if (it == pt.end() || !it->is_boolean()) return std::nullopt;
  return it->get<bool>();
}

/// A periodic branch at p, interpolated in each bracket containing p; stable brackets first.
std::vector<BranchValues> interpolate_periodic(const json& br, const Context& c, double p) {
  const std::vector<double> ps = p_list(br);
  const json& pts = br.at("points");
  const std::vector<int> found = brackets_of(ps, p);
  std::vector<BranchValues> out;
  for (int i : found) {
    BranchValues v;
    v.branch = br.at("id").get<int>();
    v.p = p;
    v.source = "interpolated";
    v.brackets = static_cast<int>(found.size());
    v.bracket = {ps[static_cast<std::size_t>(i)], ps[static_cast<std::size_t>(i + 1)]};
    const json& a = pts[static_cast<std::size_t>(i)];
    const json& b = pts[static_cast<std::size_t>(i + 1)];
    const std::optional<bool> sa = stability_of(a), sb = stability_of(b);
    v.stability_known = sa && sb;
    v.stable = v.stability_known && *sa && *sb;
    v.stability_changes = v.stability_known && *sa != *sb;
    v.slowest = std::max(slowest_multiplier(a), slowest_multiplier(b));
    auto interp = [&](const std::vector<int>& idx, double& period, cont::Vec& lo, cont::Vec& hi) {
      const std::vector<double> w = lagrange(ps, idx, p);
      period = 0.0;
      lo = cont::Vec::Zero(c.names.size());
      hi = cont::Vec::Zero(c.names.size());
      for (std::size_t k = 0; k < idx.size(); ++k) {
        const json& pt = pts[static_cast<std::size_t>(idx[k])];
        cont::Vec l, h;
        extremes_of(pt, c, l, h);
        period += w[k] * num_of(pt.at("period"));
        lo += w[k] * l;
        hi += w[k] * h;
      }
    };
    const std::vector<int> idx = stencil(ps, i);
    interp(idx, v.period, v.min, v.max);
    v.interpolation = idx.size() == 4 ? "cubic" : idx.size() == 3 ? "quadratic" : "linear";
    interp({i, i + 1}, v.linear_period, v.linear_min, v.linear_max);
    out.push_back(std::move(v));
  }
  // Stable brackets first, then those whose stability changes inside, then unstable ones.
  auto rank = [](const BranchValues& x) { return x.stable ? 0 : x.stability_changes || !x.stability_known ? 1 : 2; };
  std::stable_sort(out.begin(), out.end(), [&](const BranchValues& x, const BranchValues& y) { return rank(x) < rank(y); });
  return out;
}

/// Every periodic branch of the run at p (for matching where a simulation went).
std::vector<BranchValues> periodic_candidates(const Context& c, double p) {
  std::vector<BranchValues> out;
  for (const json& br : c.doc.at("branches"))
    if (br.value("kind", "") == "periodic")
      for (BranchValues& v : interpolate_periodic(br, c, p)) out.push_back(std::move(v));
  return out;
}

/// Index of the name compared in summaries and matches: the run's measure, else the state that
/// varies most on the reference.
int measure_index(const Context& c, const cont::Vec& p2p) {
  for (int i = 0; i < c.names.size(); ++i)
    if (c.names.all[static_cast<std::size_t>(i)] == c.measure) return i;
  int k = 0;
  if (c.names.n > 0) p2p.head(c.names.n).maxCoeff(&k);
  return k;
}

}  // namespace aerobif::verify
