// The point `aerobif verify` checks, found in diagram.json: a label (its branch, its stored orbit
// or equilibrium) or a branch at a parameter value (interpolated), what is done with it (the
// mode), and the equilibrium at its parameter value.
#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <cont/po/collocation.hpp>
#include <cont/types.hpp>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_json.hpp"

namespace aerobif::verify {

/// What is done with the point. orbit_unknown: a label whose stability the diagram leaves open;
/// started inside and outside as an unstable one, the simulation then tells which it is.
enum class Mode { orbit, orbit_unstable, orbit_unknown, equilibrium, branch_periodic };

/// verify.json "mode".
const char* mode_name(Mode mode);

struct VerifyPoint {
  Mode mode = Mode::equilibrium;
  const nlohmann::json* branch = nullptr;   ///< the point's branch in Context::doc
  const nlohmann::json* special = nullptr;  ///< the label's special point; null for --branch/--p
  double p = kNaN;
  std::string what;  ///< "UZ2" or "branch 2 at b = 2.3"
  std::string key;   ///< the key bad input at the point is reported under: the label, or "--p"
  std::optional<cont::po::Orbit> orbit;  ///< a label of a periodic branch: its stored orbit
  cont::Vec u_guess;  ///< equilibrium guess at p
  std::vector<BranchValues> interpolated;  ///< branch_periodic: the branch at p (interpolate_periodic)
};

/// The special point `label` of the run; InputError listing the labels when there is none.
VerifyPoint find_label(const Context& c, const std::string& label);

/// Branch `branch_id` at p = p_text (as typed after --p); InputError when there is no such branch
/// or p lies outside it.
VerifyPoint find_branch_point(const Context& c, int branch_id, const std::string& p_text);

/// The equilibrium at the point (c.params set): Newton from pt.u_guess, else from the orbit's mean.
/// Where Newton fails, InputError for an equilibrium or a branch point; for an orbit the mean is
/// used as centre and `note` says so.
cont::Vec equilibrium_at(const Context& c, const VerifyPoint& pt, const SampledOrbit* sampled, std::string& note);

}  // namespace aerobif::verify
