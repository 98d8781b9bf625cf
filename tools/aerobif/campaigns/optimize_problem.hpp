// The design problem of `aerobif optimize`: design parameters θ → the flutter point (the first Hopf
// point in the flutter parameter, e.g. the speed V) → objective and constraints, with gradients.
//
// Each evaluation re-solves the Hopf point by Newton on the standard augmented system
// (cont::refine_hopf_point) from the nearest design already evaluated (warm start). The point is
// accepted only when no other eigenvalue lies in the right half-plane there (else a lower flutter
// point exists); otherwise, and when Newton fails or nothing was evaluated yet, a one-parameter
// diagram in the flutter parameter over [continuation].range finds the lowest Hopf point (HB).
// Gradients: dV_F/dθ and dω/dθ by the implicit function theorem (cont::hopf_sensitivity), dl1/dθ by
// central differences of re-solved Hopf points, the cost's exactly (symbolic).
//
// The optimisers see the design scaled to x ∈ [0, 1]^n by the bounds, a scaled objective to
// minimise and scaled constraints c(x) ≤ 0:
//   max_flutter: f = −V_F/|V_F,start|;   min_cost: f = cost/|cost_start|;
//   c_flutter = (v_required − V_F)/|v_required|;   c_l1 = (l1 − l1_max)/|l1_start|.
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <cont/codim2/hopf_point.hpp>

#include "aerobif/input/case_file.hpp"
#include "aerobif/model_adapters/model_registry.hpp"

namespace models {
class CompiledExpression;
}

namespace aerobif {

/// One evaluated design.
struct DesignEvaluation {
  int index = 0;              ///< 1, 2, … in evaluation order
  int iteration = 0;          ///< the optimiser's iteration when it was evaluated (NLopt: = index)
  cont::Vec theta;            ///< design values, in the parameters' units
  cont::Vec x;                ///< the same scaled to [0, 1] by the bounds
  bool ok = false;            ///< a flutter point was found
  std::string source;         ///< "newton" (warm start) or "diagram" (one-parameter run)
  std::string note;           ///< why the warm start was not used, or why the evaluation failed
  int newton_iterations = 0;  ///< Newton iterations of the Hopf point accepted (or last tried)
  double flutter = std::nan("");  ///< value of the flutter parameter at the Hopf point (V_F)
  double omega = std::nan("");    ///< flutter frequency (rad/s for the wing)
  double l1 = std::nan("");       ///< first Lyapunov coefficient: < 0 supercritical
  double cost = std::nan("");     ///< min_cost: the cost expression
  double objective = std::nan("");  ///< V_F (max_flutter) or the cost (min_cost), unscaled
  /// Constraint values, c ≤ 0 when satisfied, unscaled: v_required − V_F, l1 − l1_max.
  std::vector<double> constraints;
  bool feasible = false;      ///< ok and every constraint within tolerance
  double seconds = 0.0;       ///< wall time of this evaluation
  cont::HopfPoint hopf;       ///< the full Hopf point (the warm start of later evaluations)
  /// Gradients with respect to θ (unscaled), filled by FlutterDesign::gradients().
  bool has_gradient = false;
  cont::Vec d_flutter, d_omega, d_l1, d_cost;
};

class FlutterDesign {
 public:
  /// Validates the design against the model (InputError naming the key); evaluates nothing.
  FlutterDesign(const CaseSpec& spec, ModelInstance model);
  ~FlutterDesign();

  int n() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const std::string& flutter_parameter() const { return model_.param_names[free_]; }
  const ModelInstance& model() const { return model_; }
  const cont::Vec& lower() const { return lo_; }
  const cont::Vec& upper() const { return hi_; }
  const cont::Vec& start() const { return start_; }   ///< θ at the start
  cont::Vec to_theta(const cont::Vec& x) const;
  cont::Vec to_x(const cont::Vec& theta) const;
  /// "flutter" (with v_required), "l1" (with supercritical), in this order.
  const std::vector<std::string>& constraint_names() const { return constraint_names_; }
  int n_constraints() const { return static_cast<int>(constraint_names_.size()); }

  /// Evaluates the design x (scaled; clamped to [0, 1]); a design evaluated before is not solved
  /// again. The reference is valid for the lifetime of this object.
  DesignEvaluation& evaluate(const cont::Vec& x);
  /// True when the design x was evaluated already (evaluate(x) then costs nothing).
  bool evaluated(const cont::Vec& x) const;
  /// Fills the gradients of an evaluation that is ok (no-op when already there). Returns false
  /// when a re-solved Hopf point of the l1 differences fails (gradients then NaN).
  bool gradients(DesignEvaluation& ev);

  /// What the optimisers see: objective to minimise and constraints c ≤ 0, scaled, and their
  /// gradients in x (call gradients() first).
  double scaled_objective(const DesignEvaluation& ev) const;
  cont::Vec scaled_objective_gradient(const DesignEvaluation& ev) const;
  double scaled_constraint(const DesignEvaluation& ev, int i) const;
  cont::Vec scaled_constraint_gradient(const DesignEvaluation& ev, int i) const;

  /// Scaled constraint violation counted as feasible.
  static constexpr double feasibility_tolerance = 1e-6;

  const std::deque<DesignEvaluation>& history() const { return history_; }
  int hopf_solves() const { return hopf_solves_; }    ///< Newton solves, l1 differences included
  int diagram_runs() const { return diagram_runs_; }  ///< one-parameter diagrams run
  /// The optimiser's current iteration, recorded with each new evaluation.
  void set_iteration(int iteration) { iteration_ = iteration; }
  /// Called after each new evaluation (history.csv, progress).
  std::function<void(const DesignEvaluation&)> on_evaluation;
  /// True: the optimisers stop before the next new evaluation (Ctrl-C).
  std::function<bool()> interrupted;

 private:
  cont::Vec params_at(const cont::Vec& theta) const;
  void solve(DesignEvaluation& ev);
  /// Guess of the Hopf point at θ from an evaluated design by the tangent predictor.
  std::optional<cont::HopfPoint> predict(const DesignEvaluation& from, const cont::Vec& theta) const;
  bool from_diagram(const cont::Vec& params, DesignEvaluation& ev);
  /// "" when the point is the first instability, else why not.
  std::string check_first_instability(const cont::Vec& params, const cont::HopfPoint& hp) const;
  void finish(DesignEvaluation& ev);

  CaseSpec spec_;
  ModelInstance model_;
  int free_ = 0;
  std::vector<std::string> names_;
  std::vector<int> index_;  ///< model parameter index of each design parameter
  cont::Vec lo_, hi_, start_;
  std::vector<std::string> constraint_names_;
  std::unique_ptr<models::CompiledExpression> cost_;
  cont::Vec guess_;  ///< start guess of the equilibrium for diagrams ([continuation].start)
  bool scaled_ = false;
  double objective_scale_ = 1.0, l1_scale_ = 1.0, flutter_scale_ = 1.0;
  std::deque<DesignEvaluation> history_;
  int hopf_solves_ = 0, diagram_runs_ = 0, iteration_ = 0;
};

/// How an optimiser run ended.
struct OptimizeOutcome {
  cont::Vec x;                  ///< final design, scaled
  std::string status;           ///< the optimiser's own status, e.g. "XTOL_REACHED", "Solve_Succeeded"
  std::string message;          ///< in words
  bool converged = false;       ///< the optimiser reports convergence
  int iterations = 0;           ///< optimiser iterations (NLopt: evaluations)
};

}  // namespace aerobif
