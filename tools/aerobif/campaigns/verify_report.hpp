// The pieces of verify.json, orbit.csv and the terminal table that describe runs, branch values
// and their comparison; the verdict itself is verify_verdict's.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/campaigns/verify_branch_values.hpp"
#include "aerobif/campaigns/verify_comparison.hpp"
#include "aerobif/campaigns/verify_context.hpp"
#include "aerobif/campaigns/verify_evidence.hpp"
#include "aerobif/campaigns/verify_integration.hpp"
#include "aerobif/campaigns/verify_outcome.hpp"

namespace aerobif::verify {

/// verify.json "runs[]": the start, the integrator's account, what settled, the outcome.
nlohmann::json run_json(const RunOutput& r, const Context& c, const Outcome& o);

/// verify.json "branch_values": the diagram's values at p and, interpolated, how well known.
nlohmann::json branch_json(const BranchValues& b, const Context& c);

/// verify.json "relative_difference" of a settled run against branch values.
nlohmann::json comparison_json(const Comparison& cmp, const Context& c);

/// The two states that vary most on `p2p` (in state order), for the phase portrait.
nlohmann::json phase_states(const Context& c, const cont::Vec& p2p);

/// orbit.csv: t, then the states and monitors of the sampled collocation orbit.
void write_orbit_csv(const std::filesystem::path& file, const SampledOrbit& so, const Context& c);

/// The terminal table: branch (or orbit) against simulated period and peak-to-peak amplitudes.
void print_comparison_table(const RunOutput& r, const BranchValues& b, const Comparison& cmp, const Context& c,
                            const std::string& branch_head);

/// verify.json's head: the point, the model's names and units, the inputs, the integration
/// settings, the equilibrium, the runs; the verdict's parts are added by judge().
nlohmann::json report_head(const Evidence& e, const std::string& solver, const std::vector<std::string>& argv);

/// The summary's first line: what is verified, how, and where the files go.
std::string summary_head(const Evidence& e, const std::filesystem::path& dir);

}  // namespace aerobif::verify
