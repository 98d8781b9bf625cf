// The verdict of `aerobif verify` (confirmed, mismatch, not_confirmed, consistent, inconclusive,
// incomplete; see commands/cmd_verify.hpp) and the terminal summary's lines, per kind of point:
// a settled run against a stable orbit or an interpolated branch; the two starts of an unstable
// (or unknown-stability) orbit and which way each went; a perturbed equilibrium's growth rate
// against Re λ.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerobif/campaigns/verify_evidence.hpp"

namespace aerobif::verify {

struct Verdict {
  std::string result;  ///< verify.json verdict.result; "" when no run was made
  std::string text;
  bool left_orbit = false;  ///< an orbit started inside and outside: a start has left it
};

/// The verdict on e; adds what it judged to doc (branch_values, simulated, relative_difference,
/// growth, hysteresis, simulated_stability, runs[].outcome.direction), the summary to lines and
/// any warning to warnings. Nothing is judged without runs.
Verdict judge(const Evidence& e, nlohmann::json& doc, std::vector<std::string>& lines, std::vector<std::string>& warnings);

/// The summary line of one run: its length in time and periods, steps, wall time.
std::string run_line(const RunOutput& r, const IntegrationPlan& plan, const std::string& tu);

}  // namespace aerobif::verify
