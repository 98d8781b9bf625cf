// FlutterDesign: see optimize_problem.hpp.
#include "aerobif/campaigns/optimize_problem.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include <cont/codim2/hopf_system.hpp>
#include <cont/equilibrium_run.hpp>

#include "aerobif/input/input_error.hpp"
#include "models/expression/compiled_expression.hpp"

namespace aerobif {
namespace {

double scale_of(double v) { return std::isfinite(v) && v != 0.0 ? std::abs(v) : 1.0; }

}  // namespace

FlutterDesign::FlutterDesign(const CaseSpec& spec, ModelInstance model) : spec_(spec), model_(std::move(model)) {
  const OptimizeSpec& o = spec_.optimize;
  if (!spec_.has_continuation)
    throw InputError(spec_.path, "continuation",
                     "missing table [continuation]: its parameter is the flutter parameter and its range "
                     "bounds the search for the first Hopf point");
  free_ = model_.param_index(spec_.continuation.parameter);
  if (free_ < 0) {
    std::string known;
    for (const auto& n : model_.param_names) known += (known.empty() ? "" : ", ") + n;
    throw InputError(spec_.path, "continuation.parameter",
                     fmt::format("unknown parameter '{}' (known: {})", spec_.continuation.parameter, known));
  }
  const int n = static_cast<int>(o.design.size());
  lo_.resize(n);
  hi_.resize(n);
  start_.resize(n);
  for (int k = 0; k < n; ++k) {
    const DesignVariable& d = o.design[static_cast<std::size_t>(k)];
    const std::string key = "optimize.design." + d.name;
    const int idx = model_.param_index(d.name);
    if (idx < 0) {
      std::string known;
      for (const auto& m : model_.param_names) known += (known.empty() ? "" : ", ") + m;
      throw InputError(spec_.path, key, fmt::format("unknown parameter of model '{}' (known: {})", model_.kind, known));
    }
    if (idx == free_)
      throw InputError(spec_.path, key, "is the flutter parameter (continuation.parameter): it cannot be designed");
    names_.push_back(d.name);
    index_.push_back(idx);
    lo_[k] = d.lo;
    hi_[k] = d.hi;
    start_[k] = d.start.value_or(model_.params[idx]);
    if (start_[k] < d.lo || start_[k] > d.hi)
      throw InputError(spec_.path, key + ".start",
                       fmt::format("missing, and the case's value {:g} lies outside the bounds [{:g}, {:g}]",
                                   start_[k], d.lo, d.hi));
  }
  // Every bound must be an admissible parameter value (e.g. a stiffness > 0), one at a time.
  for (int k = 0; k < n; ++k)
    for (double b : {lo_[k], hi_[k]}) {
      cont::Vec theta = start_;
      theta[k] = b;
      const std::string bad = model_.check_params(params_at(theta));
      if (!bad.empty())
        throw InputError(spec_.path, "optimize.design." + names_[static_cast<std::size_t>(k)] + ".bounds",
                         fmt::format("{:g} is not admissible ({})", b, bad));
    }
  if (const std::string bad = model_.check_params(params_at(start_)); !bad.empty()) {
    const auto colon = bad.find(':');
    throw InputError(spec_.path, "model.parameters." + bad.substr(0, colon),
                     colon == std::string::npos ? bad : bad.substr(colon + 2));
  }
  if (o.objective == "min_cost") {
    try {
      cost_ = std::make_unique<models::CompiledExpression>(o.cost, names_, "optimize.cost");
    } catch (const models::ExpressionError& e) {
      std::string reason = e.reason();
      if (reason.rfind("unknown name", 0) == 0) reason += " (the cost is an expression of the design parameters)";
      throw InputError(spec_.path, "optimize.cost",
                       e.position() > 0 ? fmt::format("position {}: {}", e.position(), reason) : reason);
    }
  }
  if (o.v_required) constraint_names_.push_back("flutter");
  if (o.supercritical) constraint_names_.push_back("l1");

  guess_ = start_vector(spec_, model_);  // [continuation].start, checked
}

FlutterDesign::~FlutterDesign() = default;

cont::Vec FlutterDesign::to_theta(const cont::Vec& x) const {
  return lo_ + (hi_ - lo_).cwiseProduct(x.cwiseMax(0.0).cwiseMin(1.0));
}
cont::Vec FlutterDesign::to_x(const cont::Vec& theta) const { return (theta - lo_).cwiseQuotient(hi_ - lo_); }

cont::Vec FlutterDesign::params_at(const cont::Vec& theta) const {
  cont::Vec p = model_.params;
  for (int k = 0; k < n(); ++k) p[index_[static_cast<std::size_t>(k)]] = theta[k];
  return p;
}

bool FlutterDesign::evaluated(const cont::Vec& x) const {
  const cont::Vec theta = to_theta(x);
  for (const auto& ev : history_)
    if (ev.theta == theta) return true;
  return false;
}

DesignEvaluation& FlutterDesign::evaluate(const cont::Vec& x) {
  const cont::Vec theta = to_theta(x);
  for (auto& ev : history_)
    if (ev.theta == theta) return ev;
  const auto t0 = std::chrono::steady_clock::now();
  DesignEvaluation ev;
  ev.index = static_cast<int>(history_.size()) + 1;
  ev.iteration = iteration_;
  ev.x = x;
  ev.theta = theta;
  solve(ev);
  finish(ev);
  ev.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  history_.push_back(std::move(ev));
  if (on_evaluation) on_evaluation(history_.back());
  return history_.back();
}

void FlutterDesign::solve(DesignEvaluation& ev) {
  const cont::Vec params = params_at(ev.theta);
  if (const std::string bad = model_.check_params(params); !bad.empty()) {
    ev.note = "parameters not admissible: " + bad;
    return;
  }
  // Warm start from the nearest design already solved.
  const DesignEvaluation* near = nullptr;
  double best = INFINITY;
  for (const auto& h : history_)
    if (h.ok && (h.x - ev.x).norm() < best) best = (h.x - ev.x).norm(), near = &h;
  if (near) {
    // First from the tangent predictor (the point moved to first order in θ), then from the
    // nearest point itself.
    const cont::HopfPoint& w = near->hopf;
    std::vector<cont::HopfPoint> guesses;
    if (std::optional<cont::HopfPoint> pred = predict(*near, ev.theta)) guesses.push_back(std::move(*pred));
    guesses.push_back(w);
    for (const cont::HopfPoint& g : guesses) {
      cont::HopfPoint hp = cont::refine_hopf_point(model_.system, params, free_, g.u, g.p, g.omega, g.q);
      ++hopf_solves_;
      ev.newton_iterations = hp.iterations;
      if (!hp.converged) {
        ev.note = "warm start failed: " + hp.reason;
      } else if (const std::string why = check_first_instability(params, hp); !why.empty()) {
        ev.note = "warm start rejected: " + why;
        break;  // a lower flutter point exists: only the diagram finds it
      } else {
        ev.hopf = std::move(hp);
        ev.source = "newton";
        ev.ok = true;
        ev.note.clear();
        return;
      }
    }
  }
  from_diagram(params, ev);
}

std::optional<cont::HopfPoint> FlutterDesign::predict(const DesignEvaluation& from, const cont::Vec& theta) const {
  // z(θ) ≈ z(θ0) + dz/dθ (θ − θ0), dz/dθ = −G_z⁻¹ ∂G/∂θ (the implicit function theorem).
  cont::HopfSystem hs(model_.system, params_at(from.theta), {free_});
  const cont::HopfPoint& w = from.hopf;
  const cont::Vec z = hs.make_unknowns(w.u, cont::Vec::Constant(1, w.p), w.omega, w.q);
  cont::Mat Gz;
  hs.jacobian(z, Gz);
  const Eigen::PartialPivLU<cont::Mat> lu(Gz);
  cont::Vec rhs = cont::Vec::Zero(z.size());
  for (int k = 0; k < n(); ++k)
    rhs -= hs.param_column(z, index_[static_cast<std::size_t>(k)]) * (theta[k] - from.theta[k]);
  const cont::Vec zp = z + lu.solve(rhs);
  if (!zp.allFinite() || hs.kappa(zp) <= 0.0) return std::nullopt;
  cont::HopfPoint g;
  g.u = hs.state(zp);
  g.p = hs.free_value(zp, 0);
  g.omega = std::sqrt(hs.kappa(zp));
  g.q = hs.eigenvector(zp);
  if (!g.q.allFinite() || g.q.norm() == 0.0) return std::nullopt;
  g.q /= g.q.norm();
  return g;
}

std::string FlutterDesign::check_first_instability(const cont::Vec& params, const cont::HopfPoint& hp) const {
  cont::Vec p = params;
  p[free_] = hp.p;
  const int n = model_.system->dim();
  cont::Mat J(n, n);
  model_.system->jacobian(hp.u, p, J);
  Eigen::EigenSolver<cont::Mat> es(J, false);
  if (es.info() != Eigen::Success) return "no eigenvalues at the Hopf point";
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + n);
  double scale = 1.0;
  for (const auto& l : ev) scale = std::max(scale, std::abs(l));
  // Drop the critical pair ±iω, then look for anything else to the right of the axis.
  for (const double s : {1.0, -1.0}) {
    auto it = std::min_element(ev.begin(), ev.end(), [&](const auto& a, const auto& b) {
      return std::abs(a - std::complex<double>(0, s * hp.omega)) < std::abs(b - std::complex<double>(0, s * hp.omega));
    });
    if (it != ev.end()) ev.erase(it);
  }
  for (const auto& l : ev)
    if (l.real() > 1e-9 * scale)
      return fmt::format("another eigenvalue ({:.6g}{:+.6g}i) is unstable at {} = {:.8g}, so the flutter point lies lower",
                         l.real(), l.imag(), flutter_parameter(), hp.p);
  return "";
}

bool FlutterDesign::from_diagram(const cont::Vec& params, DesignEvaluation& ev) {
  ++diagram_runs_;
  ev.source = "diagram";
  cont::Settings s = spec_.continuation.settings;
  s.detect.BP = false;
  s.switch_at_bp = false;
  s.at.clear();
  cont::Vec p = params;
  p[free_] = spec_.continuation.lo;
  const cont::EquilibriumProblem prob(model_.system, p, free_);
  auto fail = [&](const std::string& why) {
    ev.note = (ev.note.empty() ? "" : ev.note + "; ") + why;
    return false;
  };
  cont::BranchStart start;
  try {
    start = cont::start_from_guess(prob, guess_, s);
  } catch (const cont::StartError& e) {
    return fail(fmt::format("no equilibrium at {} = {:g}: {}", flutter_parameter(), spec_.continuation.lo, e.what()));
  }
  cont::Labeler labels;
  const cont::EquilibriumRun run = cont::run_equilibria(prob, s, labels, start);
  if (run.branches.empty() || run.branches.front().points.empty()) return fail("the diagram produced no branch");
  const cont::Branch& br = run.branches.front();
  if (!br.points.front().stable)
    return fail(fmt::format("the equilibrium is already unstable at {} = {:g} (lower continuation.range[0])",
                            flutter_parameter(), spec_.continuation.lo));
  const cont::SpecialPoint* hb = nullptr;
  for (const cont::SpecialPoint& sp : br.special)
    if (sp.type == cont::PointType::HB && sp.critical_vectors.cols() > 0 && (!hb || sp.point.p < hb->point.p))
      hb = &sp;
  // Where the branch first loses stability: an HB should be there; if none was labelled (two
  // pairs close in frequency can hide the crossing from the detection), Newton on the Hopf system
  // starts from the rightmost complex eigenvalue at the first unstable point.
  const cont::Point* lost = nullptr;
  for (const cont::Point& pt : br.points)
    if (!pt.stable) {
      lost = &pt;
      break;
    }
  cont::HopfPoint hp;
  if (hb && (!lost || hb->point.p <= lost->p)) {
    hp = cont::refine_hopf_point(model_.system, params, free_, hb->point.u, hb->point.p, hb->omega,
                                 hb->critical_vectors.col(0));
  } else if (lost) {
    cont::Vec pl = params;
    pl[free_] = lost->p;
    const int n = model_.system->dim();
    cont::Mat J(n, n);
    model_.system->jacobian(lost->u, pl, J);
    Eigen::EigenSolver<cont::Mat> es(J, true);
    int best = -1;
    for (int i = 0; i < n; ++i)
      if (es.eigenvalues()[i].imag() > 0 && (best < 0 || es.eigenvalues()[i].real() > es.eigenvalues()[best].real()))
        best = i;
    if (best < 0 || es.eigenvalues()[best].real() <= 0)
      return fail(fmt::format("stability is lost at {} = {:.8g} by a real eigenvalue (a fold or branch point), "
                              "not by flutter", flutter_parameter(), lost->p));
    cont::CVec q = es.eigenvectors().col(best);
    hp = cont::refine_hopf_point(model_.system, params, free_, lost->u, lost->p, es.eigenvalues()[best].imag(),
                                 q / q.norm());
    ev.note = (ev.note.empty() ? "" : ev.note + "; ") +
              fmt::format("no HB labelled where stability is lost (before {} = {:.8g}): refined from the eigenvalue there",
                          flutter_parameter(), lost->p);
  } else {
    return fail(fmt::format("no Hopf point for {} in [{:g}, {:g}] (continuation.range){}", flutter_parameter(),
                            spec_.continuation.lo, spec_.continuation.hi,
                            br.complete ? "" : ": the branch stopped early, " + br.stop_reason));
  }
  ++hopf_solves_;
  ev.newton_iterations = hp.iterations;
  if (!hp.converged) return fail("the diagram's Hopf point does not refine: " + hp.reason);
  if (const std::string why = check_first_instability(params, hp); !why.empty())
    return fail("the diagram's Hopf point is not the first instability: " + why);
  ev.hopf = std::move(hp);
  ev.ok = true;
  return true;
}

void FlutterDesign::finish(DesignEvaluation& ev) {
  const OptimizeSpec& o = spec_.optimize;
  if (cost_) ev.cost = (*cost_)(std::span<const double>(ev.theta.data(), static_cast<std::size_t>(n())));
  if (!ev.ok) {
    ev.constraints.assign(constraint_names_.size(), std::nan(""));
    return;
  }
  ev.flutter = ev.hopf.p;
  ev.omega = ev.hopf.omega;
  ev.l1 = ev.hopf.l1;
  ev.objective = o.objective == "max_flutter" ? ev.flutter : ev.cost;
  for (const auto& c : constraint_names_)
    ev.constraints.push_back(c == "flutter" ? *o.v_required - ev.flutter : ev.l1 - o.l1_max);
  if (!scaled_) {  // the first design solved (the start) fixes the scales
    scaled_ = true;
    objective_scale_ = scale_of(ev.objective);
    l1_scale_ = scale_of(ev.l1);
    flutter_scale_ = scale_of(o.v_required.value_or(ev.flutter));
  }
  ev.feasible = true;
  for (int i = 0; i < n_constraints(); ++i)
    ev.feasible = ev.feasible && scaled_constraint(ev, i) <= feasibility_tolerance;
}

bool FlutterDesign::gradients(DesignEvaluation& ev) {
  if (!ev.ok) return false;
  if (ev.has_gradient) return ev.d_l1.size() == 0 || ev.d_l1.allFinite();
  const cont::Vec params = params_at(ev.theta);
  const cont::HopfSensitivity s = cont::hopf_sensitivity(model_.system, params, free_, ev.hopf, index_);
  ev.d_flutter = s.dp;
  ev.d_omega = s.domega;
  ev.d_cost = cont::Vec::Zero(n());
  if (cost_) cost_->gradient(std::span<const double>(ev.theta.data(), static_cast<std::size_t>(n())),
                             std::span<double>(ev.d_cost.data(), static_cast<std::size_t>(n())));
  bool ok = true;
  if (spec_.optimize.supercritical) {
    // dl1/dθ_k by central differences of re-solved Hopf points (one-sided at a bound).
    ev.d_l1 = cont::Vec::Constant(n(), std::nan(""));
    for (int k = 0; k < n(); ++k) {
      const double h = spec_.optimize.l1_fd_step * (hi_[k] - lo_[k]);
      const bool up = ev.theta[k] + h <= hi_[k], down = ev.theta[k] - h >= lo_[k];
      auto l1_at = [&](double dt) {
        cont::Vec p = params;
        p[index_[static_cast<std::size_t>(k)]] += dt;
        const cont::HopfPoint hp =
            cont::refine_hopf_point(model_.system, p, free_, ev.hopf.u, ev.hopf.p, ev.hopf.omega, ev.hopf.q);
        ++hopf_solves_;
        return hp.converged ? hp.l1 : std::nan("");
      };
      const double plus = up ? l1_at(h) : ev.l1, minus = down ? l1_at(-h) : ev.l1;
      ev.d_l1[k] = (plus - minus) / ((up ? h : 0.0) + (down ? h : 0.0));
    }
    ok = ev.d_l1.allFinite();
  }
  ev.has_gradient = true;
  return ok;
}

double FlutterDesign::scaled_objective(const DesignEvaluation& ev) const {
  return spec_.optimize.objective == "max_flutter" ? -ev.flutter / objective_scale_ : ev.cost / objective_scale_;
}

cont::Vec FlutterDesign::scaled_objective_gradient(const DesignEvaluation& ev) const {
  const cont::Vec& d = spec_.optimize.objective == "max_flutter" ? ev.d_flutter : ev.d_cost;
  const double sign = spec_.optimize.objective == "max_flutter" ? -1.0 : 1.0;
  return sign / objective_scale_ * d.cwiseProduct(hi_ - lo_);
}

double FlutterDesign::scaled_constraint(const DesignEvaluation& ev, int i) const {
  const bool flutter = constraint_names_[static_cast<std::size_t>(i)] == "flutter";
  return ev.constraints[static_cast<std::size_t>(i)] / (flutter ? flutter_scale_ : l1_scale_);
}

cont::Vec FlutterDesign::scaled_constraint_gradient(const DesignEvaluation& ev, int i) const {
  const bool flutter = constraint_names_[static_cast<std::size_t>(i)] == "flutter";
  if (flutter) return -1.0 / flutter_scale_ * ev.d_flutter.cwiseProduct(hi_ - lo_);
  return 1.0 / l1_scale_ * ev.d_l1.cwiseProduct(hi_ - lo_);
}

}  // namespace aerobif
