// Small helpers every command uses to write its results: JSON numbers, timestamps (and, from
// output_stream.hpp, checked atomic files).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <cont/types.hpp>

#include "aerobif/rundir/output_stream.hpp"  // write_atomically, OutputFile

namespace aerobif {

/// A number, or null when it is not finite (JSON has no NaN).
nlohmann::json number_or_null(double v);
/// A vector as a JSON array, non-finite entries as null.
nlohmann::json vec_json(const cont::Vec& v);
/// The current UTC time, ISO 8601 ("2026-12-13T21:00:00Z").
std::string now_iso();

/// "" where the Jacobian J at the equilibrium u is finite, else the reason, naming the first
/// entry that is not ("the Jacobian is not finite at the equilibrium x = 0 (d(x')/dx = -inf)..."):
/// an infinite derivative (x^0.5 at x = 0) leaves no spectrum to judge or perturb along.
std::string jacobian_not_finite(const cont::Mat& J, const cont::Vec& u, const std::vector<std::string>& states);

}  // namespace aerobif
