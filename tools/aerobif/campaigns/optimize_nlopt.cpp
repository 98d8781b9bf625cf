// run_nlopt: see optimize_nlopt.hpp. NLopt's C interface: a failed evaluation calls
// nlopt_force_stop instead of throwing through C code.
#include "aerobif/campaigns/optimize_nlopt.hpp"

#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <nlopt.h>

namespace aerobif {
namespace {

struct Context {
  FlutterDesign* design;
  nlopt_opt opt;          ///< the outer optimiser (forced stop goes there)
  int max_evaluations;
  std::string failure;    ///< why the run was stopped, if it was
};

struct ConstraintData {
  Context* ctx;
  int index;
};

DesignEvaluation* evaluate(Context& c, unsigned n, const double* x) {
  if (!c.failure.empty()) return nullptr;
  const cont::Vec xv = Eigen::Map<const cont::Vec>(x, n);
  const std::size_t before = c.design->history().size();
  const bool seen = c.design->evaluated(xv);  // a design already evaluated costs nothing
  if (!seen && (static_cast<int>(before) >= c.max_evaluations ||
                (c.design->interrupted && c.design->interrupted()))) {
    c.failure = static_cast<int>(before) >= c.max_evaluations ? "max_evaluations reached" : "interrupted";
    nlopt_force_stop(c.opt);
    return nullptr;
  }
  c.design->set_iteration(static_cast<int>(before) + 1);
  DesignEvaluation& ev = c.design->evaluate(xv);
  if (!ev.ok) {
    c.failure = fmt::format("no flutter point at design evaluation {}: {}", ev.index, ev.note);
    nlopt_force_stop(c.opt);
    return nullptr;
  }
  return &ev;
}

double objective(unsigned n, const double* x, double* grad, void* data) {
  Context& c = *static_cast<Context*>(data);
  const DesignEvaluation* ev = evaluate(c, n, x);
  if (grad)  // derivative-free algorithms never ask
    for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;
  return ev ? c.design->scaled_objective(*ev) : HUGE_VAL;
}

double constraint(unsigned n, const double* x, double* grad, void* data) {
  ConstraintData& d = *static_cast<ConstraintData*>(data);
  const DesignEvaluation* ev = evaluate(*d.ctx, n, x);
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;
  return ev ? d.ctx->design->scaled_constraint(*ev, d.index) : HUGE_VAL;
}

std::string describe(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "converged";
    case NLOPT_STOPVAL_REACHED: return "converged: objective target reached";
    case NLOPT_FTOL_REACHED: return "converged: objective change below tolerance";
    case NLOPT_XTOL_REACHED: return "converged: step below tolerance";
    case NLOPT_MAXEVAL_REACHED: return "stopped: max_evaluations reached";
    case NLOPT_MAXTIME_REACHED: return "stopped: time limit";
    case NLOPT_ROUNDOFF_LIMITED: return "stopped: roundoff limited";
    case NLOPT_FORCED_STOP: return "stopped";
    case NLOPT_INVALID_ARGS: return "failed: invalid arguments";
    case NLOPT_OUT_OF_MEMORY: return "failed: out of memory";
    default: return "failed";
  }
}

}  // namespace

OptimizeOutcome run_nlopt(FlutterDesign& design, const OptimizeSpec& spec) {
  const unsigned n = static_cast<unsigned>(design.n());
  const bool constrained = design.n_constraints() > 0;
  const bool bobyqa = spec.method == "bobyqa";
  const nlopt_algorithm outer = bobyqa ? (constrained ? NLOPT_AUGLAG : NLOPT_LN_BOBYQA) : NLOPT_LN_COBYLA;
  std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(nlopt_create(outer, n), &nlopt_destroy);
  Context ctx{&design, opt.get(), spec.max_evaluations, ""};
  const cont::Vec zeros = cont::Vec::Zero(n), ones = cont::Vec::Ones(n), step = cont::Vec::Constant(n, 0.1);
  nlopt_set_lower_bounds(opt.get(), zeros.data());
  nlopt_set_upper_bounds(opt.get(), ones.data());
  nlopt_set_min_objective(opt.get(), objective, &ctx);
  nlopt_set_xtol_abs1(opt.get(), spec.tolerance);
  nlopt_set_maxeval(opt.get(), spec.max_evaluations);
  nlopt_set_initial_step(opt.get(), step.data());
  std::vector<ConstraintData> cdata;
  cdata.reserve(static_cast<std::size_t>(design.n_constraints()));
  for (int i = 0; i < design.n_constraints(); ++i) cdata.push_back({&ctx, i});
  for (auto& cd : cdata) nlopt_add_inequality_constraint(opt.get(), constraint, &cd, 0.0);
  if (outer == NLOPT_AUGLAG) {
    std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> local(nlopt_create(NLOPT_LN_BOBYQA, n), &nlopt_destroy);
    // Each inner BOBYQA run also stops on a small relative change of the penalised objective:
    // measured on a closed-form problem, this cuts the evaluations by a third at the same accuracy.
    nlopt_set_xtol_abs1(local.get(), spec.tolerance);
    nlopt_set_ftol_rel(local.get(), 1e-10);
    nlopt_set_initial_step(local.get(), step.data());
    nlopt_set_local_optimizer(opt.get(), local.get());  // copied by NLopt
  }
  cont::Vec x = design.to_x(design.start());
  double f = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), x.data(), &f);
  OptimizeOutcome out;
  out.x = x;
  out.status = nlopt_result_to_string(r);
  out.message = describe(r);
  if (!ctx.failure.empty()) out.message += ": " + ctx.failure;
  out.converged = r == NLOPT_SUCCESS || r == NLOPT_STOPVAL_REACHED || r == NLOPT_FTOL_REACHED ||
                  r == NLOPT_XTOL_REACHED;
  out.iterations = static_cast<int>(design.history().size());
  if (r == NLOPT_FORCED_STOP || r < 0) {
    // NLopt leaves x at its last iterate: report the best design evaluated.
    const DesignEvaluation* best = nullptr;
    for (const auto& h : design.history())
      if (h.ok && (!best || (h.feasible && !best->feasible) ||
                   (h.feasible == best->feasible && design.scaled_objective(h) < design.scaled_objective(*best))))
        best = &h;
    if (best) out.x = best->x;
  }
  return out;
}

}  // namespace aerobif
