// Everything `aerobif verify` knows once its runs are done: the point, the plan, the runs and
// where each went. What the verdict (verify_verdict) and verify.json's head (verify_report) read.
#pragma once
#include <string>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_integration.hpp"
#include "aerobif/campaigns/verify_outcome.hpp"
#include "aerobif/campaigns/verify_plan.hpp"
#include "aerobif/campaigns/verify_point.hpp"

namespace aerobif::verify {

struct Evidence {
  const Context& c;
  const VerifyPoint& pt;
  const VerifyPlan& plan;
  const VerifySettings& settings;
  const std::vector<RunOutput>& runs;       ///< as many as plan.setups, fewer when interrupted
  const std::vector<Outcome>& outcomes;     ///< per run
  const cont::Vec& u_eq;                    ///< the equilibrium at p (or the orbit's mean)
  double eq_scale = 1.0;                    ///< max(1, |u_eq|∞)
  int mi = 0;                               ///< index of the measure in c.names (measure_index)
  std::string label;                        ///< the label verified; "" for --branch/--p
  int branch_id = 0;                        ///< --branch ID (0 for a label)
  std::string p_text;                       ///< --p VALUE as typed
  bool has_orbit_file = false;              ///< orbit.csv was written
  const std::string& mname() const { return c.names.all[static_cast<std::size_t>(mi)]; }
  /// " s" after a time of a built-in model, "" for a user model (its time has no unit).
  std::string tu() const { return c.model.kind == "user" ? "" : " s"; }
};

}  // namespace aerobif::verify
