// The shape of a run's diagram.json and sweep.json as `aerobif list` and `aerobif plot` (and the
// plot scripts of tools/plot) read them: checked before use, so that a file of another shape (an
// edited, truncated or foreign file) is bad input naming the file and the JSON path
// ("run/diagram.json: branches[0].points[3].p: expected a number, got a string"), never a crash
// or an internal error.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace aerobif {

/// Throws InputError(file, PATH, reason) unless `doc` has the keys `aerobif list` and
/// `aerobif plot --measure measure` read, with their types. `measure` "" = the file's default
/// measure (or its first state); an unknown measure is an error naming the known ones.
void check_diagram_shape(const nlohmann::json& doc, const std::string& file, const std::string& measure);

/// The same for sweep.json (parameters, units, ranges, curves or members[].curves).
void check_sweep_shape(const nlohmann::json& doc, const std::string& file);

}  // namespace aerobif
