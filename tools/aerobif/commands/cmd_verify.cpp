// `aerobif verify`: see cmd_verify.hpp.
//
// Integration settings. BDF with the model's Jacobian (exact for the built-in and the expression
// models), rtol = 1e-10 and atol = 1e-12 by default: the check is meant to measure the continuation's
// discretisation error (collocation, 1e-5 and below at the default mesh), not the integrator's, so
// the integrator must be two or more orders more accurate over the whole run. BDF's global error
// grows about linearly with the number of periods; at rtol = 1e-10 over a few hundred periods the
// period and the amplitudes keep 1e-7 relative or better. atol = 1e-12 only matters for components
// passing through zero and is far below any amplitude worth comparing (state units: SI for the
// built-in models). Output: 200 samples per period, on which cont::settle refines extremes and
// crossings to ~1e-9.
#include "aerobif/commands/cmd_verify.hpp"
#include "aerobif/rundir/output_files.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <numbers>
#include <optional>

#include <cont/integrate/integrate.hpp>
#include <cont/integrate/settle.hpp>
#include <cont/po/collocation.hpp>
#include <cont/spectrum.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/input/input_check.hpp"
#include "aerobif/input/input_error.hpp"
#include "aerobif/model_adapters/model_registry.hpp"
#include "aerobif/input/plot_settings.hpp"
#include "aerobif/rundir/plotting.hpp"
#include "aerobif/rundir/progress.hpp"
#include "aerobif/rundir/run_directory_lock.hpp"
#include "aerobif/rundir/stop_signals.hpp"
#include "aerobif/version.hpp"

namespace aerobif {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kSamplesPerPeriod = 200;   ///< output samples per reference period
constexpr int kMaxPeriods = 10000;       ///< largest --periods (and 10 x it, --max-periods)
constexpr int kOrbitSamplesPerInterval = 32;  ///< sampling of the collocation orbit for its extremes
/// A periodic outcome is "the LCO of branch B" when its amplitude is within 1 % of B's at p.
constexpr double kMatchTolerance = 1e-2;
/// A run that has not settled is reported as near the LCO of branch B within 5 % of B's amplitude.
constexpr double kNearTolerance = 5e-2;
/// Among the LCOs matching a settled motion, a stable one this close is preferred (see nearest_lco).
constexpr double kStableMatch = 1e-3;
/// A run is over as "grows without bound" beyond this many times max(1, |u_eq|, the orbit's
/// amplitude) from the equilibrium, or when its integration fails out there: the HGW's beam and
/// stall terms blow up in finite time at a few hundred times its LCO amplitudes.
constexpr double kEscapeFactor = 100.0;
/// The verdict's opening where the diagram has `stable` null for the orbit.
constexpr const char* kUnknownStability =
    "the diagram leaves the orbit's stability unknown here (its Floquet multipliers are not accurate enough to tell)";
/// Step budget of the integrator: this many steps per shortest oscillation period of the diagram.
constexpr long kStepsPerPeriod = 5000;


json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double num_of(const json& j) { return j.is_number() ? j.get<double>() : kNaN; }
cont::Vec vec_of(const json& a) {
  cont::Vec v(static_cast<int>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<int>(i)] = num_of(a[i]);
  return v;
}


/// |a − b| / |b|, NaN when b is zero or either is not finite.
double rel_diff(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || b == 0.0) return kNaN;
  return std::abs(a - b) / std::abs(b);
}

std::string fmt_rel(double r) { return std::isfinite(r) ? fmt::format("{:.2e}", r) : std::string("-"); }

// ---- the run directory being verified ------------------------------------------------------------

/// Names of what is compared: the states, then the monitors.
struct Names {
  std::vector<std::string> all;
  int n = 0, n_mon = 0;
  int size() const { return static_cast<int>(all.size()); }
};

struct Context {
  std::string run_dir;
  fs::path diagram_path;
  json doc;
  CaseSpec spec;
  ModelInstance model;
  int free = 0;
  std::string pname;
  Names names;
  std::string measure;  ///< default_measure of the run when it is a state or monitor, else ""
  cont::Vec params;     ///< the model's parameters with the continuation parameter at the point
};

json read_json_file(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string(), "-", "no such file (not a run directory?)");
  check_input_file(path, path.string(), "-", kMaxRunFileBytes);
  std::ifstream in(path);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), "-", fmt::format("unreadable JSON: {}", e.what()));
  }
}

// ---- equilibria and eigenvalues ------------------------------------------------------------------

/// Damped Newton on f(u, p) = 0 from u; "" on success, else the reason.
std::string newton(const cont::System& sys, const cont::Vec& p, cont::Vec& u) {
  const int n = sys.dim();
  cont::Vec f(n), ft(n);
  cont::Mat J(n, n);
  sys.rhs(u, p, f);
  if (!f.allFinite()) return "f is not finite at the guess";
  if (f.lpNorm<Eigen::Infinity>() == 0.0) return "";
  for (int it = 1; it <= 50; ++it) {
    sys.jacobian(u, p, J);
    if (!J.allFinite()) return "the Jacobian is not finite";
    const Eigen::FullPivLU<cont::Mat> lu(J);
    if (!lu.isInvertible()) return "singular Jacobian";
    const cont::Vec du = lu.solve(-f);
    double lambda = 1.0;
    cont::Vec ut;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, lambda *= 0.5) {
      ut = u + lambda * du;
      sys.rhs(ut, p, ft);
      accepted = ft.allFinite() && ft.norm() <= (1.0 - 1e-4 * lambda) * f.norm() + 1e-300;
    }
    if (!accepted) {
      // At round-off level no decrease is possible: accept if the residual is already tiny.
      if (f.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, u.lpNorm<Eigen::Infinity>())) return "";
      return "no decrease of |f| along the Newton direction";
    }
    const double step = (ut - u).lpNorm<Eigen::Infinity>();
    u = ut;
    f = ft;
    if (step <= 1e-13 * std::max(1.0, u.lpNorm<Eigen::Infinity>()) || f.lpNorm<Eigen::Infinity>() == 0.0) return "";
    if (step <= 1e-10 * std::max(1.0, u.lpNorm<Eigen::Infinity>()) &&
        f.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, u.lpNorm<Eigen::Infinity>()))
      return "";
  }
  return "no convergence in 50 iterations";
}

/// The rightmost eigenvalue of ∂f/∂u at u and its eigenvector's real part (after rotating the
/// eigenvector so that its largest component is real), scaled to largest component 1.
struct Leading {
  cont::Complex lambda{0, 0};
  cont::Vec d;
  cont::CVec values;
  bool oscillatory = false;
  double t_ref = 1.0;      ///< reference period 2π/|Im λ| (or time constant 1/|λ| without oscillation)
  std::string t_ref_kind;  ///< "period" | "time_constant"
};

Leading leading_mode(const cont::Mat& J) {
  const cont::Spectrum s = cont::compute_spectrum(J, true);
  Leading L;
  L.values = s.values;
  L.lambda = s.values[0];
  cont::CVec v = s.vectors.col(0);
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  v *= std::conj(v[k]) / std::abs(v[k]);
  L.d = v.real();
  L.d /= L.d.lpNorm<Eigen::Infinity>();
  const double tiny = 1e-8 * s.scale;
  L.oscillatory = std::abs(L.lambda.imag()) > tiny;
  if (L.oscillatory) {
    L.t_ref = 2 * std::numbers::pi / std::abs(L.lambda.imag());
    L.t_ref_kind = "period";
  } else {
    L.t_ref_kind = "time_constant";
    L.t_ref = 1.0;
    for (int i = 0; i < s.values.size(); ++i)  // the first eigenvalue that sets a time scale
      if (std::abs(s.values[i]) > 1e-6 * s.scale) {
        const cont::Complex z = s.values[i];
        L.t_ref = std::abs(z.imag()) > tiny ? 2 * std::numbers::pi / std::abs(z.imag()) : 1.0 / std::abs(z);
        break;
      }
  }
  return L;
}

// ---- orbits and branch values --------------------------------------------------------------------

/// Values of a branch (or of an orbit) at p: period, extremes of every state and monitor.
/// The largest |Floquet multiplier| of an orbit other than the trivial one (the one nearest 1):
/// how slowly a nearby motion approaches (or leaves) it. NaN without multipliers.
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

struct BranchValues {
  int branch = 0;
  double p = kNaN;
  double period = kNaN;
  double slowest = kNaN;  ///< slowest_multiplier (interpolated: the larger of the two points')
  bool stable = false;
  /// False where the diagram leaves the stability open (`stable` null: the Floquet multipliers
  /// were not accurate enough to tell); `stable` is then false and means nothing.
  bool stability_known = true;
  /// Interpolated: the two branch points around p differ in stability, with no special point
  /// between them (a multiplier left the unit circle undetected): the stability at p is not known.
  bool stability_changes = false;
  cont::Vec min, max;  ///< per name (states, then monitors)
  std::string source;  ///< "orbit" (sampled collocation orbit) | "interpolated"
  std::string interpolation;  ///< linear | quadratic | cubic
  std::pair<double, double> bracket{kNaN, kNaN};
  int brackets = 0;    ///< how many intervals of the branch contain p
  double linear_period = kNaN;  ///< the linear interpolation, as a sensitivity estimate
  cont::Vec linear_min, linear_max;
  cont::Vec p2p() const { return max - min; }
};

/// "stable", "unstable" or, where the diagram could not tell, "unknown-stability" (as in "the ... LCO").
std::string stability_word(const BranchValues& v) {
  return !v.stability_known ? "unknown-stability" : v.stable ? "stable" : "unstable";
}
json stability_json(const BranchValues& v) { return v.stability_known ? json(v.stable) : json(nullptr); }

/// The stored orbit, sampled: extremes of states and monitors, the mean state, samples for plots.
struct SampledOrbit {
  cont::Vec min, max, mean;
  cont::Mat samples;  ///< (states + monitors) × K
  cont::Vec t;        ///< times of the samples (model time unit)
};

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

// ---- time integration ----------------------------------------------------------------------------

struct RunSetup {
  std::string name;   ///< on_orbit | inside | outside | perturbed_equilibrium
  std::string file;   ///< history file name in the output directory
  cont::Vec u0;
  std::string start;  ///< how u0 was made, for the report
};

struct RunOutput {
  RunSetup setup;
  cont::IntegrateStatus status = cont::IntegrateStatus::complete;
  std::string message;
  double t_reached = 0.0;
  double t_max = 0.0;  ///< longest run allowed
  cont::Vec u_final;
  cont::IntegrateStats stats;
  int chunks = 0, samples = 0;
  bool escaped = false;
  double t_escape = kNaN;
  bool interrupted = false;
  double wall = 0.0;
  std::vector<double> t;
  std::vector<std::vector<double>> x;  ///< per name
  std::vector<cont::Settled> settled;  ///< per name
  cont::Settled overall;               ///< combined over the states
  bool failed() const { return status != cont::IntegrateStatus::complete && !escaped; }
};

struct IntegrationPlan {
  double t_ref = 1.0;   ///< reference period
  int periods = 50, max_periods = 500;
  double rtol = 1e-10, atol = 1e-12;
  cont::SettleOptions settle;
  bool extend_when_decaying = true;  ///< false for equilibrium checks (decay is the answer)
  cont::Vec centre;     ///< escape test: |u − centre|∞ > bound ends the run as "grows"
  double bound = INFINITY;
  /// The shortest oscillation period of the diagram (2π/ω of its Hopf points, its LCO periods) or
  /// t_ref if shorter: the step budget is per such period, since a long-period orbit of a model
  /// with faster modes (the HGW's in-plane LCOs, 6–19 s, over its 1.5 s torsion) needs the steps
  /// of the fast motion.
  double t_fast = INFINITY;
  /// The period the run should settle to (the branch's), NaN when none is expected. A motion that
  /// repeats only over several such periods (a weakly damped mode at another frequency still
  /// beating with the LCO) has not settled on the branch's orbit: the run goes on.
  double expected_period = kNaN;
  /// The slowest nontrivial Floquet multiplier of the expected orbit and the state with the largest
  /// amplitude on it: a run approaching a weakly attracting LCO (|mu| near 1, as next to a Hopf
  /// point) changes its amplitude by only (1 - |mu|) x its remaining distance per period, so cycles
  /// repeating to cycle_tolerance do not yet mean it is there. Settled only when the remaining
  /// distance this implies, remaining_distance(), is below cycle_tolerance too.
  double slowest = kNaN;
  int main_state = -1;
};

/// Relative distance from the limit cycle implied by the amplitude change per period of the main
/// state and the slowest multiplier (monotone approach: change = (1 - |mu|) x distance); 0 when
/// not applicable (no multiplier, unstable orbit, not periodic).
double remaining_distance(const std::vector<cont::Settled>& settled, const IntegrationPlan& plan) {
  if (!(plan.slowest < 1) || plan.main_state < 0 || static_cast<std::size_t>(plan.main_state) >= settled.size()) return 0.0;
  const cont::Settled& s = settled[static_cast<std::size_t>(plan.main_state)];
  if (s.kind != cont::SettleKind::periodic || !std::isfinite(s.amplitude_change)) return 0.0;
  const double per_period = s.amplitude_change / std::max(1, s.cycles - 1);
  return per_period / std::max(1.0 - plan.slowest, 1e-4);
}

/// Quantities (states and monitors) whose settled period is a multiple (> 1.5 x) of `period`.
std::vector<int> slower_quantities(const std::vector<cont::Settled>& settled, double period) {
  std::vector<int> out;
  if (!(period > 0)) return out;
  for (std::size_t i = 0; i < settled.size(); ++i)
    if (settled[i].kind == cont::SettleKind::periodic && settled[i].period > 1.5 * period)
      out.push_back(static_cast<int>(i));
  return out;
}

void analyse(RunOutput& r, const Context& c, const IntegrationPlan& plan) {
  r.settled.clear();
  std::vector<cont::Settled> states;
  for (int i = 0; i < c.names.size(); ++i) {
    // Variations below the integrator's error scale (rtol·|x| + atol, with margin) are noise.
    const auto& x = r.x[static_cast<std::size_t>(i)];
    double big = 0.0;
    for (double v : x) big = std::max(big, std::abs(v));
    cont::SettleOptions so = plan.settle;
    so.absolute_tolerance = 100.0 * plan.atol + 10.0 * plan.rtol * big;
    r.settled.push_back(cont::settle(r.t, x, so));
    if (i < c.names.n) states.push_back(r.settled.back());
  }
  r.overall = cont::combine(states);
}

RunOutput integrate_run(const RunSetup& setup, const Context& c, const IntegrationPlan& plan,
                        const fs::path& dir, Progress& progress, const std::string& what) {
  RunOutput r;
  r.setup = setup;
  const int n = c.names.n, nm = c.names.n_mon;
  r.x.assign(static_cast<std::size_t>(c.names.size()), {});
  OutputFile csv(dir / setup.file);
  csv << 't';
  for (const auto& s : c.names.all) csv << ',' << s;
  csv << '\n';
  const double chunk = plan.periods * plan.t_ref;
  r.t_max = plan.max_periods * plan.t_ref;
  cont::IntegrateOptions io;
  io.rtol = plan.rtol;
  io.atol = plan.atol;
  io.method = cont::Method::bdf;
  io.dt_output = plan.t_ref / kSamplesPerPeriod;
  // Budget per chunk: 5000 internal steps per period (of the fastest oscillation of the diagram) is
  // ~3x what the HGW needs at rtol 1e-10 (up to 1300 steps/s) and ~10x what the test models need;
  // a run creeping towards a singularity stops in seconds instead of hours.
  const double t_step = std::min(plan.t_ref, plan.t_fast);
  io.max_steps = std::max<long>(100'000, static_cast<long>(std::ceil(kStepsPerPeriod * chunk / t_step)));
  cont::Vec mon, row(n + nm);
  bool skip_first = false;
  std::size_t unflushed = 0;
  fmt::memory_buffer line;
  const auto observer = [&](double t, cont::CVecRef u) {
    if (skip_first) {  // the first sample of a continuation chunk repeats the last one
      skip_first = false;
      return true;
    }
    row.head(n) = u;
    if (nm > 0) {
      c.model.monitors(u, c.params, mon);
      row.tail(nm) = mon;
    }
    line.clear();
    fmt::format_to(std::back_inserter(line), "{:.15g}", t);
    for (int i = 0; i < row.size(); ++i) fmt::format_to(std::back_inserter(line), ",{:.15g}", row[i]);
    line.push_back('\n');
    csv.stream().write(line.data(), static_cast<std::streamsize>(line.size()));
    if (++unflushed >= kSamplesPerPeriod) {
      csv.flush();
      unflushed = 0;
    }
    r.t.push_back(t);
    for (int i = 0; i < row.size(); ++i) r.x[static_cast<std::size_t>(i)].push_back(row[i]);
    ++r.samples;
    progress.update(fmt::format("verify {}: {} run, t = {:.6g} (up to {:.6g})", what, setup.name, t, r.t_max));
    if (plan.centre.size() == u.size() && (u - plan.centre).lpNorm<Eigen::Infinity>() > plan.bound) {
      r.escaped = true;
      r.t_escape = t;
      return false;
    }
    return !stop_requested();
  };
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0.0;
  cont::Vec u = setup.u0;
  for (;;) {
    io.t0 = t;
    io.t_end = std::min(t + chunk, r.t_max);
    skip_first = r.chunks > 0;
    const cont::IntegrateResult res = cont::integrate(*c.model.system, u, c.params, io, observer);
    ++r.chunks;
    r.stats.steps += res.stats.steps;
    r.stats.rhs_evals += res.stats.rhs_evals;
    r.stats.jacobian_evals += res.stats.jacobian_evals;
    r.stats.error_test_failures += res.stats.error_test_failures;
    r.stats.nonlinear_failures += res.stats.nonlinear_failures;
    r.t_reached = res.t_reached;
    r.u_final = res.u_final;
    r.status = res.status;
    r.message = res.message;
    if (!res.ok() && !r.escaped && plan.centre.size() == res.u_final.size() && res.u_final.allFinite() &&
        (res.u_final - plan.centre).lpNorm<Eigen::Infinity>() > plan.bound) {
      // The integrator gave up out there: the motion diverged (between two output samples).
      r.escaped = true;
      r.t_escape = res.t_reached;
    }
    if (!res.ok()) {
      r.interrupted = res.status == cont::IntegrateStatus::stopped && !r.escaped;
      if (r.interrupted) r.message = "interrupted";
      break;
    }
    analyse(r, c, plan);
    const bool slower = r.overall.kind == cont::SettleKind::periodic &&
                        !slower_quantities(r.settled, plan.expected_period).empty();
    const bool approaching = remaining_distance(r.settled, plan) > plan.settle.cycle_tolerance;
    if (r.overall.kind != cont::SettleKind::transient && !slower && !approaching) break;
    if (!plan.extend_when_decaying && r.overall.trend == cont::Trend::decaying) break;
    if (res.t_reached >= r.t_max * (1 - 1e-12)) break;
    t = res.t_reached;
    u = res.u_final;
  }
  csv.close();
  if (r.status != cont::IntegrateStatus::complete || r.settled.empty()) analyse(r, c, plan);  // what was computed
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// ---- what a run did ------------------------------------------------------------------------------

struct Nearest {
  BranchValues lco;
  double rel = kNaN;  ///< relative difference of the peak-to-peak amplitude of the measure
};

/// The LCO of the diagram at the run's parameter whose peak-to-peak amplitude of name mi is nearest
/// to `a`, if within `within` (relative). A stable one within kStableMatch is taken first: a settled
/// motion is an attractor, and at a fold of cycles (LPC) the stable and the unstable orbit meet.
std::optional<Nearest> nearest_lco(const Context& c, double a, int mi, double within) {
  std::optional<Nearest> best;
  auto key = [](const Nearest& x) { return std::pair{!(x.lco.stable && x.rel <= kStableMatch), x.rel}; };
  for (BranchValues& v : periodic_candidates(c, c.params[c.free])) {
    const double d = rel_diff(a, v.p2p()[mi]);
    if (!std::isfinite(d) || d > within) continue;
    Nearest cand{std::move(v), d};
    if (!best || key(cand) < key(*best)) best = std::move(cand);
  }
  return best;
}

/// Where a run went.
struct Outcome {
  std::string kind;  ///< equilibrium | other_equilibrium | periodic | grows | decays | irregular | failed
  std::string text;
  double period = kNaN;
  cont::Vec p2p;     ///< per name, over the settled window
  std::optional<BranchValues> match;  ///< periodic: the nearest LCO of the diagram at p
  double match_rel = kNaN;
  std::optional<Nearest> near;  ///< not settled: the LCO of the diagram it is closest to (within 5 %)
  double distance = kNaN;  ///< equilibrium: |u_end − u_eq|∞
};

Outcome classify(const RunOutput& r, const Context& c, const cont::Vec& u_eq, double eq_scale, double bound, int mi) {
  Outcome o;
  o.p2p.resize(c.names.size());
  for (int i = 0; i < c.names.size(); ++i) o.p2p[i] = r.settled[static_cast<std::size_t>(i)].max - r.settled[static_cast<std::size_t>(i)].min;
  const std::string& mname = c.names.all[static_cast<std::size_t>(mi)];
  const std::string tunit = c.model.kind == "user" ? "" : " s";
  if (r.escaped) {
    o.kind = "grows";
    o.text = fmt::format("grows without bound (left |u - u_eq| <= {:.3g} at t = {:.6g}{})", bound, r.t_escape, tunit);
    if (r.status != cont::IntegrateStatus::stopped && r.status != cont::IntegrateStatus::complete)
      o.text += fmt::format("; the integration stopped there ({}: {}, |u - u_eq| = {:.3g})", cont::to_string(r.status),
                            r.message, (r.u_final - u_eq).lpNorm<Eigen::Infinity>());
    return o;
  }
  if (r.failed()) {
    o.kind = "failed";
    o.text = fmt::format("integration stopped at t = {:.6g}{}: {}", r.t_reached, tunit, r.message);
    if (u_eq.size() == r.u_final.size() && r.u_final.allFinite())
      o.text += fmt::format(" (|u - u_eq| = {:.3g} there)", (r.u_final - u_eq).lpNorm<Eigen::Infinity>());
    return o;
  }
  switch (r.overall.kind) {
    case cont::SettleKind::equilibrium: {
      o.distance = u_eq.size() ? (r.u_final - u_eq).lpNorm<Eigen::Infinity>() : kNaN;
      const bool same = u_eq.size() && o.distance <= 1e-4 * eq_scale;
      o.kind = same ? "equilibrium" : "other_equilibrium";
      o.text = same ? fmt::format("settles to the equilibrium (|u - u_eq| = {:.2e} at t = {:.6g}{})", o.distance,
                                  r.t_reached, tunit)
                    : fmt::format("settles to another equilibrium, |u - u_eq| = {:.4g}", o.distance);
      return o;
    }
    case cont::SettleKind::periodic: {
      o.kind = "periodic";
      o.period = r.overall.period;
      o.text = fmt::format("periodic, period {:.8g}{}, peak-to-peak {} {:.6g}", o.period, tunit, mname, o.p2p[mi]);
      if (auto m = nearest_lco(c, o.p2p[mi], mi, kMatchTolerance)) {
        o.match = m->lco;
        o.match_rel = m->rel;
      }
      if (o.match)
        o.text += fmt::format(" - the {} LCO of branch {} at this {} ({:.6g}, rel. diff {})",
                              stability_word(*o.match), o.match->branch, c.pname, o.match->p2p()[mi],
                              fmt_rel(o.match_rel));
      return o;
    }
    case cont::SettleKind::transient: {
      o.kind = r.overall.trend == cont::Trend::growing ? "grows" : r.overall.trend == cont::Trend::decaying ? "decays" : "irregular";
      o.text = fmt::format("not settled at t = {:.6g}{} ({}; peak-to-peak {} {:.6g} at the end)", r.t_reached, tunit,
                           cont::to_string(r.overall.trend), mname, o.p2p[mi]);
      // Back within 1 % of the start's distance from the equilibrium over the last quarter of the
      // run: returning to it, whatever the beating of slowly decaying modes makes of the trend.
      if (u_eq.size() == c.names.n && !r.t.empty()) {
        const double start = (r.setup.u0 - u_eq).lpNorm<Eigen::Infinity>();
        const double t_from = r.t.front() + 0.75 * (r.t.back() - r.t.front());
        double tail = 0.0;
        for (int i = 0; i < c.names.n; ++i) {
          const auto& x = r.x[static_cast<std::size_t>(i)];
          for (std::size_t k = x.size(); k-- > 0 && r.t[k] >= t_from;) tail = std::max(tail, std::abs(x[k] - u_eq[i]));
        }
        o.distance = tail;
        if (start > 0 && tail <= 1e-2 * start) {
          o.kind = "decays";
          o.text = fmt::format("returning to the equilibrium: |u - u_eq| fell from {:.3g} at the start to {:.3g} over the "
                               "last quarter of the run (t = {:.6g}{}), not yet settled",
                               start, tail, r.t_reached, tunit);
          return o;
        }
      }
      // Where it is heading: a weakly damped mode can keep a run beating around an LCO for
      // thousands of periods.
      o.near = nearest_lco(c, o.p2p[mi], mi, kNearTolerance);
      if (o.near)
        o.text += fmt::format(" - near the {} LCO of branch {} at this {} ({:.6g}, rel. diff {}{})",
                              stability_word(o.near->lco), o.near->lco.branch, c.pname,
                              o.near->lco.p2p()[mi], fmt_rel(o.near->rel),
                              std::isfinite(r.overall.period)
                                  ? fmt::format("; period {:.8g}{} vs {:.8g}{}", r.overall.period, tunit, o.near->lco.period, tunit)
                                  : std::string());
      return o;
    }
  }
  return o;
}

json settled_json(const cont::Settled& s) {
  json j;
  j["kind"] = std::string(cont::to_string(s.kind));
  j["trend"] = s.kind == cont::SettleKind::transient ? json(std::string(cont::to_string(s.trend))) : json(nullptr);
  j["period"] = num(s.period);
  j["min"] = num(s.min);
  j["max"] = num(s.max);
  j["peak_to_peak"] = num(s.max - s.min);
  j["mean"] = num(s.mean);
  j["cycles"] = s.cycles;
  j["period_change"] = num(s.period_change);
  j["amplitude_change"] = num(s.amplitude_change);
  j["window"] = {num(s.t_from), num(s.t_to)};
  return j;
}

json run_json(const RunOutput& r, const Context& c, const Outcome& o) {
  json j;
  j["name"] = r.setup.name;
  j["history"] = r.setup.file;
  j["start"] = r.setup.start;
  j["u0"] = vec_json(r.setup.u0);
  json integ;
  integ["status"] = r.escaped ? "left_bound" : std::string(cont::to_string(r.status));
  integ["message"] = r.message;
  integ["t_reached"] = r.t_reached;
  integ["t_max"] = r.t_max;
  integ["chunks"] = r.chunks;
  integ["samples"] = r.samples;
  integ["steps"] = r.stats.steps;
  integ["rhs_evals"] = r.stats.rhs_evals;
  integ["jacobian_evals"] = r.stats.jacobian_evals;
  integ["error_test_failures"] = r.stats.error_test_failures;
  integ["nonlinear_failures"] = r.stats.nonlinear_failures;
  integ["wall_time_s"] = r.wall;
  j["integration"] = integ;
  j["final"] = {{"t", r.t_reached}, {"u", r.u_final.size() ? vec_json(r.u_final) : json::array()}};
  json s = json::object();
  s["kind"] = std::string(cont::to_string(r.overall.kind));
  s["trend"] = r.overall.kind == cont::SettleKind::transient ? json(std::string(cont::to_string(r.overall.trend))) : json(nullptr);
  s["period"] = num(r.overall.period);
  json per = json::object();
  for (int i = 0; i < c.names.size(); ++i) per[c.names.all[static_cast<std::size_t>(i)]] = settled_json(r.settled[static_cast<std::size_t>(i)]);
  s["quantities"] = per;
  j["settled"] = s;
  json oj;
  oj["kind"] = o.kind;
  oj["text"] = o.text;
  oj["period"] = num(o.period);
  if (std::isfinite(o.distance)) oj["distance_to_equilibrium"] = o.distance;
  if (o.match)
    oj["match"] = {{"branch", o.match->branch}, {"stable", stability_json(*o.match)}, {"period", num(o.match->period)},
                   {"relative_difference", num(o.match_rel)}};
  if (o.near)
    oj["near"] = {{"branch", o.near->lco.branch}, {"stable", stability_json(o.near->lco)}, {"period", num(o.near->lco.period)},
                  {"relative_difference", num(o.near->rel)}, {"simulated_period", num(r.overall.period)}};
  j["outcome"] = oj;
  return j;
}

// ---- growth rate from successive peaks -----------------------------------------------------------

struct Growth {
  bool ok = false;
  std::string method;  ///< "peaks" | "log-linear"
  std::string signal;  ///< the state whose deviation from u_eq is analysed
  double rate = kNaN;  ///< least-squares slope of ln(amplitude) over the linear window
  double spread = kNaN;  ///< (max − min) of the pairwise rates, over |λ|
  std::vector<std::pair<double, double>> peaks;  ///< (t, amplitude) used
  double window_lo = kNaN, window_hi = kNaN;     ///< amplitudes accepted as linear
};

/// Peaks of s = u_k − u_eq,k with amplitude in [lo, hi] (the linear regime), from the start; slope of
/// ln(peak) in t. Without oscillation, ln|s| over the samples in the same window.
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

// ---- comparison of a settled run with branch values ----------------------------------------------

struct Comparison {
  double period_rel = kNaN;
  cont::Vec p2p_rel;           ///< per name (NaN where the branch amplitude is zero)
  std::vector<std::string> excluded;  ///< per name: why it is not judged ("" = judged)
  bool period_judged = true;
  double max_rel = kNaN;       ///< over the period and every judged amplitude
  std::string worst;
  int n_excluded_interpolation = 0;
};

/// Relative uncertainty of an interpolated branch value: |chosen − linear| / |chosen| (0 when
/// the values come from a stored orbit, NaN when only the linear interpolation was possible).
double interpolation_uncertainty(const BranchValues& b, double chosen, double linear) {
  if (b.source != "interpolated") return 0.0;
  if (b.interpolation == "linear") return kNaN;
  return rel_diff(linear, chosen);
}

/// The settled run against branch values. Judged: the period and the amplitudes of at least 1e-6
/// of the largest state amplitude (smaller ones are at the noise level), whose interpolation
/// between branch points is known to better than `tolerance` (the check cannot be sharper than the
/// branch's own resolution at p).
Comparison compare(const RunOutput& r, const BranchValues& b, const Context& c, double tolerance) {
  Comparison cmp;
  cmp.period_rel = rel_diff(r.overall.period, b.period);
  const double pu = interpolation_uncertainty(b, b.period, b.linear_period);
  cmp.period_judged = !(pu > tolerance);
  const cont::Vec bp = b.p2p();
  const double state_scale = c.names.n > 0 ? bp.head(c.names.n).cwiseAbs().maxCoeff() : 0.0;
  cmp.p2p_rel = cont::Vec::Constant(c.names.size(), kNaN);
  cmp.excluded.assign(static_cast<std::size_t>(c.names.size()), "");
  cmp.max_rel = cmp.period_judged ? cmp.period_rel : 0.0;
  cmp.worst = "period";
  for (int i = 0; i < c.names.size(); ++i) {
    const cont::Settled& s = r.settled[static_cast<std::size_t>(i)];
    const double sim = s.max - s.min;
    cmp.p2p_rel[i] = rel_diff(sim, bp[i]);
    const bool big = i < c.names.n ? std::abs(bp[i]) >= 1e-6 * state_scale && std::abs(bp[i]) > 0
                                   : std::abs(bp[i]) > 1e-9 * std::max({std::abs(b.max[i]), std::abs(b.min[i]), 1e-300});
    const double u = b.source == "interpolated" ? interpolation_uncertainty(b, bp[i], b.linear_max[i] - b.linear_min[i]) : 0.0;
    std::string& why = cmp.excluded[static_cast<std::size_t>(i)];
    if (!big) why = "amplitude below 1e-6 of the largest";
    else if (!std::isfinite(cmp.p2p_rel[i])) why = "no value";
    else if (u > tolerance) {
      why = fmt::format("interpolation between branch points uncertain to {:.1e}", u);
      ++cmp.n_excluded_interpolation;
    }
    if (why.empty() && !(cmp.p2p_rel[i] <= cmp.max_rel)) {
      cmp.max_rel = cmp.p2p_rel[i];
      cmp.worst = c.names.all[static_cast<std::size_t>(i)];
    }
  }
  return cmp;
}

json branch_json(const BranchValues& b, const Context& c) {
  json j;
  j["branch"] = b.branch;
  j["source"] = b.source;
  j["p"] = b.p;
  j["period"] = num(b.period);
  j["stable"] = stability_json(b);
  json mn = json::object(), mx = json::object(), pp = json::object();
  for (int i = 0; i < c.names.size(); ++i) {
    const std::string& k = c.names.all[static_cast<std::size_t>(i)];
    mn[k] = num(b.min[i]);
    mx[k] = num(b.max[i]);
    pp[k] = num(b.max[i] - b.min[i]);
  }
  j["min"] = mn;
  j["max"] = mx;
  j["peak_to_peak"] = pp;
  if (b.source == "interpolated") {
    j["stability_changes_in_bracket"] = b.stability_changes;
    j["interpolation"] = b.interpolation;
    j["bracket"] = {b.bracket.first, b.bracket.second};
    j["brackets_found"] = b.brackets;
    json lin = json::object();
    lin["period"] = num(b.linear_period);
    json lpp = json::object();
    for (int i = 0; i < c.names.size(); ++i) lpp[c.names.all[static_cast<std::size_t>(i)]] = num(b.linear_max[i] - b.linear_min[i]);
    lin["peak_to_peak"] = lpp;
    j["linear_interpolation"] = lin;
    json unc = json::object();
    unc["period"] = num(interpolation_uncertainty(b, b.period, b.linear_period));
    for (int i = 0; i < c.names.size(); ++i)
      unc[c.names.all[static_cast<std::size_t>(i)]] =
          num(interpolation_uncertainty(b, b.max[i] - b.min[i], b.linear_max[i] - b.linear_min[i]));
    j["interpolation_uncertainty"] = unc;  // |chosen − linear| / |chosen|
  }
  return j;
}

json comparison_json(const Comparison& cmp, const Context& c) {
  json j;
  j["period"] = num(cmp.period_rel);
  json pp = json::object(), excluded = json::object();
  for (int i = 0; i < c.names.size(); ++i) {
    const std::string& k = c.names.all[static_cast<std::size_t>(i)];
    pp[k] = num(cmp.p2p_rel[i]);
    if (!cmp.excluded[static_cast<std::size_t>(i)].empty()) excluded[k] = cmp.excluded[static_cast<std::size_t>(i)];
  }
  if (!cmp.period_judged) excluded["period"] = "interpolation between branch points uncertain";
  j["peak_to_peak"] = pp;
  j["not_judged"] = excluded;
  j["max"] = num(cmp.max_rel);
  j["worst"] = cmp.worst;
  return j;
}

/// The two states that vary most on `p2p` (in state order), for the phase portrait.
json phase_states(const Context& c, const cont::Vec& p2p) {
  if (c.names.n < 2) return json::array();
  std::vector<int> order(static_cast<std::size_t>(c.names.n));
  for (int i = 0; i < c.names.n; ++i) order[static_cast<std::size_t>(i)] = i;
  auto amp = [&](int i) { return std::isfinite(p2p[i]) ? p2p[i] : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return amp(a) > amp(b); });
  const int a = std::min(order[0], order[1]), b = std::max(order[0], order[1]);
  return {c.names.all[static_cast<std::size_t>(a)], c.names.all[static_cast<std::size_t>(b)]};
}

void write_orbit_csv(const fs::path& file, const SampledOrbit& so, const Context& c) {
  std::ostringstream out;
  out << 't';
  for (const auto& s : c.names.all) out << ',' << s;
  out << '\n';
  for (int k = 0; k < so.samples.cols(); ++k) {
    out << fmt::format("{:.15g}", so.t[k]);
    for (int i = 0; i < so.samples.rows(); ++i) out << fmt::format(",{:.15g}", so.samples(i, k));
    out << '\n';
  }
  write_atomically(file, out.str());
}

/// "b = 2.5" with the unit when there is one.
std::string param_text(const Context& c, double p) {
  const std::string u = c.model.unit_of(c.pname);
  return fmt::format("{} = {:.10g}{}", c.pname, p, u == "-" ? "" : " " + u);
}

void print_comparison_table(const RunOutput& r, const BranchValues& b, const Comparison& cmp, const Context& c,
                            const std::string& branch_head) {
  std::size_t w = 6;
  for (const auto& s : c.names.all) w = std::max(w, s.size());
  fmt::print("  {:<{}}  {:>15} {:>15} {:>10}\n", "", w + 12, branch_head, "simulated", "rel. diff");
  fmt::print("  {:<{}}  {:>15.10g} {:>15.10g} {:>10}{}\n", "period", w + 12, b.period, r.overall.period, fmt_rel(cmp.period_rel),
             cmp.period_judged ? "" : " *");
  const cont::Vec bp = b.p2p();
  for (int i = 0; i < c.names.size(); ++i) {
    const cont::Settled& s = r.settled[static_cast<std::size_t>(i)];
    const std::string unit = c.model.unit_of(c.names.all[static_cast<std::size_t>(i)]);
    const std::string& why = cmp.excluded[static_cast<std::size_t>(i)];
    fmt::print("  {:<{}}  {:>15.8g} {:>15.8g} {:>10}{}\n",
               c.names.all[static_cast<std::size_t>(i)] + (unit == "-" ? " (p2p)" : " (p2p, " + unit + ")"), w + 12, bp[i],
               s.max - s.min, fmt_rel(cmp.p2p_rel[i]), why.empty() ? "" : " * " + why);
  }
  if (!cmp.period_judged) fmt::print("  * period not judged: interpolation between branch points uncertain\n");
}

double parse_number(const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError(key, text, "expected a number");
}

}  // namespace

int run_verify(const VerifyOptions& opt) {
  // ---- inputs (nothing is written before all of them are known to be sound) ----
  if (opt.solver == "cfd")
    throw InputError("--solver", "cfd", "the CFD solver is not available yet (use --solver rom)");
  if (opt.solver != "rom") throw InputError("--solver", opt.solver, "unknown solver (rom | cfd)");
  // Runs are sampled kSamplesPerPeriod times a period into history.csv: the bounds keep a run a
  // time integration (at most 2e7 samples), and 10 x --periods inside int.
  if (opt.periods < 1) throw InputError("--periods", std::to_string(opt.periods), "must be at least 1");
  if (opt.periods > kMaxPeriods)
    throw InputError("--periods", std::to_string(opt.periods),
                     fmt::format("must be at most {} (each period is sampled {} times)", kMaxPeriods, kSamplesPerPeriod));
  if (opt.max_periods < 0) throw InputError("--max-periods", std::to_string(opt.max_periods), "must be at least 1");
  if (opt.max_periods > 10 * kMaxPeriods)
    throw InputError("--max-periods", std::to_string(opt.max_periods),
                     fmt::format("must be at most {} (each period is sampled {} times)", 10 * kMaxPeriods,
                                 kSamplesPerPeriod));
  const int max_periods = opt.max_periods > 0 ? opt.max_periods : 10 * opt.periods;
  if (max_periods < opt.periods)
    throw InputError("--max-periods", std::to_string(opt.max_periods), "must be at least --periods");
  if (!(opt.epsilon > 0 && opt.epsilon < 1)) throw InputError("--epsilon", fmt::format("{}", opt.epsilon), "must lie in (0, 1)");
  if (!(opt.perturb > 0 && opt.perturb < 1)) throw InputError("--perturb", fmt::format("{}", opt.perturb), "must lie in (0, 1)");
  if (!(opt.tolerance > 0 && opt.tolerance < 1))
    throw InputError("--tolerance", fmt::format("{}", opt.tolerance), "must lie in (0, 1)");
  if (!(opt.rtol >= 1e-14 && opt.rtol <= 0.1)) throw InputError("--rtol", fmt::format("{}", opt.rtol), "must lie in [1e-14, 0.1]");
  if (!(opt.atol > 0 && std::isfinite(opt.atol))) throw InputError("--atol", fmt::format("{}", opt.atol), "must be a finite number > 0");
  const bool by_branch = opt.branch != 0 || !opt.p.empty();
  if (by_branch && (opt.branch == 0 || opt.p.empty()))
    throw InputError(opt.branch == 0 ? "--branch" : "--p", "-",
                     opt.branch == 0 ? "missing: give --branch ID with --p" : "missing: give --p VALUE with --branch");

  Context c;
  std::string label;
  if (by_branch) {
    c.run_dir = opt.point;
    while (c.run_dir.size() > 1 && c.run_dir.back() == '/') c.run_dir.pop_back();
  } else {
    const auto slash = opt.point.find_last_of('/');
    if (fs::is_directory(opt.point) && fs::exists(fs::path(opt.point) / "diagram.json"))
      throw InputError(opt.point, "LABEL", "missing: give RUN_DIR/LABEL (see aerobif list RUN_DIR) or RUN_DIR --branch ID --p VALUE");
    if (slash == std::string::npos || slash + 1 == opt.point.size())
      throw InputError(opt.point, "LABEL", "expected RUN_DIR/LABEL, e.g. runs/bru/UZ2");
    c.run_dir = opt.point.substr(0, slash);
    label = opt.point.substr(slash + 1);
  }
  c.diagram_path = fs::path(c.run_dir) / "diagram.json";
  c.doc = read_json_file(c.diagram_path);
  const fs::path manifest = fs::path(c.run_dir) / "manifest.toml";
  if (!fs::exists(manifest)) throw InputError(manifest.string(), "-", "no such file (the run directory has no resolved case)");
  c.spec = read_case_file(manifest.string());
  c.model = make_model(c.spec);
  const std::string where = c.diagram_path.string();
  try {
    c.pname = c.doc.at("parameter").get<std::string>();
    c.free = c.model.param_index(c.pname);
    if (c.free < 0) throw InputError(where, "parameter", fmt::format("'{}' is not a parameter of the manifest's model", c.pname));
    if (c.doc.at("states").get<std::vector<std::string>>() != c.model.state_names)
      throw InputError(where, "states", "do not match the states of the manifest's model");
    c.names.all = c.model.state_names;
    for (const auto& m : c.model.monitor_names) c.names.all.push_back(m);
    c.names.n = static_cast<int>(c.model.state_names.size());
    c.names.n_mon = static_cast<int>(c.model.monitor_names.size());
    const std::string dm = c.doc.value("default_measure", "");
    c.measure = std::find(c.names.all.begin(), c.names.all.end(), dm) != c.names.all.end() ? dm : "";
  } catch (const json::exception& e) {
    throw InputError(where, "-", fmt::format("unexpected content: {}", e.what()));
  }
  const int n = c.names.n;

  // ---- the point ----
  // orbit_unknown: a label whose stability the diagram leaves open; started inside and outside as
  // an unstable one, the simulation then tells which it is.
  enum class Mode { orbit, orbit_unstable, orbit_unknown, equilibrium, branch_periodic } mode = Mode::equilibrium;
  const json* branch = nullptr;
  const json* special = nullptr;
  double p = kNaN;
  std::string what;  ///< "UZ2" or "branch 2 at b = 2.3"
  std::optional<cont::po::Orbit> orbit;
  cont::Vec u_guess;  ///< equilibrium guess at p
  std::vector<BranchValues> interpolated;
  try {
    const json& branches = c.doc.at("branches");
    if (!by_branch) {
      std::vector<std::string> known;
      for (const json& br : branches)
        for (const json& sp : br.at("special")) {
          known.push_back(sp.value("label", ""));
          if (!special && sp.value("label", "") == label) {
            special = &sp;
            branch = &br;
          }
        }
      if (!special) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(where, label, fmt::format("no such label (labels: {})", list.empty() ? "none" : list));
      }
      p = special->at("p").get<double>();
      what = label;
      if (branch->value("kind", "equilibrium") == "periodic") {
        orbit = orbit_of(*special, n, where);
        const std::optional<bool> st = stability_of(*special);
        mode = !st ? Mode::orbit_unknown : *st ? Mode::orbit : Mode::orbit_unstable;
      } else {
        u_guess = vec_of(special->at("u"));
        mode = Mode::equilibrium;
      }
    } else {
      for (const json& br : branches)
        if (br.at("id").get<int>() == opt.branch) branch = &br;
      if (!branch) {
        std::string ids;
        for (const json& br : branches) ids += (ids.empty() ? "" : ", ") + std::to_string(br.at("id").get<int>());
        throw InputError(where, "--branch", fmt::format("no branch {} (branches: {})", opt.branch, ids));
      }
      p = parse_number("--p", opt.p);
      const std::vector<double> ps = p_list(*branch);
      const std::vector<int> found = brackets_of(ps, p);
      if (found.empty()) {
        const auto [lo, hi] = std::minmax_element(ps.begin(), ps.end());
        throw InputError(where, "--p",
                         ps.empty() ? fmt::format("branch {} has no points", opt.branch)
                                    : fmt::format("{} = {} lies outside branch {} ({} from {:.10g} to {:.10g})", c.pname,
                                                  opt.p, opt.branch, c.pname, *lo, *hi));
      }
      what = fmt::format("branch {} at {} = {}", opt.branch, c.pname, opt.p);
      const json& pts = branch->at("points");
      if (branch->value("kind", "equilibrium") == "periodic") {
        mode = Mode::branch_periodic;
        // The equilibrium at p: Newton from the nearest point of the equilibrium branch the LCO
        // branch comes from (its HB), else of any equilibrium branch, else zeros.
        const std::string from = branch->value("from", "");
        const json* eq_branch = nullptr;
        for (const json& br : branches)
          if (br.value("kind", "") != "periodic")
            for (const json& sp : br.at("special"))
              if (sp.value("label", "") == from) eq_branch = &br;
        double best = INFINITY;
        for (const json& br : branches) {
          if (br.value("kind", "") == "periodic" || (eq_branch && &br != eq_branch)) continue;
          for (const json& pt : br.at("points"))
            if (std::abs(num_of(pt.at("p")) - p) < best) {
              best = std::abs(num_of(pt.at("p")) - p);
              u_guess = vec_of(pt.at("u"));
            }
        }
        if (u_guess.size() != n) u_guess = cont::Vec::Zero(n);
      } else {
        mode = Mode::equilibrium;
        const int i = found.front();
        const double a = ps[static_cast<std::size_t>(i)], b = ps[static_cast<std::size_t>(i + 1)];
        const double s = (p - a) / (b - a);
        const cont::Vec ua = vec_of(pts[static_cast<std::size_t>(i)].at("u"));
        const cont::Vec ub = vec_of(pts[static_cast<std::size_t>(i + 1)].at("u"));
        if (ua.size() != n || ub.size() != n)
          throw InputError(where, "--p", fmt::format("the branch points around {} = {} have {} and {} states, the model {}",
                                                     c.pname, opt.p, ua.size(), ub.size(), n));
        u_guess = (1 - s) * ua + s * ub;
      }
    }
  } catch (const json::exception& e) {
    throw InputError(where, "-", fmt::format("unexpected content: {}", e.what()));
  }
  c.params = c.model.params;
  c.params[c.free] = p;
  if (const std::string bad = c.model.check_params(c.params); !bad.empty())
    throw InputError(manifest.string(), "model.parameters", bad);
  if (mode == Mode::branch_periodic) interpolated = interpolate_periodic(*branch, c, p);

  // The equilibrium at p.
  cont::Vec u_eq;
  std::string eq_note;
  std::optional<SampledOrbit> sampled;
  if (orbit) sampled = sample_orbit(*orbit, c);
  {
    cont::Vec u = u_guess.size() == n ? u_guess : sampled ? sampled->mean : cont::Vec::Zero(n);
    const std::string why = newton(*c.model.system, c.params, u);
    if (why.empty()) u_eq = u;
    else if (mode == Mode::equilibrium || mode == Mode::branch_periodic)
      throw InputError(where, by_branch ? "--p" : label, fmt::format("no equilibrium found by Newton at {}: {}", param_text(c, p), why));
    else
      eq_note = fmt::format("no equilibrium found by Newton from the orbit mean ({}): the mean is used as centre", why);
    if (!why.empty()) u_eq = sampled->mean;
  }
  const double eq_scale = std::max(1.0, u_eq.lpNorm<Eigen::Infinity>());

  // ---- the plan ----
  IntegrationPlan plan;
  plan.periods = opt.periods;
  plan.max_periods = max_periods;
  plan.rtol = opt.rtol;
  plan.atol = opt.atol;
  plan.settle.cycle_tolerance = std::min(1e-3, opt.tolerance / 10.0);
  // Every state and monitor is judged, and a small one (a high in-plane mode of the HGW) can be
  // dominated by a harmonic that crosses its mean 5 or more times per period of the LCO.
  plan.settle.max_crossings_per_period = 12;
  plan.centre = u_eq;
  // The fastest oscillation of the diagram: its Hopf frequencies and LCO periods.
  for (const json& br : c.doc.at("branches")) {
    for (const json& sp : br.at("special"))
      if (sp.value("type", "") == "HB" && num_of(sp.value("omega", json())) > 0)
        plan.t_fast = std::min(plan.t_fast, 2 * std::numbers::pi / num_of(sp["omega"]));
    if (br.value("kind", "") == "periodic")
      for (const json& pt : br.at("points"))
        if (num_of(pt.value("period", json())) > 0) plan.t_fast = std::min(plan.t_fast, num_of(pt["period"]));
  }
  std::vector<RunSetup> setups;
  std::optional<Leading> lead;
  double delta = kNaN;
  int growth_periods = 0;  ///< periods added to the longest run for the growth from the perturbed equilibrium
  BranchValues reference;  // what the (single) run is compared with
  if (orbit) {
    plan.t_ref = orbit->T;
    reference.branch = branch->at("id").get<int>();
    reference.p = p;
    reference.period = orbit->T;
    reference.stability_known = stability_of(*special).has_value();
    reference.stable = stability_of(*special).value_or(false);
    reference.min = sampled->min;
    reference.max = sampled->max;
    reference.source = "orbit";
    const cont::Vec u_orb = orbit->U.col(0);
    if (mode == Mode::orbit) {
      plan.expected_period = orbit->T;
      reference.slowest = slowest_multiplier(*special);
      plan.slowest = reference.slowest;
      reference.p2p().head(n).cwiseAbs().maxCoeff(&plan.main_state);
      setups.push_back({"on_orbit", "history.csv", u_orb, "u(0) of the collocation orbit"});
    } else {
      setups.push_back({"inside", "history-inside.csv", u_eq + (1 - opt.epsilon) * (u_orb - u_eq),
                        fmt::format("u_eq + (1 - {:g})(u_orbit(0) - u_eq)", opt.epsilon)});
      setups.push_back({"outside", "history-outside.csv", u_eq + (1 + opt.epsilon) * (u_orb - u_eq),
                        fmt::format("u_eq + (1 + {:g})(u_orbit(0) - u_eq)", opt.epsilon)});
    }
    const double amp = reference.p2p().head(n).cwiseAbs().maxCoeff();
    plan.bound = kEscapeFactor * std::max(eq_scale, amp);
  } else {
    cont::Mat J(n, n);
    c.model.system->jacobian(u_eq, c.params, J);
    if (const std::string bad = jacobian_not_finite(J, u_eq, c.model.state_names); !bad.empty())
      throw InputError(manifest.string(), by_branch ? "--p" : label, bad);
    lead = leading_mode(J);
    delta = opt.perturb * eq_scale;
    setups.push_back({"perturbed_equilibrium", "history.csv", u_eq + delta * lead->d,
                      fmt::format("u_eq + {:.3g} d (d: real part of the eigenvector of the rightmost eigenvalue, max |d_i| = 1)", delta)});
    if (mode == Mode::branch_periodic) {
      reference = interpolated.front();
      plan.t_ref = reference.period;
      plan.expected_period = reference.period;
      if (reference.stable) {
        plan.slowest = reference.slowest;
        reference.p2p().head(n).cwiseAbs().maxCoeff(&plan.main_state);
      }
      plan.bound = kEscapeFactor * std::max(eq_scale, reference.p2p().head(n).cwiseAbs().maxCoeff());
      // From delta the oscillation needs ln(A/delta)/Re(lambda) to grow to the LCO's amplitude A
      // before it can settle at all: near a Hopf point (small Re lambda) far more than 10 x --periods.
      // Added to the default longest run (an explicit --max-periods is kept), at most 10 x that.
      const double amp = 0.5 * reference.p2p().head(n).cwiseAbs().maxCoeff();
      const double re = lead->lambda.real();
      if (opt.max_periods == 0 && re > 0 && amp > delta && plan.t_ref > 0 && std::isfinite(plan.t_ref)) {
        const double growth = std::log(amp / delta) / re / plan.t_ref;
        growth_periods = static_cast<int>(std::min(std::ceil(growth), 10.0 * max_periods));
        plan.max_periods = max_periods + growth_periods;
      }
    } else {
      plan.t_ref = lead->t_ref;
      plan.extend_when_decaying = false;
      plan.bound = kEscapeFactor * eq_scale;
    }
  }
  if (!(plan.t_ref > 0) || !std::isfinite(plan.t_ref))
    throw InputError(where, by_branch ? "--p" : label, "no usable time scale (period) at this point");

  // ---- run ----
  const fs::path dir = !opt.out_dir.empty() ? fs::path(opt.out_dir)
                       : by_branch          ? fs::path(c.run_dir) / fmt::format("verify-b{}-p{}", opt.branch, opt.p)
                                            : fs::path(c.run_dir) / ("verify-" + label);
  // verify.json is written once, at the end: while it is absent the run is going or was killed.
  const RunDirectoryLock lock(dir, {{"history.csv", "history-inside.csv", "history-outside.csv", "orbit.csv",
                                     "verify.json", "verify.png", "verify.svg"}, {}},
                              opt.force, "--out", joined_command(opt.argv));
  if (sampled) write_orbit_csv(dir / "orbit.csv", *sampled, c);

  Progress progress(opt.quiet);
  const StopSignals stop_signals;  // Ctrl-C, SIGTERM, SIGHUP: stop at the next sample, "partial"
  std::vector<RunOutput> runs;
  for (const RunSetup& s : setups) {
    runs.push_back(integrate_run(s, c, plan, dir, progress, what));
    if (stop_requested()) break;
  }
  progress.finish();

  // ---- analysis ----
  std::vector<std::string> warnings;
  if (!eq_note.empty()) warnings.push_back(eq_note);
  bool complete = runs.size() == setups.size();
  for (const RunOutput& r : runs)
    if (r.failed()) {
      complete = false;
      warnings.push_back(fmt::format("{} run: integration stopped early at t = {:.10g} ({}): {}", r.setup.name, r.t_reached,
                                     cont::to_string(r.status), r.message));
    }
  // What the summaries and the phase portrait look at: the branch's amplitudes, else the run's.
  cont::Vec ref_p2p = cont::Vec::Zero(c.names.size());
  if (orbit || mode == Mode::branch_periodic) ref_p2p = reference.p2p();
  else if (!runs.empty())
    for (int i = 0; i < c.names.size(); ++i)
      ref_p2p[i] = runs[0].settled[static_cast<std::size_t>(i)].max - runs[0].settled[static_cast<std::size_t>(i)].min;
  const int mi = measure_index(c, ref_p2p);
  const std::string& mname = c.names.all[static_cast<std::size_t>(mi)];
  std::vector<Outcome> outcomes;
  for (const RunOutput& r : runs) outcomes.push_back(classify(r, c, u_eq, eq_scale, plan.bound, mi));
  const std::string tunit = c.model.kind == "user" ? "-" : "s";
  const std::string tu = tunit == "-" ? "" : " s";

  json doc;
  doc["run_dir"] = c.run_dir;
  doc["point"] = by_branch ? json{{"branch", opt.branch}, {"p", p}} : json(label);
  doc["label"] = by_branch ? json(nullptr) : json(label);
  doc["type"] = special ? json(special->value("type", "")) : json(nullptr);
  doc["branch"] = branch->at("id").get<int>();
  doc["branch_kind"] = branch->value("kind", "equilibrium");
  doc["parameter"] = c.pname;
  doc["p"] = p;
  doc["solver"] = opt.solver;
  doc["mode"] = mode == Mode::orbit ? "orbit" : mode == Mode::orbit_unstable ? "orbit_unstable"
              : mode == Mode::orbit_unknown ? "orbit_unknown_stability"
              : mode == Mode::equilibrium ? "equilibrium" : "branch_periodic";
  doc["states"] = c.model.state_names;
  doc["monitors"] = c.model.monitor_names;
  json units = json::object();
  units["t"] = tunit;
  units[c.pname] = c.model.unit_of(c.pname);
  for (const auto& s : c.names.all) units[s] = c.model.unit_of(s);
  doc["units"] = units;
  json params = json::object();
  for (std::size_t i = 0; i < c.model.param_names.size(); ++i) params[c.model.param_names[i]] = c.params[static_cast<int>(i)];
  doc["parameters"] = params;
  doc["default_measure"] = c.doc.value("default_measure", "");
  doc["measure"] = mname;
  doc["plot_units"] = c.doc.value("plot_units", "si");
  json inputs;
  inputs["periods"] = opt.periods;
  inputs["max_periods"] = plan.max_periods;
  if (growth_periods > 0) inputs["growth_periods"] = growth_periods;
  inputs["epsilon"] = opt.epsilon;
  inputs["perturb"] = opt.perturb;
  inputs["tolerance"] = opt.tolerance;
  inputs["command"] = opt.argv;
  doc["inputs"] = inputs;
  json integ;
  integ["method"] = "bdf";
  integ["jacobian"] = c.model.system->jacobian_kind() == cont::Derivative::exact ? "exact" : "finite_difference";
  integ["rtol"] = opt.rtol;
  integ["atol"] = opt.atol;
  integ["t_ref"] = plan.t_ref;
  integ["t_fast"] = num(plan.t_fast);
  integ["max_steps_per_chunk"] = std::max<long>(
      100'000, static_cast<long>(std::ceil(kStepsPerPeriod * plan.periods * plan.t_ref / std::min(plan.t_ref, plan.t_fast))));
  integ["dt_output"] = plan.t_ref / kSamplesPerPeriod;
  integ["escape_bound"] = num(plan.bound);
  integ["settle_cycle_tolerance"] = plan.settle.cycle_tolerance;
  integ["settle_max_crossings_per_period"] = plan.settle.max_crossings_per_period;
  integ["settle_noise_floor"] = "100 atol + 10 rtol max|x| (per state and monitor)";
  doc["integration"] = integ;
  doc["equilibrium"] = {{"u", vec_json(u_eq)}, {"from", u_guess.size() == n ? (by_branch ? "branch point" : "label") : "orbit mean"}};
  {
    json at_eq = json::object();
    cont::Vec mon;
    if (c.names.n_mon > 0) c.model.monitors(u_eq, c.params, mon);
    for (int i = 0; i < c.names.size(); ++i)
      at_eq[c.names.all[static_cast<std::size_t>(i)]] = num(i < n ? u_eq[i] : mon[i - n]);
    doc["equilibrium"]["values"] = at_eq;
  }
  json jruns = json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) jruns.push_back(run_json(runs[k], c, outcomes[k]));
  doc["runs"] = jruns;
  doc["orbit_file"] = sampled ? json("orbit.csv") : json(nullptr);

  std::string verdict, verdict_text;
  bool left_orbit = false;  ///< an orbit started inside and outside: a start has left it
  std::vector<std::string> lines;  // the summary printed
  // Where the diagram has no stability for the orbit (`stable` null), verify.json says so.
  if (mode == Mode::orbit_unknown || ((mode == Mode::branch_periodic) && !reference.stability_known))
    doc["branch_stability"] = "unknown";
  else if (mode == Mode::orbit || mode == Mode::orbit_unstable || mode == Mode::branch_periodic)
    doc["branch_stability"] = reference.stability_changes ? "changes" : reference.stable ? "stable" : "unstable";
  lines.push_back(by_branch ? fmt::format("verify branch {} ({}) at {} by CVODE BDF (rtol {:g}, atol {:g}) in {}", opt.branch,
                                          branch->value("kind", "equilibrium"), param_text(c, p), opt.rtol, opt.atol, dir.string())
                            : fmt::format("verify {} (branch {}, {}, {}) by CVODE BDF (rtol {:g}, atol {:g}) in {}", what,
                                          branch->at("id").get<int>(), branch->value("kind", "equilibrium"), param_text(c, p),
                                          opt.rtol, opt.atol, dir.string()));
  auto run_line = [&](const RunOutput& r) {
    return fmt::format("  {} run: t = 0 to {:.6g}{} ({} periods of {:.6g}{}), {} steps, {:.2f} s", r.setup.name, r.t_reached, tu,
                       static_cast<long>(std::lround(r.t_reached / plan.t_ref)), plan.t_ref, tu, r.stats.steps, r.wall);
  };
  if ((mode == Mode::orbit || mode == Mode::branch_periodic) && !runs.empty()) {
    const RunOutput& r = runs[0];
    const Comparison cmp = compare(r, reference, c, opt.tolerance);
    doc["branch_values"] = branch_json(reference, c);
    if (special && special->contains("multipliers_abs")) doc["branch_values"]["multipliers_abs"] = special->at("multipliers_abs");
    if (lead) {
      doc["equilibrium"]["rightmost_eigenvalue"] = {lead->lambda.real(), lead->lambda.imag()};
      doc["equilibrium"]["stable"] = lead->lambda.real() < 0;
    }
    json sim;
    sim["period"] = num(r.overall.period);
    json pp = json::object();
    for (int i = 0; i < c.names.size(); ++i)
      pp[c.names.all[static_cast<std::size_t>(i)]] = num(r.settled[static_cast<std::size_t>(i)].max - r.settled[static_cast<std::size_t>(i)].min);
    sim["peak_to_peak"] = pp;
    sim["kind"] = std::string(cont::to_string(r.overall.kind));
    doc["simulated"] = sim;
    doc["relative_difference"] = comparison_json(cmp, c);
    const bool periodic = r.overall.kind == cont::SettleKind::periodic;
    const bool agree = periodic && cmp.max_rel <= opt.tolerance;
    // Periodic only over several of the branch's periods in some quantities: not settled on the orbit.
    const std::vector<int> slower = periodic ? slower_quantities(r.settled, reference.period) : std::vector<int>{};
    if (!slower.empty()) {
      json names = json::array();
      for (int i : slower) names.push_back(c.names.all[static_cast<std::size_t>(i)]);
      doc["simulated"]["slower_quantities"] = names;
    }
    const double remaining = periodic ? remaining_distance(r.settled, plan) : 0.0;
    if (std::isfinite(reference.slowest)) doc["branch_values"]["slowest_multiplier_abs"] = reference.slowest;
    if (remaining > 0) doc["simulated"]["remaining_distance_estimate"] = remaining;
    if (r.failed()) {
      verdict = "incomplete";
      verdict_text = outcomes[0].text;
    } else if (!slower.empty() && (reference.stable || mode == Mode::orbit)) {
      std::string names;
      for (std::size_t k = 0; k < slower.size() && k < 6; ++k)
        names += (k ? ", " : "") + c.names.all[static_cast<std::size_t>(slower[k])];
      if (slower.size() > 6) names += fmt::format(" and {} more", slower.size() - 6);
      double amp_max = 0.0;
      for (int i = 0; i < c.names.size(); ++i)
        if (cmp.excluded[static_cast<std::size_t>(i)].empty() && std::isfinite(cmp.p2p_rel[i]))
          amp_max = std::max(amp_max, cmp.p2p_rel[i]);
      verdict = "not_confirmed";
      verdict_text = fmt::format(
          "after {:.6g}{} the motion repeats only every {:.6g}{} ({:.3g} periods of the branch's orbit) in {}: a slower "
          "motion (a weakly damped mode) has not died out, or this is another orbit; {} repeats every {:.8g}{} "
          "(branch {:.8g}{}) and the peak-to-peak amplitudes agree with the branch to {:.2e}; run longer (--max-periods)",
          r.t_reached, tu, r.overall.period, tu, r.overall.period / reference.period, names, mname,
          r.settled[static_cast<std::size_t>(mi)].period, tu, reference.period, tu, amp_max);
    } else if (!agree && remaining > plan.settle.cycle_tolerance) {
      const std::string& main = c.names.all[static_cast<std::size_t>(plan.main_state)];
      verdict = "not_confirmed";
      verdict_text = fmt::format(
          "still approaching the branch's orbit after {:.6g}{}: the peak-to-peak amplitude of {} changes by {:.2e} per "
          "period, and with the branch's slowest Floquet multiplier |mu| = {:.6g} that leaves a distance of about {:.1e} "
          "to go (the amplitudes now differ from the branch's by up to {:.2e}); run longer (--max-periods){}",
          r.t_reached, tu, main,
          r.settled[static_cast<std::size_t>(plan.main_state)].amplitude_change /
              std::max(1, r.settled[static_cast<std::size_t>(plan.main_state)].cycles - 1),
          reference.slowest, remaining, cmp.max_rel,
          mode == Mode::branch_periodic ? ", or verify a label on the branch (continuation.at) to start on its orbit" : "");
    } else if (mode == Mode::branch_periodic && reference.stable &&
               (outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays") && lead->lambda.real() < 0) {
      verdict = "consistent";
      verdict_text = fmt::format(
          "the equilibrium is stable at {} too (rightmost eigenvalue {:.6g} {} {:.6g}i): the perturbed equilibrium "
          "returns to it, as the diagram says, and cannot reach the stable LCO that coexists with it; to start on "
          "the orbit, label the point (continuation.at = [{}]) and verify the label",
          param_text(c, p), lead->lambda.real(), lead->lambda.imag() < 0 ? "-" : "+", std::abs(lead->lambda.imag()), opt.p);
    } else if (reference.stable || mode == Mode::orbit) {
      verdict = agree ? "confirmed" : periodic ? "mismatch" : "not_confirmed";
      verdict_text = agree ? fmt::format("period and every peak-to-peak amplitude agree with the branch to {:.2e} "
                                         "(worst: {}; tolerance {:g}){}", cmp.max_rel, cmp.worst, opt.tolerance,
                                         cmp.n_excluded_interpolation == 0 ? std::string()
                                         : fmt::format("; {} amplitude{} not judged: interpolating the branch at p is "
                                                       "less accurate than that for them (for a sharp check label the "
                                                       "point with continuation.at and verify the label)",
                                                       cmp.n_excluded_interpolation,
                                                       cmp.n_excluded_interpolation == 1 ? "" : "s"))
                     : periodic ? fmt::format("periodic, but {} differs from the branch by {:.2e} (tolerance {:g})", cmp.worst,
                                              cmp.max_rel, opt.tolerance)
                                : "the motion does not settle on the branch's orbit: " + outcomes[0].text;
    } else if (!reference.stability_known) {
      // The diagram makes no claim: the simulation says which it is.
      verdict = agree ? "confirmed" : "consistent";
      verdict_text = agree ? fmt::format("{}; the simulation settles on the branch's orbit (agreement {:.2e}, worst: {}): "
                                         "it is stable here", kUnknownStability, cmp.max_rel, cmp.worst)
                           : fmt::format("{}; the simulation {}", kUnknownStability, outcomes[0].text);
      doc["simulated_stability"] = agree ? "stable" : "unknown";
    } else if (reference.stability_changes) {
      const std::string where = fmt::format(
          "the branch changes stability between its points at {} = {:.8g} and {:.8g} with no special point between them "
          "(a Floquet multiplier leaves the unit circle undetected)", c.pname, reference.bracket.first, reference.bracket.second);
      verdict = agree ? "confirmed" : "consistent";
      verdict_text = agree ? fmt::format("{}; the simulation settles on the branch's orbit at this {} (agreement {:.2e}, "
                                         "worst: {}): it is stable here", where, c.pname, cmp.max_rel, cmp.worst)
                           : where + "; the simulation " + outcomes[0].text;
    } else {
      verdict = agree ? "mismatch" : "consistent";
      verdict_text = agree ? "the simulation settles on an orbit the branch reports unstable"
                           : "the branch is unstable at this point; the simulation " + outcomes[0].text;
    }
    if (reference.source == "interpolated") {
      const double lin = rel_diff(reference.linear_max[mi] - reference.linear_min[mi], reference.p2p()[mi]);
      if (reference.brackets > 1)
        warnings.push_back(fmt::format("branch {} passes {} = {} {} times; compared with the {} interval [{:.8g}, {:.8g}]",
                                       reference.branch, c.pname, opt.p, reference.brackets,
                                       reference.stable ? "stable" : "first", reference.bracket.first, reference.bracket.second));
      doc["branch_values"]["interpolation_sensitivity"] = num(std::max(rel_diff(reference.linear_period, reference.period), lin));
    }
    lines.push_back(run_line(r));
    lines.push_back(fmt::format("  started: {}", r.setup.start));
    lines.push_back(fmt::format("  settled: {}", outcomes[0].text));
  } else if ((mode == Mode::orbit_unstable || mode == Mode::orbit_unknown) && !runs.empty()) {
    const bool unknown = mode == Mode::orbit_unknown;
    doc["branch_values"] = branch_json(reference, c);
    if (special && special->contains("multipliers_abs")) doc["branch_values"]["multipliers_abs"] = special->at("multipliers_abs");
    const double a_orb = reference.p2p()[mi];
    auto side = [&](const Outcome& o, const RunOutput& r) -> std::string {
      if (o.kind == "equilibrium" || o.kind == "other_equilibrium") return "inwards";
      if (r.escaped) return "outwards";
      const bool have = static_cast<std::size_t>(mi) < r.settled.size();
      const double a = have ? r.settled[static_cast<std::size_t>(mi)].max - r.settled[static_cast<std::size_t>(mi)].min : kNaN;
      const double d = rel_diff(a, a_orb);
      // An integration that stopped early (the HGW's large motions past stall need many small
      // steps) has still answered the question if it had left the orbit's neighbourhood by then.
      if (o.kind == "failed") return std::isfinite(d) && d > 10 * opt.epsilon ? (a < a_orb ? "inwards" : "outwards") : "unknown";
      if (o.kind == "periodic" && d <= std::max(opt.tolerance, 0.1 * opt.epsilon)) return "stays";
      // Not settled but still within 10 offsets of the orbit: quasi-periodic motion on a torus
      // near it (past an NS point) or a departure too slow for the run.
      if (o.kind != "periodic" && d <= 10 * opt.epsilon) return "near";
      return a < a_orb ? "inwards" : "outwards";
    };
    std::vector<std::string> sides;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      sides.push_back(side(outcomes[k], runs[k]));
      jruns[k]["outcome"]["direction"] = sides.back();
    }
    doc["runs"] = jruns;
    if (runs.size() < 2 || sides[0] == "unknown" || sides[1] == "unknown") {
      verdict = "incomplete";
      verdict_text = "a run did not finish";
    } else {
      auto leaves = [](const std::string& d) { return d == "inwards" || d == "outwards"; };
      const bool in_leaves = leaves(sides[0]), out_leaves = leaves(sides[1]);
      if (!in_leaves && !out_leaves && (sides[0] == "near" || sides[1] == "near")) {
        verdict = "inconclusive";
        verdict_text = fmt::format("no start settles or leaves the orbit's neighbourhood within {} periods (amplitude "
                                   "within {:g} % of the orbit's: quasi-periodic motion on a torus near it, or a slow "
                                   "departure; try a larger --max-periods)",
                                   max_periods, 1000 * opt.epsilon);
      } else if (in_leaves || out_leaves) {
        // Leaving an orbit of unknown stability shows it unstable but not that it is there.
        verdict = unknown ? "consistent" : "confirmed";
        left_orbit = true;
        verdict_text = in_leaves && out_leaves ? "the orbit is unstable: both starts leave it"
                                               : fmt::format("the orbit is unstable on one side only (the {} start {})",
                                                             in_leaves ? "outside" : "inside",
                                                             sides[in_leaves ? 1 : 0] == "stays" ? "returns to it"
                                                                                                 : "stays near it without settling");
        if (unknown) {
          doc["simulated_stability"] = in_leaves && out_leaves ? "unstable" : "semi_stable";
          // "the orbit is unstable..." becomes "the simulation finds it unstable...".
          verdict_text = fmt::format("{}; the simulation finds it {}", kUnknownStability,
                                     verdict_text.substr(std::string_view("the orbit is ").size()));
        }
        for (std::size_t k = 0; k < runs.size(); ++k)
          if (runs[k].failed())
            verdict_text += fmt::format("; the {} run's integration stopped early, after leaving the orbit", runs[k].setup.name);
        const bool back = outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays";
        if (back && outcomes[1].kind == "periodic" && sides[1] == "outwards") {
          verdict_text += fmt::format("; hysteresis: the equilibrium and a larger cycle (peak-to-peak {} {:.6g}) coexist at {} "
                                      "(subcritical)", mname, outcomes[1].p2p[mi], param_text(c, p));
          doc["hysteresis"] = true;
        } else if (back && sides[1] == "outwards") {
          verdict_text += runs[1].escaped
                              ? fmt::format("; hysteresis: the equilibrium is stable at {} but the outside start grows "
                                            "without bound", param_text(c, p))
                              : fmt::format("; hysteresis: the equilibrium and a larger motion (not periodic within the "
                                            "run, peak-to-peak {} {:.6g} at its end) coexist at {}",
                                            mname, outcomes[1].p2p[mi], param_text(c, p));
          doc["hysteresis"] = true;
        } else {
          doc["hysteresis"] = false;
        }
      } else if (unknown) {
        verdict = "confirmed";
        verdict_text = fmt::format("{}; both starts return to the orbit: it is there and stable", kUnknownStability);
        doc["simulated_stability"] = "stable";
      } else {
        verdict = "not_confirmed";
        verdict_text = "both starts return to the orbit: it behaves as stable";
      }
    }
    if (unknown && !doc.contains("simulated_stability")) doc["simulated_stability"] = "unknown";
    lines.push_back(fmt::format("  orbit {} on the branch (period {:.8g}{}, peak-to-peak {} {:.6g}); u_eq + (1 -/+ {:g})(u_orbit(0) - u_eq):",
                                unknown ? "of unknown stability" : "unstable", orbit->T, tu, mname, a_orb, opt.epsilon));
    for (std::size_t k = 0; k < runs.size(); ++k) {
      lines.push_back(run_line(runs[k]));
      lines.push_back(fmt::format("    {} ({}): {}", runs[k].setup.name, sides[k], outcomes[k].text));
    }
  } else if (!runs.empty()) {  // equilibrium
    const RunOutput& r = runs[0];
    // Rates are judged on the scale |lambda|, or, where lambda is (numerically) zero — a fold or a
    // branch point — on 1/t_ref of the first eigenvalue that sets a time scale.
    const double re = lead->lambda.real();
    const double mod = std::max(std::abs(lead->lambda), 1.0 / lead->t_ref);
    int k = 0;
    lead->d.cwiseAbs().maxCoeff(&k);
    // The linear regime: from 100·δ (growth: nonlinear terms still ~1e-3·scale) down to 1e-3·δ or
    // the integrator's noise (decay), whichever is larger.
    const double lo = std::max({1e-3 * delta, 1e3 * opt.atol, 1e3 * opt.rtol * eq_scale});
    const Growth g = growth_rate(r, k, u_eq[k], lead->oscillatory, lo, 1e2 * delta, c.names.all[static_cast<std::size_t>(k)]);
    const double neutral = opt.tolerance * std::max(mod, 1e-300);
    auto cls = [&](double s) { return s > neutral ? "grows" : s < -neutral ? "decays" : "neutral"; };
    const std::string predicted = cls(re);
    const std::string observed = g.ok ? cls(g.rate)
                                      : (outcomes[0].kind == "grows" || outcomes[0].kind == "periodic") ? "grows"
                                      : (outcomes[0].kind == "equilibrium" || outcomes[0].kind == "decays") ? "decays" : "unknown";
    const double rate_diff = g.ok ? std::abs(g.rate - re) / std::max(mod, 1e-300) : kNaN;
    json je;
    je["u"] = vec_json(u_eq);
    je["eigenvalue"] = {re, lead->lambda.imag()};
    je["eigenvalues"] = json::array();
    for (int i = 0; i < std::min<int>(6, static_cast<int>(lead->values.size())); ++i)
      je["eigenvalues"].push_back({lead->values[i].real(), lead->values[i].imag()});
    je["direction"] = vec_json(lead->d);
    je["perturbation"] = delta;
    je["predicted"] = predicted;
    je["reference_time"] = {{"kind", lead->t_ref_kind}, {"value", lead->t_ref}};
    doc["branch_values"] = je;
    json jg;
    jg["method"] = g.method;
    jg["signal"] = g.signal;
    jg["rate"] = num(g.rate);
    jg["peaks_used"] = g.peaks.size();
    jg["pairwise_spread"] = num(g.spread);
    jg["window"] = {num(g.window_lo), num(g.window_hi)};
    json pk = json::array();
    for (const auto& [tt, a] : g.peaks) pk.push_back({tt, a});
    jg["peaks"] = pk;
    jg["observed"] = observed;
    doc["growth"] = jg;
    doc["simulated"] = {{"rate", num(g.rate)}, {"kind", std::string(cont::to_string(r.overall.kind))}, {"end", outcomes[0].kind}};
    doc["growth"]["rate_scale"] = mod;
    doc["relative_difference"] = {{"rate", num(rate_diff)},
                                  {"rate_over_re", num(g.ok && re != 0.0 ? std::abs(g.rate - re) / std::abs(re) : kNaN)}};
    if (r.failed()) {
      verdict = "incomplete";
      verdict_text = outcomes[0].text;
    } else if (observed == predicted && (!g.ok || rate_diff <= opt.tolerance || predicted == "neutral")) {
      verdict = "confirmed";
      verdict_text = predicted == "neutral"
                         ? fmt::format("neutral as predicted (Re lambda = {:.3g}): the linear rate {:.3g} is within {:g} x {:.4g} "
                                       "(the rate scale)", re, g.rate, opt.tolerance, mod)
                         : fmt::format("{} as predicted: rate {:.8g} vs Re lambda = {:.8g} (difference {:.2e} of the rate "
                                       "scale |lambda|)", predicted, g.rate, re, rate_diff);
      if (!g.ok) verdict_text = fmt::format("{} as predicted (no growth rate: too few peaks in the linear regime)", predicted);
    } else {
      verdict = "mismatch";
      verdict_text = g.ok ? fmt::format("predicted {} (Re lambda = {:.6g}), observed {} (rate {:.6g})", predicted, re, observed, g.rate)
                          : fmt::format("predicted {} (Re lambda = {:.6g}), observed {}", predicted, re, observed);
    }
    lines.push_back(fmt::format("  equilibrium: rightmost eigenvalue {:.8g} {} {:.8g}i ({}), perturbed by {:.3g} along its eigenvector",
                                re, lead->lambda.imag() < 0 ? "-" : "+", std::abs(lead->lambda.imag()), predicted, delta));
    lines.push_back(run_line(r));
    if (g.ok)
      lines.push_back(fmt::format("  growth rate from {} {} of {} - {}: {:.8g} (Re lambda {:.8g}; difference {:.2e} of the rate "
                                  "scale {:.4g})", g.peaks.size(), g.method == "peaks" ? "successive peaks" : "samples",
                                  g.signal, fmt::format("{}_eq", g.signal), g.rate, re, rate_diff, mod));
    else
      lines.push_back("  growth rate: too few peaks in the linear regime");
    lines.push_back(fmt::format("  end: {}", outcomes[0].text));
  }
  // An unstable orbit is confirmed by both starts leaving it, which a run stopped early after it
  // had left shows as well; any other verdict needs every run to its end.
  const bool answered_early = left_orbit && runs.size() == setups.size();
  if (!complete && verdict != "incomplete" && !answered_early) {
    verdict = "incomplete";
    verdict_text = stop_requested() ? fmt::format("interrupted by {}", stop_signal_name()) : "a run did not finish";
  }
  doc["verdict"] = {{"result", verdict}, {"text", verdict_text}};
  doc["phase"] = phase_states(c, ref_p2p);
  doc["status"] = complete ? "complete" : "partial";
  doc["aerobif_version"] = version();
  doc["warnings"] = warnings;
  write_atomically(dir / "verify.json", doc.dump(1));

  if (!opt.quiet) {
    for (const auto& l : lines) fmt::print("{}\n", l);
    if ((mode == Mode::orbit || mode == Mode::branch_periodic) && !runs.empty())
      print_comparison_table(runs[0], reference, compare(runs[0], reference, c, opt.tolerance), c,
                             reference.source == "orbit" ? "orbit" : "branch (interp.)");
    fmt::print("  verdict: {}: {}\n", verdict, verdict_text);
  }
  if (opt.plot) {
    const std::string warn = run_plot_script("plot_verify.py", plot_script_args(dir.string(), c.spec.plot, false));
    if (!warn.empty()) {
      warnings.push_back(warn);
      fmt::print(stderr, "aerobif: warning: {}\n", warn);
      doc["warnings"] = warnings;
      write_atomically(dir / "verify.json", doc.dump(1));
    } else if (!opt.quiet) {
      fmt::print("  plot: {}\n", (dir / "verify.png").string());
    }
  }
  for (const auto& w : warnings)
    if (w.rfind("no plot", 0) != 0) fmt::print(stderr, "aerobif: warning: {}\n", w);
  return complete ? exit_ok : exit_partial;
}

}  // namespace aerobif
