#include "cont/po/periodic_problem.hpp"

#include <chrono>
#include <cmath>

namespace cont::po {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

PeriodicProblem::PeriodicProblem(std::shared_ptr<const System> system, Vec params, int free, int ncol)
    : system_(std::move(system)), params_(std::move(params)), free_(free), scheme_(ncol), scratch_(params_) {}

const Vec& PeriodicProblem::params_at(double p) const {
  scratch_ = params_;
  scratch_[free_] = p;
  return scratch_;
}

std::vector<IntervalBlocks> PeriodicProblem::linearize(const Orbit& o, bool homogeneous) const {
  const int n = this->n(), m = o.m, N = o.intervals();
  const CollocationScheme& cs = scheme_;
  const Vec par = params_at(o.p);
  const Mat X = at_gauss_points(o, cs);
  std::vector<IntervalBlocks> blocks(N);
  Mat J(n, n);
  Vec f(n), fp(n);
  for (int j = 0; j < N; ++j) {
    IntervalBlocks& b = blocks[j];
    const double h = o.h(j);
    b.Ja = Mat::Zero(m * n, n);
    b.Jc = Mat::Zero(m * n, (m - 1) * n);
    b.Jb = Mat::Zero(m * n, n);
    b.JT.resize(m * n);
    b.Jp.resize(m * n);
    b.r.resize(m * n);
    for (int i = 0; i < m; ++i) {
      const Vec x = X.col(j * m + i);
      system_->rhs(x, par, f);
      system_->jacobian(x, par, J);
      system_->param_derivative(x, par, free_, fp);
      for (int k = 0; k <= m; ++k) {
        // ∂/∂u_{j,k} of ℓ'_k/h·u − T f(Σ ℓ_k u): written in place, no temporaries.
        auto blk = k == 0 ? b.Ja.block(i * n, 0, n, n)
                          : k == m ? b.Jb.block(i * n, 0, n, n) : b.Jc.block(i * n, (k - 1) * n, n, n);
        blk.noalias() = (-o.T * cs.L(i, k)) * J;
        blk.diagonal().array() += cs.D(i, k) / h;
      }
      b.JT.segment(i * n, n) = -f;
      b.Jp.segment(i * n, n) = -o.T * fp;
      if (homogeneous) {
        b.r.segment(i * n, n).setZero();
      } else {
        Vec g = -o.T * f;
        for (int k = 0; k <= m; ++k) g += cs.D(i, k) / h * o.U.col(j * m + k);
        b.r.segment(i * n, n) = -g;
      }
    }
  }
  return blocks;
}

BorderRow PeriodicProblem::phase_row(const Orbit& o, const Orbit& reference) const {
  BorderRow row;
  row.W = integral_weights(o, scheme_, derivative_at_gauss_points(reference, scheme_));
  row.rhs = -(row.W.array() * o.U.array()).sum();
  return row;
}

double PeriodicProblem::dot(const Orbit& a, const Orbit& b) const {
  return inner(a, b, scheme_) + a.T * b.T + a.p * b.p;
}
double PeriodicProblem::norm2(const Orbit& v) const { return dot(v, v); }

Orbit axpy(const Orbit& o, double s, const Orbit& t) {
  Orbit r = o;
  r.U += s * t.U;
  r.T += s * t.T;
  r.p += s * t.p;
  return r;
}

CorrectorResult PeriodicProblem::correct(Orbit& o, const Orbit& reference, const Orbit& plane,
                                         const Orbit& tangent, const CorrectorSettings& s,
                                         Linearization* last) const {
  CorrectorResult res;
  const int n = this->n();
  const bool condensed = s.linear_solver == LinearSolver::condensed;
  const Mat tangent_gauss = at_gauss_points(tangent, scheme_);
  double prev = std::numeric_limits<double>::infinity();
  for (res.iterations = 1; res.iterations <= s.max_iterations; ++res.iterations) {
    auto t0 = Clock::now();
    auto blocks = linearize(o);
    timings_.jacobian += since(t0);
    ++timings_.newton_iterations;
    for (const auto& b : blocks)
      if (!b.r.allFinite()) {
        res.reason = "f is not finite on the orbit";
        return res;
      }
    const Vec per = -(o.U.col(0) - o.U.col(o.nodes() - 1));
    const BorderRow phase = phase_row(o, reference);
    BorderRow palc;
    palc.W = integral_weights(o, scheme_, tangent_gauss);
    palc.wT = tangent.T;
    palc.wp = tangent.p;
    palc.rhs = -((palc.W.array() * (o.U - plane.U).array()).sum() + (o.T - plane.T) * tangent.T +
                 (o.p - plane.p) * tangent.p);
    t0 = Clock::now();
    std::vector<CondensedInterval> cond;
    Vec d;
    if (condensed) {
      cond = condense(blocks, n, o.m);
      d = solver_.solve(cond, per, phase, palc, n, o.m);
    } else {
      d = sparse_.solve(blocks, per, phase, palc, n, o.m);
    }
    timings_.solve += since(t0);
    ++timings_.linear_solves;
    if (d.size() == 0) {
      res.reason = "singular collocation system";
      return res;
    }
    Vec y = o.flatten();
    y += d;
    o.unflatten(y);
    const double step = d.lpNorm<Eigen::Infinity>();
    if (step <= s.tolerance * std::max(1.0, y.lpNorm<Eigen::Infinity>())) {
      res.converged = o.T > 0;
      if (last) {
        last->route = s.linear_solver;
        last->condensed = std::move(cond);
        last->blocks = condensed ? std::vector<IntervalBlocks>() : std::move(blocks);
      }
      if (!res.converged) res.reason = "the period became negative";
      return res;
    }
    if (res.iterations > 3 && step > 2.0 * prev) {
      res.reason = "diverging";
      return res;
    }
    prev = step;
  }
  res.reason = "no convergence";
  return res;
}

bool PeriodicProblem::tangent_and_floquet(const Orbit& o, const Orbit& reference,
                                          const Orbit& previous, Orbit& tangent,
                                          FloquetResult& floquet, const Linearization* linearization,
                                          LinearSolver route) const {
  const int n = this->n();
  if (linearization) route = linearization->route;
  const bool condensed = route == LinearSolver::condensed;
  // The homogeneous system (no residual): from the corrector's linearisation, or computed here.
  std::vector<CondensedInterval> cond;
  std::vector<IntervalBlocks> blocks;
  if (linearization) {
    if (condensed) {
      cond = linearization->condensed;
      for (auto& c : cond) {
        c.br.setZero();
        c.c0.setZero();
      }
    } else {
      blocks = linearization->blocks;
      for (auto& b : blocks) b.r.setZero();
    }
  } else {
    const auto t0 = Clock::now();
    blocks = linearize(o, true);
    timings_.jacobian += since(t0);
    if (condensed) {
      const auto t1 = Clock::now();
      cond = condense(blocks, n, o.m);  // shared by the tangent solve and the multipliers
      timings_.solve += since(t1);
    }
  }
  Vec flow(n);
  system_->rhs(o.U.col(0), params_at(o.p), flow);
  auto t0 = Clock::now();
  // The multipliers need the condensed blocks: in the sparse_lu route they are made for them only.
  if (!condensed) cond = condense(blocks, n, o.m);
  floquet = floquet_multipliers(cond, n, &flow);
  timings_.floquet += since(t0);
  ++timings_.floquet_computations;
  BorderRow phase = phase_row(o, reference);
  phase.rhs = 0.0;
  BorderRow last;
  last.W = integral_weights(o, scheme_, at_gauss_points(previous, scheme_));
  last.wT = previous.T;
  last.wp = previous.p;
  last.rhs = 1.0;
  t0 = Clock::now();
  const Vec d = condensed ? solver_.solve(cond, Vec::Zero(n), phase, last, n, o.m)
                          : sparse_.solve(blocks, Vec::Zero(n), phase, last, n, o.m);
  timings_.solve += since(t0);
  ++timings_.linear_solves;
  if (d.size() == 0) return false;
  tangent = o;
  tangent.unflatten(d);
  const double nrm = std::sqrt(norm2(tangent));
  if (!(nrm > 0)) return false;
  tangent.U /= nrm;
  tangent.T /= nrm;
  tangent.p /= nrm;
  if (dot(tangent, previous) < 0) {
    tangent.U = -tangent.U;
    tangent.T = -tangent.T;
    tangent.p = -tangent.p;
  }
  return true;
}

}  // namespace cont::po
