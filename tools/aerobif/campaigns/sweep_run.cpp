#include "aerobif/campaigns/sweep_run.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <memory>

#include <cont/codim2/curve_continuer.hpp>
#include <cont/codim2/curve_problems.hpp>
#include <cont/codim2/lpc_sweep.hpp>
#include <cont/equilibrium_run.hpp>

#include "aerobif/input/input_error.hpp"
#include "aerobif/rundir/output_files.hpp"
#include "aerobif/rundir/run_directory.hpp"

namespace aerobif {
namespace fs = std::filesystem;

std::string SweepMember::name() const {
  std::string s;
  for (const auto& [k, v] : set) s += fmt::format("{}{} = {:g}", s.empty() ? "" : ", ", k, v);
  return s;
}

namespace {

constexpr int kLeadingEigenvalues = 6;

/// A Hopf or fold point of a one-parameter diagram: where a curve starts.
struct CurveSeed {
  cont::PointType type = cont::PointType::HB;
  std::string label;
  cont::Vec u;
  double pa = 0.0, pb = 0.0;
  double omega = std::nan("");
  cont::CVec q;  ///< HB: A q = iωq; LP: its real part is the null vector
};

/// curves/<id>.csv of one curve: rows appended as the follower reports them (forward half, then
/// backward half; arclength signed from the start point), rewritten in arclength order at the end.
class CurveTable {
 public:
  CurveTable(fs::path path, const SweepMember& m) : path_(std::move(path)), m_(m) {
    fs::create_directories(path_.parent_path());
    out_ = OutputFile(path_);
    out_ << header();
    out_.flush();
  }
  /// New rows of one half (sign +1 forward, −1 backward), except its last (it may gain a label).
  void stream(const cont::Curve& half, int sign) {
    std::size_t& done = sign > 0 ? done_fwd_ : done_bwd_;
    for (; done + 1 < half.points.size(); ++done) {
      if (done == 0 && start_written_) continue;  // both halves begin at the start point
      if (done == 0) start_written_ = true;
      cont::CurvePoint pt = half.points[done];
      pt.arclength *= sign;
      out_ << row(rows_++, pt, half.type);
    }
    out_.flush();
  }
  /// The whole curve, in arclength order.
  void finish(const cont::Curve& c) {
    out_.close();
    std::string text = header();
    for (std::size_t i = 0; i < c.points.size(); ++i) text += row(i, c.points[i], c.type);
    write_atomically(path_, text);
  }

 private:
  std::string header() const {
    std::string h = fmt::format("row,label,type,{},{},arclength", m_.model.param_names[m_.pa], m_.model.param_names[m_.pb]);
    for (const auto& s : m_.model.state_names) h += "," + s;
    h += ",omega,kappa,l1,n_unstable_other,stable_elsewhere";
    for (int k = 1; k <= kLeadingEigenvalues; ++k) h += fmt::format(",re_lambda{},im_lambda{}", k, k);
    return h + "\n";
  }
  static std::string num(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }
  std::string row(std::size_t i, const cont::CurvePoint& pt, cont::PointType type) const {
    std::string r = fmt::format("{},{},{},{},{},{}", i, pt.label,
                                pt.label.empty() ? "" : label_type(pt.label), pt.pa, pt.pb, pt.arclength);
    for (int k = 0; k < pt.u.size(); ++k) r += fmt::format(",{}", pt.u[k]);
    r += fmt::format(",{},{},{}", num(pt.data.omega), num(pt.data.kappa), num(pt.data.l1));
    r += fmt::format(",{},{}", pt.data.n_unstable_other, pt.data.n_unstable_other == 0 ? 1 : 0);
    for (int k = 0; k < kLeadingEigenvalues; ++k) {
      if (k < pt.data.eigenvalues.size())
        r += fmt::format(",{},{}", pt.data.eigenvalues[k].real(), pt.data.eigenvalues[k].imag());
      else
        r += ",,";
    }
    return r + "\n";
  }
  /// "BT" of "BT1".
  static std::string label_type(const std::string& label) {
    std::size_t n = label.size();
    while (n > 0 && std::isdigit(static_cast<unsigned char>(label[n - 1]))) --n;
    return label.substr(0, n);
  }

  fs::path path_;
  const SweepMember& m_;
  OutputFile out_;
  std::size_t done_fwd_ = 0, done_bwd_ = 0, rows_ = 0;
  bool start_written_ = false;
};

/// The two halves of a curve from the same start, joined in arclength order (backward half
/// reversed, its copy of the start dropped); arclength signed from the start point.
cont::Curve join_halves(cont::Curve fwd, cont::Curve bwd) {
  cont::Curve out;
  out.type = fwd.type;
  out.complete = fwd.complete && bwd.complete;
  out.stop_reason = bwd.stop_reason + " / " + fwd.stop_reason;
  std::vector<std::size_t> new_row(bwd.points.size());
  for (std::size_t k = bwd.points.size(); k-- > 1;) {
    cont::CurvePoint pt = bwd.points[k];
    pt.arclength = -pt.arclength;
    new_row[k] = out.points.size();
    out.points.push_back(std::move(pt));
  }
  const std::size_t offset = out.points.size();
  for (cont::CurvePoint& pt : fwd.points) out.points.push_back(std::move(pt));
  for (cont::CurveSpecialPoint& sp : bwd.special) {
    if (sp.row == 0) continue;
    sp.row = new_row[sp.row];
    sp.point = out.points[sp.row];
    out.special.push_back(std::move(sp));
  }
  for (cont::CurveSpecialPoint& sp : fwd.special) {
    sp.row += offset;
    sp.point = out.points[sp.row];
    out.special.push_back(std::move(sp));
  }
  std::sort(out.special.begin(), out.special.end(),
            [](const cont::CurveSpecialPoint& a, const cont::CurveSpecialPoint& b) { return a.row < b.row; });
  for (cont::CurveDiscontinuity& d : bwd.discontinuities) {
    d.arclength = -d.arclength;
    out.discontinuities.push_back(std::move(d));
  }
  for (cont::CurveDiscontinuity& d : fwd.discontinuities) out.discontinuities.push_back(std::move(d));
  return out;
}

/// Whether `s` lies on the curve `c` (of its type): its distance to the polyline of the curve's
/// points in (p_a, p_b, u, and ω on Hopf curves), each scaled by its extent, is at most a quarter
/// of the nearest segment's length. A point of the true curve lies within h²/(8R) of a chord of
/// length h; the follower's tangent-angle limit (cos ≥ 0.8) keeps that below h/10. ω separates
/// two Hopf curves that cross (a double-Hopf point: same equilibrium, two frequencies).
bool lies_on(const cont::Curve& c, const CurveSeed& s, double width_a, double width_b) {
  if (c.type != s.type || c.points.empty()) return false;
  const bool hopf = s.type == cont::PointType::HB;
  double su = std::max(1.0, s.u.lpNorm<Eigen::Infinity>()), sw = std::max(1.0, std::abs(s.omega));
  for (const auto& pt : c.points) {
    su = std::max(su, pt.u.lpNorm<Eigen::Infinity>());
    if (hopf && std::isfinite(pt.data.omega)) sw = std::max(sw, std::abs(pt.data.omega));
  }
  auto scaled = [&](double pa, double pb, const cont::Vec& u, double omega) {
    cont::Vec x(u.size() + 3);
    x << pa / width_a, pb / width_b, u / su, hopf && std::isfinite(omega) ? omega / sw : 0.0;
    return x;
  };
  const cont::Vec x = scaled(s.pa, s.pb, s.u, s.omega);
  cont::Vec prev = scaled(c.points[0].pa, c.points[0].pb, c.points[0].u, c.points[0].data.omega);
  if ((x - prev).norm() <= 1e-7) return true;
  for (std::size_t i = 1; i < c.points.size(); ++i) {
    const auto& pt = c.points[i];
    const cont::Vec next = scaled(pt.pa, pt.pb, pt.u, pt.data.omega);
    const cont::Vec d = next - prev;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((x - prev).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (x - (prev + t * d)).norm();
    if (dist <= 0.25 * std::sqrt(len2) + 1e-7) return true;
    prev = next;
  }
  return false;
}

std::vector<CurveSeed> seeds_of(const std::vector<cont::Branch>& branches, double pb) {
  std::vector<CurveSeed> out;
  for (const cont::Branch& br : branches)
    for (const cont::SpecialPoint& sp : br.special) {
      if (sp.critical_vectors.cols() == 0) continue;
      if (sp.type == cont::PointType::HB && std::isfinite(sp.omega) && sp.omega > 0)
        out.push_back({sp.type, sp.label, sp.point.u, sp.point.p, pb, sp.omega, sp.critical_vectors.col(0)});
      else if (sp.type == cont::PointType::LP)
        out.push_back({sp.type, sp.label, sp.point.u, sp.point.p, pb, std::nan(""), sp.critical_vectors.col(0)});
    }
  return out;
}

std::string describe_special(const cont::CurveSpecialPoint& sp, const SweepMember& m, int curve_id) {
  std::string s = fmt::format("{:<5} curve {:<2} ({}, {}) = ({:.10g}, {:.10g})", sp.label, curve_id,
                              m.model.param_names[m.pa], m.model.param_names[m.pb], sp.point.pa, sp.point.pb);
  if (std::isfinite(sp.point.data.omega) && sp.type != cont::PointType::BT)
    s += fmt::format(" omega = {:.7g}", sp.point.data.omega);
  if (sp.located == cont::Located::guess) s += " [location not converged]";
  if (!sp.note.empty()) s += " (" + sp.note + ")";
  return s;
}

/// One line for a test that fired where its defining condition does not hold (not a point).
std::string describe_discontinuity(const cont::CurveDiscontinuity& d, const SweepMember& m, int curve_id) {
  return fmt::format("no {} on curve {} near ({}, {}) = ({:.10g}, {:.10g}): {}", cont::to_string(d.tested), curve_id,
                     m.model.param_names[m.pa], m.model.param_names[m.pb], d.pa, d.pb, d.note);
}

}  // namespace

void plan_member(SweepMember& m, const std::vector<double>& values) {
  const cont::Vec guess = start_vector(m.spec, m.model);
  for (std::size_t k = 0; k < values.size(); ++k) {
    SweepDiagram d;
    d.value = values[k];
    d.seed = k > 0;
    d.dir = fmt::format("{}diagrams/{}", m.rel, k + 1);
    cont::Vec params = m.model.params;
    params[m.pa] = m.spec.continuation.lo;
    params[m.pb] = d.value;
    cont::EquilibriumProblem prob(m.model.system, params, m.pa);
    try {
      d.start = cont::start_from_guess(prob, guess, m.spec.continuation.settings);
    } catch (const cont::StartError& e) {
      std::string where = fmt::format("{} = {:g}", m.model.param_names[m.pb], d.value);
      if (!m.set.empty()) where += ", " + m.name();
      throw InputError(m.spec.path, "continuation.start", fmt::format("at {}: {}", where, e.what()));
    }
    m.diagrams.push_back(std::move(d));
  }
}

std::vector<cont::Curve> cycle_fold_curves(const SweepMember& m, const std::vector<cont::Curve>& curves,
                                           cont::Labeler& labels, const SweepObserver& obs) {
  if (!m.lpc_curves) return {};
  const cont::CurveSettings& c2 = m.spec.sweep.curve;
  cont::po::PeriodicSettings ps;
  ps.ntst = m.spec.periodic.ntst;
  ps.ncol = m.spec.periodic.ncol;
  const auto range = m.spec.periodic.range.value_or(std::pair{m.spec.continuation.lo, m.spec.continuation.hi});
  ps.p_min = range.first;
  ps.p_max = range.second;
  cont::LpcCurveSettings cs;
  cs.pa_min = c2.pa_min, cs.pa_max = c2.pa_max, cs.pb_min = c2.pb_min, cs.pb_max = c2.pb_max;
  cs.ds = c2.ds;
  cs.ds_max = c2.ds_max;
  cs.max_points = std::min(c2.max_points, m.spec.periodic.max_points);
  int n_gh = 0;
  for (const auto& c : curves)
    for (const auto& sp : c.special) n_gh += c.type == cont::PointType::HB && sp.type == cont::PointType::GH;
  if (n_gh == 0) return {};
  if (obs.progress) obs.progress(m, fmt::format("fold-of-cycles curves from {} GH point(s)", n_gh));
  return cont::lpc_curves_from_gh(m.model.system, m.model.params, m.pa, m.pb, curves, ps, cs, labels,
                                  [&](const std::string& s) {
                                    if (obs.message) obs.message(m, s);
                                  },
                                  obs.interrupted);
}

void run_member(SweepMember& m, const std::vector<std::string>& argv, const SweepObserver& obs) {
  const std::string& na = m.model.param_names[m.pa];
  const std::string& nb = m.model.param_names[m.pb];
  const std::string unit_a = m.model.unit_of(na);
  const cont::CurveSettings& cs = m.spec.sweep.curve;
  const double width_a = m.spec.continuation.hi - m.spec.continuation.lo;
  const double width_b = m.spec.sweep.hi - m.spec.sweep.lo;
  auto warn = [&](const std::string& w) {
    obs.commit([&] {
      m.warnings.push_back(w);
      m.complete = false;
    });
  };
  auto stop = [&] { return obs.interrupted && obs.interrupted(); };
  cont::Labeler labels;  // one numbering for the member's diagrams and curves

  // 1. One-parameter diagrams (equilibria only).
  std::vector<CurveSeed> seeds;
  for (std::size_t k = 0; k < m.diagrams.size() && !stop(); ++k) {
    SweepDiagram& d = m.diagrams[k];
    ModelInstance dm = m.model;
    dm.params[m.pa] = m.spec.continuation.lo;
    dm.params[m.pb] = d.value;
    cont::EquilibriumProblem prob(dm.system, dm.params, m.pa);
    RunDirectory dir(m.root / "diagrams" / std::to_string(k + 1), m.spec, dm, m.pa, false, argv);
    dir.write_manifest(argv);
    cont::RunObserver ro;
    ro.on_point = [&](const cont::Branch& br) {
      dir.stream_points(br);
      obs.progress(m, fmt::format("diagram {} at {} = {:g}: branch {}, {} points, {} = {:.6g} {}", k + 1, nb, d.value,
                                  br.id, br.points.size(), na, br.points.back().p, unit_a));
    };
    ro.on_special = [&](const cont::Branch& br, const cont::SpecialPoint& sp) {
      std::string line = fmt::format("{:<5} diagram {} ({} = {:g}) branch {}: {} = {:.10g}", sp.label, k + 1, nb,
                                     d.value, br.id, na, sp.point.p);
      if (sp.type == cont::PointType::HB)
        line += fmt::format(" omega = {:.7g} l1 = {:.4g} {}", sp.omega, sp.first_lyapunov, sp.criticality);
      dir.log(line);
      if (sp.type == cont::PointType::HB || sp.type == cont::PointType::LP) obs.message(m, line);
    };
    ro.interrupted = obs.interrupted;
    const cont::EquilibriumRun run = cont::run_equilibria(prob, m.spec.continuation.settings, labels, d.start, 1, ro);
    std::vector<std::string> dwarn;
    for (const cont::Branch& br : run.branches) {
      dir.finish_branch(br);
      if (!br.complete) dwarn.push_back(fmt::format("branch {} stopped early: {}", br.id, br.stop_reason));
    }
    dir.write_results(run.branches, {}, run.complete ? RunStatus::complete : RunStatus::partial, dwarn);
    const std::vector<CurveSeed> found = seeds_of(run.branches, d.value);
    obs.commit([&] {
      d.complete = run.complete;
      for (const auto& s : found) d.found.push_back(s.label);
    });
    for (const auto& w : dwarn) warn(fmt::format("diagram {} ({} = {:g}): {}", k + 1, nb, d.value, w));
    seeds.insert(seeds.end(), found.begin(), found.end());
  }

  // 2. A curve through every seed not on a curve already.
  for (const CurveSeed& seed : seeds) {
    if (stop()) break;
    bool known = false;
    for (std::size_t i = 0; i < m.curves.size() && !known; ++i)
      if (lies_on(m.curves[i], seed, width_a, width_b)) {
        obs.commit([&] { m.curves[i].from.push_back(seed.label); });
        obs.message(m, fmt::format("{} lies on curve {}", seed.label, m.curves[i].id));
        known = true;
      }
    if (known) continue;
    cont::Vec params = m.model.params;
    params[m.pb] = seed.pb;
    std::unique_ptr<cont::CurveProblem> problem;
    cont::Vec z;
    bool ok = false;
    if (seed.type == cont::PointType::HB) {
      auto P = std::make_unique<cont::HopfCurveProblem>(m.model.system, params, m.pa, m.pb);
      z = P->make_start(seed.u, seed.pa, seed.pb, seed.omega, seed.q);
      ok = P->correct_at_fixed_pb(z, 1e-12, 20);
      problem = std::move(P);
    } else {
      auto P = std::make_unique<cont::FoldCurveProblem>(m.model.system, params, m.pa, m.pb);
      z = P->make_start(seed.u, seed.pa, seed.pb, seed.q.real());
      ok = P->correct_at_fixed_pb(z, 1e-12, 20);
      problem = std::move(P);
    }
    if (!ok) {
      warn(fmt::format("{}: no {} curve (Newton on the defining system does not converge at the point)", seed.label,
                       seed.type == cont::PointType::HB ? "Hopf" : "fold"));
      continue;
    }
    const int id = static_cast<int>(m.curves.size()) + 1;
    const std::string kind = seed.type == cont::PointType::HB ? "HB" : "LP";
    CurveTable table(m.root / "curves" / fmt::format("{}.csv", id), m);
    auto follow = [&](int sign) {
      cont::CurveObserver co;
      co.on_point = [&](const cont::Curve& half) {
        table.stream(half, sign);
        const cont::CurvePoint& pt = half.points.back();
        obs.progress(m, fmt::format("curve {} ({} from {}, {}): {} points, {} = {:.6g}, {} = {:.6g}", id, kind,
                                    seed.label, sign > 0 ? "forward" : "backward", half.points.size(), nb, pt.pb,
                                    na, pt.pa));
      };
      co.interrupted = obs.interrupted;
      return cont::follow_curve(*problem, z, sign, cs, labels, co);
    };
    cont::Curve fwd = follow(+1);
    cont::Curve curve;
    if (fwd.closed) curve = std::move(fwd);
    else curve = join_halves(std::move(fwd), follow(-1));
    curve.id = id;
    curve.from = {seed.label};
    // At a Bogdanov-Takens point ω = 0: l1 is not defined there (the formula divides by ω).
    for (auto& sp : curve.special)
      if (sp.type == cont::PointType::BT) sp.point.data.l1 = curve.points[sp.row].data.l1 = std::nan("");
    table.finish(curve);
    for (const auto& sp : curve.special)
      if (sp.type != cont::PointType::EP) obs.message(m, describe_special(sp, m, id));
    for (const auto& d : curve.discontinuities) obs.message(m, describe_discontinuity(d, m, id));
    const bool complete = curve.complete;
    const std::string reason = curve.stop_reason;
    obs.commit([&] { m.curves.push_back(std::move(curve)); });
    if (!complete) warn(fmt::format("curve {} ({} from {}) stopped early: {}", id, kind, seed.label, reason));
  }

  // 3. Fold-of-cycles curves (the hook: nothing yet).
  if (!stop()) {
    std::vector<cont::Curve> lpc = cycle_fold_curves(m, m.curves, labels, obs);
    for (cont::Curve& c : lpc) {
      c.id = static_cast<int>(m.curves.size()) + 1;
      CurveTable(m.root / "curves" / fmt::format("{}.csv", c.id), m).finish(c);
      obs.commit([&] { m.curves.push_back(std::move(c)); });
    }
  }
  if (stop()) warn("interrupted");
}

}  // namespace aerobif
