// run_ipopt: see optimize_ipopt.hpp. A TNLP over the scaled design x ∈ [0, 1]^n with the
// constraints c(x) ≤ 0 of FlutterDesign (dense Jacobian).
#include "aerobif/campaigns/optimize_ipopt.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <fmt/format.h>

namespace aerobif {
namespace {
using Ipopt::Index;
using Ipopt::Number;

class DesignNlp final : public Ipopt::TNLP {
 public:
  DesignNlp(FlutterDesign& design, int max_evaluations) : design_(design), max_evaluations_(max_evaluations) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = design_.n();
    m = design_.n_constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = 0;  // limited-memory Hessian
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = 0.0, x_u[i] = 1.0;
    for (Index j = 0; j < m; ++j) g_l[j] = -2e19, g_u[j] = 0.0;  // c(x) ≤ 0
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) Eigen::Map<cont::Vec>(x, n) = design_.to_x(design_.start());
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const DesignEvaluation* ev = at(n, x, false);
    if (!ev) return false;
    f = design_.scaled_objective(*ev);
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const DesignEvaluation* ev = at(n, x, true);
    if (!ev) return false;
    Eigen::Map<cont::Vec>(g, n) = design_.scaled_objective_gradient(*ev);
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const DesignEvaluation* ev = at(n, x, false);
    if (!ev) return false;
    for (Index j = 0; j < m; ++j) g[j] = design_.scaled_constraint(*ev, j);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* row, Index* col, Number* values) override {
    if (!values) {  // structure: dense, row-major
      for (Index j = 0; j < m; ++j)
        for (Index i = 0; i < n; ++i) row[j * n + i] = j, col[j * n + i] = i;
      return true;
    }
    const DesignEvaluation* ev = at(n, x, true);
    if (!ev) return false;
    for (Index j = 0; j < m; ++j) {
      const cont::Vec d = design_.scaled_constraint_gradient(*ev, j);
      for (Index i = 0; i < n; ++i) values[j * n + i] = d[i];
    }
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    design_.set_iteration(iter + 1);  // evaluations from here on belong to the next iteration
    return !budget_hit_ && !interrupted_;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const cont::Vec>(x, n);
  }

  const cont::Vec& x_final() const { return x_final_; }
  int iterations() const { return iterations_; }
  bool budget_hit() const { return budget_hit_; }
  bool interrupted() const { return interrupted_; }
  const std::string& failure() const { return failure_; }

 private:
  /// The evaluation at x (with gradients when asked), or null when it fails.
  DesignEvaluation* at(Index n, const Number* x, bool with_gradient) {
    const cont::Vec xv = Eigen::Map<const cont::Vec>(x, n);
    const bool seen = design_.evaluated(xv);
    if (!seen && static_cast<int>(design_.history().size()) >= max_evaluations_) {
      budget_hit_ = true;
      return nullptr;
    }
    if (!seen && design_.interrupted && design_.interrupted()) {
      interrupted_ = true;
      return nullptr;
    }
    DesignEvaluation& ev = design_.evaluate(xv);
    if (!ev.ok) {
      failure_ = fmt::format("no flutter point at design evaluation {}: {}", ev.index, ev.note);
      return nullptr;
    }
    if (with_gradient && !design_.gradients(ev)) {
      failure_ = fmt::format("the l1 gradient failed at design evaluation {}", ev.index);
      return nullptr;
    }
    return &ev;
  }

  FlutterDesign& design_;
  int max_evaluations_;
  cont::Vec x_final_;
  int iterations_ = 0;
  bool budget_hit_ = false;
  bool interrupted_ = false;
  std::string failure_;
};

std::string status_name(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return "Solve_Succeeded";
    case Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates: return "Diverging_Iterates";
    case User_Requested_Stop: return "User_Requested_Stop";
    case Feasible_Point_Found: return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Restoration_Failed: return "Restoration_Failed";
    case Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Invalid_Option: return "Invalid_Option";
    case Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return fmt::format("Ipopt status {}", static_cast<int>(s));
  }
}

}  // namespace

OptimizeOutcome run_ipopt(FlutterDesign& design, const OptimizeSpec& spec) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& o = *app->Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetStringValue("hessian_approximation", "limited-memory");
  o.SetNumericValue("tol", spec.tolerance);
  o.SetNumericValue("constr_viol_tol", spec.tolerance);  // default 1e-4 (scaled constraints)
  o.SetIntegerValue("max_iter", spec.max_evaluations);
  o.SetStringValue("mu_strategy", "adaptive");
  OptimizeOutcome out;
  // "" reads no options file (Initialize() alone would read ./ipopt.opt).
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    out.status = "Invalid_Option";
    out.message = "failed: Ipopt did not initialise";
    out.x = design.to_x(design.start());
    return out;
  }
  auto* nlp = new DesignNlp(design, spec.max_evaluations);
  Ipopt::SmartPtr<Ipopt::TNLP> keep(nlp);
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(keep);
  out.status = status_name(s);
  out.iterations = nlp->iterations();
  out.converged = s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
  out.x = nlp->x_final().size() == design.n() ? nlp->x_final() : design.to_x(design.start());
  if (out.converged) out.message = s == Ipopt::Solve_Succeeded ? "converged" : "converged to the acceptable level";
  else if (nlp->budget_hit()) out.message = "stopped: max_evaluations reached";
  else if (nlp->interrupted()) out.message = "stopped: interrupted";
  else out.message = "stopped: " + out.status;
  if (!out.converged && !nlp->failure().empty()) out.message += " (" + nlp->failure() + ")";
  return out;
}

}  // namespace aerobif
