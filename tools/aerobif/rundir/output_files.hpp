// Small helpers every command uses to write its results: JSON numbers, timestamps (and, from
// output_stream.hpp, checked atomic files).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <cont/integrate/integrate.hpp>
#include <cont/types.hpp>
#include <toml++/toml.h>

#include "aerobif/rundir/output_stream.hpp"  // write_atomically, OutputFile

namespace aerobif {

/// A number, or null when it is not finite (JSON has no NaN).
nlohmann::json number_or_null(double v);
/// A vector as a JSON array, non-finite entries as null.
nlohmann::json vec_json(const cont::Vec& v);
/// CVODE's counters into a JSON object (the `integration` table of simulation.json and of each
/// run in verify.json): steps, rhs_evals, jacobian_evals, error_test_failures, nonlinear_failures.
void put_integrate_stats(nlohmann::json& integration, const cont::IntegrateStats& stats);
/// The shortest decimal text that reads back as exactly v ({fmt}'s `{}`: 0.1, 1.225, 1e-09),
/// "nan", "inf" or "-inf" otherwise: how every CSV and TOML file of a run prints its floats.
std::string shortest(double v);
/// A TOML document for `t` with every float printed shortest-round-trip (`ds_max = 0.1`, where
/// toml++'s own printer writes 0.10000000000000001) and always as a float (1.0, not 1): values
/// first, then sub-tables as [a.b] sections; read back by toml++ it is the same table.
std::string toml_text(const toml::table& t);
/// The current UTC time, ISO 8601 ("2026-12-13T21:00:00Z").
std::string now_iso();

/// "" where the Jacobian J at the equilibrium u is finite, else the reason, naming the first
/// entry that is not ("the Jacobian is not finite at the equilibrium x = 0 (d(x')/dx = -inf)..."):
/// an infinite derivative (x^0.5 at x = 0) leaves no spectrum to judge or perturb along.
std::string jacobian_not_finite(const cont::Mat& J, const cont::Vec& u, const std::vector<std::string>& states);

}  // namespace aerobif
